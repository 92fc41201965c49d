//! The mapper: one call per scan, from the scan to the merged global graph.

use std::time::{Duration, Instant};

use crate::frame::SensorFrame;
use crate::geom::Pose2;
use crate::grid::{
    CellIndex, CellRect, GridError, InsertStats, LocalRaster, OccupancyGrid, WindowKey,
};
use crate::thinning::{BitGrid, Thinner};
use crate::topology::{extract_graph, ClearanceMap, Graph};

use super::export::export;
use super::fast_hash::FastSet;
use super::global_graph::{GlobalGraph, GlobalNode};
use super::report::MemoryReport;
use super::retrace::{retrace, MergeStats};
use super::revisit::{distrust, fill_rect};
use super::skeleton_store::SkeletonStore;
use super::view::SkeletonView;
use super::MappingConfig;

/// Grows a rectangle by `cells` on every side.
fn grow(rect: CellRect, cells: i64) -> CellRect {
    CellRect {
        min: CellIndex::new(rect.min.x - cells, rect.min.y - cells),
        max: CellIndex::new(rect.max.x + cells, rect.max.y + cells),
    }
}

/// Cells a two-cell ring past the patched zone: every node or edge wholly outside it is
/// unchanged by the patch (links read 3 × 3 neighbourhoods), one cell of slack beyond that.
const DIRTY_RING_CELLS: i64 = 3;

/// What one scan did, and how long each stage took (the only non-deterministic part).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScanStats {
    pub insert: InsertStats,
    /// The cells whose skeleton was replaced; `None` when the scan touched nothing.
    pub zone: Option<CellRect>,
    /// The cells re-traced around the zone: nodes and edges wholly outside it are unchanged.
    pub dirty: Option<CellRect>,
    /// The cells thinned.
    pub region: Option<CellRect>,
    pub merge: MergeStats,
    pub insert_time: Duration,
    pub thin_time: Duration,
    pub graph_time: Duration,
    pub merge_time: Duration,
}

impl ScanStats {
    /// Insert + thin + graph + merge.
    pub fn total_time(&self) -> Duration {
        self.insert_time + self.thin_time + self.graph_time + self.merge_time
    }
}

/// The incremental mapping pipeline of the paper: each scan updates the grid, the free space of
/// a local region around the robot is thinned, and the result replaces the global skeleton and
/// graph in a zone around the scan (see the module docs for the design).
#[derive(Clone, Debug)]
pub struct Mapper {
    config: MappingConfig,
    grid: OccupancyGrid,
    store: SkeletonStore,
    graph: GlobalGraph,
    thinner: Thinner,
    scan_times: Vec<Duration>,
    windows_with_grid_max: usize,
    grid_bytes_peak: usize,
    /// Windows whose grid was dropped at least once.
    dropped: FastSet<WindowKey>,
}

impl Mapper {
    pub fn new(config: MappingConfig) -> Self {
        let geometry = config.grid.geometry;
        Self {
            grid: OccupancyGrid::new(config.grid.clone()),
            store: SkeletonStore::new(geometry),
            graph: GlobalGraph::new(geometry),
            thinner: Thinner::new(),
            scan_times: Vec::new(),
            windows_with_grid_max: 0,
            grid_bytes_peak: 0,
            dropped: FastSet::default(),
            config,
        }
    }

    pub fn config(&self) -> &MappingConfig {
        &self.config
    }

    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Maps one scan taken at `world_from_robot` (the caller's pose source: truth, odometry or
    /// a logged corrected pose).
    pub fn process(&mut self, frame: &SensorFrame, world_from_robot: Pose2) -> ScanStats {
        let started = Instant::now();
        let mut stats = ScanStats {
            insert: self.grid.insert_scan(&world_from_robot, &frame.scan),
            ..ScanStats::default()
        };
        let memory = self.grid.memory();
        self.windows_with_grid_max = self.windows_with_grid_max.max(memory.windows_with_grid);
        self.grid_bytes_peak = self.grid_bytes_peak.max(memory.grid_bytes);
        if stats.insert.windows_dropped > 0 {
            // Rare (once per window and departure): note which windows have lost their grid.
            self.dropped.extend(
                self.grid
                    .windows()
                    .into_iter()
                    .filter(|w| w.drops > 0)
                    .map(|w| w.key),
            );
        }
        stats.insert_time = started.elapsed();
        if let Some(touched) = stats.insert.touched {
            // Only a region beyond MAX_RASTER_CELLS fails, which the settings' bounds exclude.
            let _ = self.update_topology(touched, &mut stats);
        }
        self.scan_times.push(stats.total_time());
        stats
    }

    fn update_topology(
        &mut self,
        touched: CellRect,
        stats: &mut ScanStats,
    ) -> Result<(), GridError> {
        let cell_m = self.config.grid.geometry.cell_m();
        let influence_cells = (self.config.influence_m / cell_m).ceil() as i64;
        let margin_cells = (self.config.margin_m / cell_m).ceil() as i64;
        let zone = grow(touched, influence_cells);
        let region = grow(zone, margin_cells.max(DIRTY_RING_CELLS));
        let dirty = grow(zone, DIRTY_RING_CELLS);

        let started = Instant::now();
        let raster = self.grid.region(region.min, region.max)?;
        let mut skeleton = raster.free.clone();
        self.thinner.thin_in_place(&mut skeleton);
        stats.thin_time = started.elapsed();

        let started = Instant::now();
        let clearance = ClearanceMap::from_obstacles(&raster.occupied, cell_m);
        let (width, height) = (skeleton.width(), skeleton.height());
        let mut dense = BitGrid::new(width, height);
        self.store.fill(region, &mut dense);
        let mut replace = BitGrid::new(width, height);
        fill_rect(&mut replace, region, zone);
        self.distrust_revisited(
            &raster,
            &clearance,
            region,
            [&dense, &skeleton],
            &mut replace,
        );
        overwrite(&mut dense, &skeleton, &replace);
        stats.graph_time = started.elapsed();

        let started = Instant::now();
        self.store
            .replace_zone(zone, region, &skeleton, &replace, |c, r| {
                clearance.distance_sq_cells(c, r)
            });
        let view = SkeletonView {
            dense: &dense,
            rect: region,
            store: &self.store,
        };
        stats.merge = retrace(
            &mut self.graph,
            dirty,
            &view,
            &self.store,
            self.config.id_match_radius_m,
        );
        stats.merge_time = started.elapsed();
        stats.zone = Some(zone);
        stats.dirty = Some(dirty);
        stats.region = Some(region);
        Ok(())
    }

    /// Clears from `replace` the cells of windows whose grid was dropped and is being mapped
    /// again where the new grid has not yet seen enough around them (see `revisit`). Only cells
    /// on the old or the new skeleton (`skeletons`) matter: elsewhere nothing is replaced anyway.
    fn distrust_revisited(
        &self,
        raster: &LocalRaster,
        clearance: &ClearanceMap,
        region: CellRect,
        skeletons: [&BitGrid; 2],
        replace: &mut BitGrid,
    ) {
        let geometry = self.config.grid.geometry;
        let n = geometry.window_cells() as i64;
        let mut candidates = BitGrid::new(replace.width(), replace.height());
        let mut any = false;
        for key in self.store.window_keys_over(region) {
            if self.dropped.contains(&key) {
                let first = geometry.first_cell(key);
                let last = CellIndex::new(first.x + n - 1, first.y + n - 1);
                fill_rect(
                    &mut candidates,
                    region,
                    CellRect {
                        min: first,
                        max: last,
                    },
                );
                any = true;
            }
        }
        if !any {
            return;
        }
        for row in 0..candidates.height() {
            let (old, new, zone) = (
                skeletons[0].row_words(row),
                skeletons[1].row_words(row),
                replace.row_words(row),
            );
            for (w, word) in candidates.row_words_mut(row).iter_mut().enumerate() {
                *word &= (old[w] | new[w]) & zone[w];
            }
        }
        if candidates.count_ones() > 0 {
            let slack_cells = self.config.revisit_distrust_m / geometry.cell_m();
            distrust(raster, clearance, slack_cells, &candidates, replace);
        }
    }

    /// The global graph on the raster bounding its skeleton, and each node's stable id.
    pub fn graph_with_ids(&self) -> (Graph, Vec<u32>) {
        export(&self.graph, &self.store)
    }

    /// The global graph on the raster bounding its skeleton.
    pub fn graph(&self) -> Graph {
        self.graph_with_ids().0
    }

    /// The nodes of the global map by stable id.
    pub fn nodes(&self) -> impl Iterator<Item = &GlobalNode> {
        self.graph.nodes.values()
    }

    /// The global skeleton as one raster (image order) and the cells it covers; `None` while
    /// it is empty.
    pub fn skeleton(&self) -> Option<(BitGrid, CellRect)> {
        let cells = self.store.all_cells();
        let mut bounds = CellRect::of_cell(*cells.first()?);
        for &c in &cells {
            bounds.include(c);
        }
        let mut raster = BitGrid::new(bounds.width() as usize, bounds.height() as usize);
        self.store.fill(bounds, &mut raster);
        Some((raster, bounds))
    }

    /// The graph of thinning the current grid once, over every window that holds its cells (for
    /// the comparison with the incremental map, run with eviction off).
    pub fn batch_graph(&self) -> Result<Graph, GridError> {
        let geometry = self.grid.geometry();
        let n = geometry.window_cells() as i64;
        let mut bounds: Option<CellRect> = None;
        for info in self.grid.windows().into_iter().filter(|w| w.has_grid) {
            let first = geometry.first_cell(info.key);
            let last = CellIndex::new(first.x + n - 1, first.y + n - 1);
            let rect = bounds.get_or_insert(CellRect::of_cell(first));
            rect.include(first);
            rect.include(last);
        }
        let Some(bounds) = bounds else {
            return Ok(export(&GlobalGraph::new(*geometry), &SkeletonStore::new(*geometry)).0);
        };
        let raster = self.grid.region(bounds.min, bounds.max)?;
        let mut skeleton = raster.free.clone();
        Thinner::new().thin_in_place(&mut skeleton);
        let clearance = ClearanceMap::from_obstacles(&raster.occupied, geometry.cell_m());
        Ok(extract_graph(&skeleton, &raster.frame, &clearance))
    }

    /// Every scan's insert + thin + graph + merge time, in order.
    pub fn scan_times(&self) -> &[Duration] {
        &self.scan_times
    }

    pub fn memory(&self) -> MemoryReport {
        let grid = self.grid.memory();
        MemoryReport {
            windows_total: grid.windows_total,
            windows_with_grid_max: self.windows_with_grid_max,
            grid_bytes_peak: self.grid_bytes_peak,
            grid_bytes_full: grid.grid_bytes_full,
            topology_bytes: self.store.bytes() + self.graph.bytes(),
        }
    }
}

/// Copies into `target` the cells of `source` set in `replace`; all three cover one raster.
fn overwrite(target: &mut BitGrid, source: &BitGrid, replace: &BitGrid) {
    for row in 0..target.height() {
        let (from, mask) = (source.row_words(row), replace.row_words(row));
        for ((to, &f), &m) in target.row_words_mut(row).iter_mut().zip(from).zip(mask) {
            *to = (*to & !m) | (f & m);
        }
    }
}
