//! The mapper: one call per scan, from the scan to the merged global graph.

use std::time::{Duration, Instant};

use crate::frame::{LaserScan, SensorFrame};
use crate::geom::Pose2;
use crate::grid::{
    prepare_for_thinning, CellIndex, CellRect, EvictedCells, GridError, InsertStats, OccupancyGrid,
    WindowKey,
};
use crate::thinning::{BitGrid, Thinner};
use crate::topology::{ColumnClearance, Graph};

use super::export::export;
use super::global_graph::{GlobalGraph, GlobalNode};
use super::rebuild::window_groups;
use super::report::{MemoryReport, TopologyParts};
use super::retrace::retrace;
use super::skeleton_store::SkeletonStore;
use super::tracer::MergeStats;
use super::view::SkeletonView;
use super::MappingConfig;
use crate::fast_hash::{FastMap, FastSet};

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

/// How far around a dropped window free radii are measured, and the skeleton cells whose discs
/// seed it when it comes back lie, cells.
const SEED_REACH_CELLS: i64 = 40;

/// The ring just outside the zone where the new skeleton is compared with the stored one, cells.
const CHECK_RING_CELLS: i64 = 3;

/// The cells a zone skeleton cell must keep between its clearance disc and the region's border:
/// the thinning's 3 × 3 rule reads past the disc.
const BORDER_SLACK_CELLS: i64 = 3;

/// What one scan did, and how long each stage took (the only non-deterministic part).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScanStats {
    pub insert: InsertStats,
    /// The cells whose skeleton was replaced; `None` when the scan touched nothing.
    pub zone: Option<CellRect>,
    /// The cells re-traced around those of the zone whose skeleton changed: nodes and edges
    /// wholly outside it are unchanged. `None` when no skeleton cell changed.
    pub dirty: Option<CellRect>,
    /// The cells thinned.
    pub region: Option<CellRect>,
    /// How many times the zone grew past `influence_m`: the new skeleton differed from the
    /// stored one just outside it.
    pub zone_growths: u32,
    /// How many times a side's margin grew past the thinned margin: a skeleton cell of the zone
    /// lay nearer the region's border than to any cell not free.
    pub margin_growths: u32,
    /// Thinnings past the first (one per step that grew either or both).
    pub rethinnings: u32,
    /// Whether the zone or the margin had to grow past its cap (`influence_max_m`,
    /// `margin_max_m`, or the keep radius under `forget`): the checks still failed when growth
    /// stopped, so the incremental skeleton may differ from the batch one from this scan on.
    pub capped: bool,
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

/// One scan's thinned region and the patched global skeleton over it, between the graph and the
/// merge stages of [`Mapper::process`].
#[derive(Clone, Debug)]
pub struct LocalPatch {
    zone: CellRect,
    region: CellRect,
    skeleton: BitGrid,
    dense: BitGrid,
    /// The cells re-traced: those whose skeleton changed, grown by the ring; `None` when none
    /// did.
    changed: Option<CellRect>,
    /// Read at the zone's skeleton cells only.
    clearance: ColumnClearance,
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
    evicted_bytes_peak: usize,
    /// Windows whose grid was dropped at least once and forgotten (not kept as runs or states).
    dropped: FastSet<WindowKey>,
    /// Revisited windows whose new grid was seeded from the stored skeleton, with the drop count
    /// they had then (a window dropped again is seeded again when it comes back).
    seeded: FastMap<WindowKey, u32>,
    /// Where the last scan was taken: a grown region stays within the keep radius of it.
    robot: [f64; 2],
}

impl Mapper {
    /// `config` comes from [`MappingConfig::try_from`], which bounds what the store packs.
    pub fn new(config: MappingConfig) -> Self {
        let geometry = config.grid.geometry;
        assert!(
            geometry.window_cells() <= super::MAX_STORE_WINDOW_CELLS as usize,
            "windows of at most {} cells (MappingConfig::try_from checks it)",
            super::MAX_STORE_WINDOW_CELLS
        );
        Self {
            grid: OccupancyGrid::new(config.grid.clone()),
            // Free radii seed the revisits of windows that forgot their cells; none else needs them.
            store: SkeletonStore::new(
                geometry,
                config.grid.evict_far_windows && config.grid.evicted_cells == EvictedCells::Forget,
            ),
            graph: GlobalGraph::new(geometry),
            thinner: Thinner::new(),
            scan_times: Vec::new(),
            windows_with_grid_max: 0,
            grid_bytes_peak: 0,
            evicted_bytes_peak: 0,
            dropped: FastSet::default(),
            seeded: FastMap::default(),
            robot: [0.0; 2],
            config,
        }
    }

    pub fn config(&self) -> &MappingConfig {
        &self.config
    }

    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    pub fn into_grid(self) -> OccupancyGrid {
        self.grid
    }

    /// Maps one scan taken at `world_from_robot` (the caller's pose source: truth, odometry or
    /// a logged corrected pose).
    pub fn process(&mut self, frame: &SensorFrame, world_from_robot: Pose2) -> ScanStats {
        let mut stats = self.insert_stage(frame, world_from_robot);
        if let Some(touched) = stats.insert.touched {
            // Only a region beyond MAX_RASTER_CELLS fails, which the settings' bounds exclude.
            let _ = self.update_topology(touched, &mut stats);
        }
        self.scan_times.push(stats.total_time());
        stats
    }

    /// Measures, from the grid window `key` is about to drop, each of its skeleton cells' free
    /// radius: the distance to the nearest cell that is not free, out to [`SEED_REACH_CELLS`]
    /// (windows around it that hold no grid read as unknown but for the free space they
    /// remember, so the radius never overreaches).
    fn measure_free_radii(&mut self, key: WindowKey) {
        let geometry = self.config.grid.geometry;
        let reach = grow(geometry.cells_of(key), SEED_REACH_CELLS);
        // A window and its reach are far below MAX_RASTER_CELLS (the settings bound windows).
        let Ok(raster) = self.grid.region(reach.min, reach.max) else {
            return;
        };
        let mut not_free = raster.occupied;
        for row in 0..not_free.height() {
            let unknown = raster.unknown.row_words(row);
            for (word, &u) in not_free.row_words_mut(row).iter_mut().zip(unknown) {
                *word |= u;
            }
        }
        // A window around that forgot its cells reads as unknown, yet what it remembers was
        // free when it was last seen: without it, of two windows the one dropped second gets
        // small radii all along their seam.
        for other in self.store.window_keys_over(reach) {
            let forgot = (self.grid.window_info(other)).is_some_and(|w| !w.has_grid && w.drops > 0);
            if other != key && forgot {
                self.for_each_remembered_free(other, reach, |cell| {
                    let (col, row) = reach.col_row(cell);
                    not_free.set(col, row, false);
                });
            }
        }
        let distance = ColumnClearance::from_obstacles(&not_free);
        self.store
            .measure_free_radii(key, SEED_REACH_CELLS as u8, |cell| {
                let (col, row) = reach.col_row(cell);
                distance.distance_sq_cells(col, row)
            });
    }

    /// Seeds the grid of every window mapped again since its grid was dropped with the free
    /// space its stored skeleton stands for, once per return: each skeleton cell's free-radius
    /// disc (measured as its window dropped the grid) was free in the old grid, and a skeleton
    /// with its radii gives back most of the free space it was thinned from. Only unobserved
    /// cells are seeded, free at the clamp (see [`OccupancyGrid::seed_free`]): the new scans'
    /// evidence marks the unobserved rest and overrides a seed only as it would a cell seen free
    /// many times.
    /// Without it a revisit thins a wedge of new free space where the old grid had a whole
    /// room, and the local skeleton there cuts the old one. (Discs of clearance, the distance
    /// to the nearest wall, reach past frontiers into space never seen, and the skeleton of that
    /// invented free space is not the batch one.)
    fn seed_revisited(&mut self) {
        let mut keys: Vec<(WindowKey, u32)> = self
            .dropped
            .iter()
            .filter_map(|&key| {
                let info = self.grid.window_info(key)?;
                (info.has_grid && self.seeded.get(&key) != Some(&info.drops))
                    .then_some((key, info.drops))
            })
            .collect();
        keys.sort_unstable();
        for (key, drops) in keys {
            self.seeded.insert(key, drops);
            let free = self.remembered_free(key);
            self.grid.seed_free(key, &free);
        }
    }

    /// The free space of window `key` that the stored skeleton vouches for, what a revisit of it
    /// is seeded with (one flag per cell, row-major from its lower-left cell): the union of the
    /// open free-radius discs of the skeleton cells within 40 cells (`SEED_REACH_CELLS`) whose windows
    /// have dropped their grid. Empty (all false) before any has.
    pub fn remembered_free(&self, key: WindowKey) -> Vec<bool> {
        let geometry = self.config.grid.geometry;
        let n = geometry.window_cells() as i64;
        let window = geometry.cells_of(key);
        let mut free = vec![false; (n * n) as usize];
        self.for_each_remembered_free(key, window, |cell| {
            free[((cell.y - window.min.y) * n + (cell.x - window.min.x)) as usize] = true;
        });
        free
    }

    /// Calls `mark` on every cell of [`remembered_free`](Self::remembered_free)`(key)` that lies
    /// in `clip` (a cell may come more than once).
    fn for_each_remembered_free(
        &self,
        key: WindowKey,
        clip: CellRect,
        mut mark: impl FnMut(CellIndex),
    ) {
        let window = self.config.grid.geometry.cells_of(key);
        let (lo, hi) = (
            CellIndex::new(window.min.x.max(clip.min.x), window.min.y.max(clip.min.y)),
            CellIndex::new(window.max.x.min(clip.max.x), window.max.y.min(clip.max.y)),
        );
        for q in self.store.cells_in(grow(window, SEED_REACH_CELLS)) {
            let Some(quarters) = self.store.free_radius_quarter_cells(q) else {
                continue;
            };
            // The cells strictly nearer than the (rounded down) distance to the nearest cell
            // that was not free: 16 d² < (4 r)².
            let quarters_sq = i64::from(quarters) * i64::from(quarters);
            let r = i64::from(quarters) / 4 + 1;
            for y in (q.y - r).max(lo.y)..=(q.y + r).min(hi.y) {
                for x in (q.x - r).max(lo.x)..=(q.x + r).min(hi.x) {
                    let (dx, dy) = (x - q.x, y - q.y);
                    if 16 * (dx * dx + dy * dy) < quarters_sq {
                        mark(CellIndex::new(x, y));
                    }
                }
            }
        }
    }

    /// The zone whose skeleton a scan that `touched` these cells replaces, and the region
    /// thinned around it.
    fn zone_and_region(&self, touched: CellRect) -> (CellRect, CellRect) {
        let [influence, margin] = self.default_growth();
        let zone = grow(touched, influence);
        (zone, grow(zone, margin))
    }

    /// The zone's and the margin's growth from the settings, cells, before any check grows them.
    fn default_growth(&self) -> [i64; 2] {
        let cells = |m: f64| (m / self.config.grid.geometry.cell_m()).ceil() as i64;
        [
            cells(self.config.influence_m),
            cells(self.config.thinned_margin_m).max(DIRTY_RING_CELLS),
        ]
    }

    fn update_topology(
        &mut self,
        touched: CellRect,
        stats: &mut ScanStats,
    ) -> Result<(), GridError> {
        let patch = self.local_patch(touched, stats)?;
        self.merge_patch(&patch, stats);
        Ok(())
    }

    /// Stages 1 of [`process`](Self::process): inserts a scan into the grid (and seeds revisited
    /// windows); the stats say which cells it touched. For benches of the stages: `process` is
    /// this, then [`local_patch`](Self::local_patch), then [`merge_patch`](Self::merge_patch).
    pub fn insert_stage(&mut self, frame: &SensorFrame, world_from_robot: Pose2) -> ScanStats {
        let started = Instant::now();
        self.robot = world_from_robot.translation();
        // Windows that keep their cells come back as they were: not revisits from empty.
        let forgets = self.config.grid.evicted_cells == EvictedCells::Forget;
        if forgets {
            for key in self.grid.windows_to_evict(world_from_robot.translation()) {
                self.measure_free_radii(key);
            }
        }
        let mut stats = ScanStats {
            insert: self.grid.insert_scan(&world_from_robot, &frame.scan),
            ..ScanStats::default()
        };
        if let (true, Some(touched)) = (forgets, stats.insert.touched) {
            // Every window the scan's region reaches is thinned: one that forgot its cells and
            // is not touched by the scan would read as unknown there, and the skeleton thinned
            // beside it would not be the batch one. It gets a grid back, to be seeded below.
            let (_, region) = self.zone_and_region(touched);
            self.grid.revive_over(region);
        }
        let memory = self.grid.memory();
        self.windows_with_grid_max = self.windows_with_grid_max.max(memory.windows_with_grid);
        self.grid_bytes_peak = self.grid_bytes_peak.max(memory.grid_bytes);
        self.evicted_bytes_peak = self.evicted_bytes_peak.max(memory.evicted_bytes);
        if stats.insert.windows_dropped > 0 && forgets {
            // Rare (once per window and departure): note which windows have lost their grid.
            self.dropped.extend(
                self.grid
                    .windows()
                    .into_iter()
                    .filter(|w| w.drops > 0)
                    .map(|w| w.key),
            );
        }
        if !self.dropped.is_empty() {
            self.seed_revisited();
        }
        stats.insert_time = started.elapsed();
        stats
    }

    /// Stages 2 and 3 (thin, graph): thins the region around the cells a scan `touched` and
    /// patches the global skeleton over it. The zone and the margin start at their settings and
    /// grow, up to their caps, while the checks of `grown` fail: wide halls need
    /// more than the fixed ones. Changes no map but for reviving, where windows forget their
    /// cells, those a grown region reaches (as [`insert_stage`](Self::insert_stage) does for
    /// the default one). Fails only for a region beyond MAX_RASTER_CELLS, which the settings
    /// exclude.
    pub fn local_patch(
        &mut self,
        touched: CellRect,
        stats: &mut ScanStats,
    ) -> Result<LocalPatch, GridError> {
        self.patch_of(touched, stats, PatchOf::Scan)
    }

    /// [`local_patch`](Self::local_patch) of cells a scan touched, or of rebuilt windows: those
    /// may lie anywhere, so their region is not held to the keep radius, and any window of it
    /// that forgot its cells gets them back first.
    fn patch_of(
        &mut self,
        touched: CellRect,
        stats: &mut ScanStats,
        of: PatchOf,
    ) -> Result<LocalPatch, GridError> {
        let cell_m = self.config.grid.geometry.cell_m();
        let cells = |m: f64| (m / cell_m).ceil() as i64;
        let [mut influence, margin] = self.default_growth();
        // Each side's margin grows on its own: a wide hall is mostly on one side of a scan.
        let mut margins = [margin; 4];
        let caps = Growth {
            influence: cells(self.config.influence_max_m).max(influence),
            margin: cells(self.config.margin_max_m).max(margin),
            total: match of {
                PatchOf::Scan => self.growth_limit_cells(touched),
                PatchOf::Rebuild => i64::MAX,
            },
        };
        loop {
            let zone = grow(touched, influence);
            let region = grow_sides(zone, margins);
            if stats.rethinnings > 0 || of == PatchOf::Rebuild {
                self.revive_for(region);
            }
            let started = Instant::now();
            let raster = self.grid.region(region.min, region.max)?;
            let mut skeleton = raster.free.clone();
            // The region reaches a cell past the largest hole closed beyond the zone, so it
            // holds whole every hole that reaches into the zone and that the batch closes.
            prepare_for_thinning(&mut skeleton, &raster.occupied, self.config.hole_limits);
            let thinned_from = skeleton.clone();
            self.thinner.thin_in_place(&mut skeleton);
            stats.thin_time += started.elapsed();

            let started = Instant::now();
            let (width, height) = (skeleton.width(), skeleton.height());
            let mut dense = BitGrid::new(width, height);
            self.store.fill(region, &mut dense);
            let rects = [zone, region];
            let grown = grown(
                &thinned_from,
                &skeleton,
                &dense,
                rects,
                (influence, margins),
                &caps,
            );
            stats.graph_time += started.elapsed();
            let grown = match grown {
                Next::Done => None,
                Next::Capped => {
                    stats.capped = true;
                    None
                }
                Next::Grow(influence, margins) => Some((influence, margins)),
            };
            if let Some((next_influence, next_margins)) = grown {
                stats.zone_growths += u32::from(next_influence > influence);
                stats.margin_growths += u32::from(next_margins != margins);
                stats.rethinnings += 1;
                (influence, margins) = (next_influence, next_margins);
                continue;
            }
            let started = Instant::now();
            let clearance = ColumnClearance::from_obstacles(&raster.occupied);
            let mut in_zone = BitGrid::new(width, height);
            fill_rect(&mut in_zone, region, zone);
            let changed = changed_cells(&dense, &skeleton, &in_zone, region)
                .map(|cells| grow(cells, DIRTY_RING_CELLS));
            overwrite(&mut dense, &skeleton, &in_zone);
            stats.graph_time += started.elapsed();
            return Ok(LocalPatch {
                zone,
                region,
                skeleton,
                dense,
                changed,
                clearance,
            });
        }
    }

    /// How far the touched rectangle may grow, zone and margin together, cells: unbounded
    /// unless windows forget their cells, and then so far that the region's corners stay
    /// within the keep radius of the robot (its windows keep their grid).
    fn growth_limit_cells(&self, touched: CellRect) -> i64 {
        let grid = &self.config.grid;
        if !(grid.evict_far_windows && grid.evicted_cells == EvictedCells::Forget) {
            return i64::MAX;
        }
        let cell_m = grid.geometry.cell_m();
        let [x, y] = self.robot;
        let a = (x - touched.min.x as f64 * cell_m).max((touched.max.x + 1) as f64 * cell_m - x);
        let b = (y - touched.min.y as f64 * cell_m).max((touched.max.y + 1) as f64 * cell_m - y);
        // The growth g with (a + g)² + (b + g)² = R², a cell short for rounding.
        let r = grid.keep_radius_m;
        let g = (-(a + b) + (2.0 * r * r - (a - b) * (a - b)).max(0.0).sqrt()) / 2.0;
        (g / cell_m).floor() as i64 - 1
    }

    /// Gives every window of `region` that forgot its cells a grid back, seeded (see
    /// [`insert_stage`](Self::insert_stage)).
    fn revive_for(&mut self, region: CellRect) {
        if self.config.grid.evicted_cells == EvictedCells::Forget
            && self.grid.revive_over(region) > 0
        {
            self.seed_revisited();
        }
    }

    /// Rebuilds the cells of `windows` from `scans`, every scan reaching them at its pose now
    /// (see [`OccupancyGrid::rebuild_windows`]), and redoes the skeleton and the graph over
    /// them, a patch per group of adjacent windows. Returns each scan's touched rectangle.
    /// Windows beyond the keep radius drop their cells again at the next scan.
    pub(crate) fn rebuild<'a>(
        &mut self,
        windows: &FastSet<WindowKey>,
        scans: impl IntoIterator<Item = (&'a Pose2, &'a LaserScan)>,
    ) -> Vec<Option<CellRect>> {
        let touched = self.grid.rebuild_windows(windows, scans);
        // A rebuilt window holds every scan that reaches it: seeding it from the skeleton of
        // the old poses would add free space where they had it.
        for &key in windows {
            if let Some(info) = self
                .grid
                .window_info(key)
                .filter(|_| self.dropped.contains(&key))
            {
                self.seeded.insert(key, info.drops);
            }
        }
        self.redo_windows(windows);
        touched
    }

    /// Moves the cells of `moved` scans (each from the pose it was written at to its pose now,
    /// see [`OccupancyGrid::move_scan`]) and redoes the skeleton and graph over `windows`, the
    /// windows those cells were and are in; each scan's touched rectangle now. The cheap
    /// rebuild, for a solve in the middle of a run; `None` where a window of them forgot its
    /// cells (only [`Mapper::rebuild`] gives it what every scan wrote there).
    pub(crate) fn rebuild_moved<'a>(
        &mut self,
        windows: &FastSet<WindowKey>,
        moved: impl IntoIterator<Item = (&'a Pose2, &'a Pose2, &'a LaserScan)>,
    ) -> Option<Vec<Option<CellRect>>> {
        if windows.iter().any(|key| self.dropped.contains(key)) {
            return None;
        }
        let touched = (moved.into_iter())
            .map(|(was, is, scan)| self.grid.move_scan(was, is, scan))
            .collect();
        self.redo_windows(windows);
        Some(touched)
    }

    /// Redoes the skeleton and graph over each group of adjacent `windows`.
    fn redo_windows(&mut self, windows: &FastSet<WindowKey>) {
        for rect in window_groups(windows, &self.config.grid.geometry) {
            let mut stats = ScanStats::default();
            // Only a region beyond MAX_RASTER_CELLS fails: the windows of a map within the
            // world's extent limit, grown by the capped zone and margin, stay below it.
            if let Ok(patch) = self.patch_of(rect, &mut stats, PatchOf::Rebuild) {
                self.merge_patch(&patch, &mut stats);
            }
        }
    }

    /// Stage 4 (merge): writes a [`LocalPatch`] into the skeleton store and re-traces the global
    /// graph around it.
    pub fn merge_patch(&mut self, patch: &LocalPatch, stats: &mut ScanStats) {
        let started = Instant::now();
        let clearance = &patch.clearance;
        self.store
            .replace_zone(patch.zone, patch.region, &patch.skeleton, |c, r| {
                clearance.distance_sq_cells(c, r)
            });
        let view = SkeletonView {
            dense: &patch.dense,
            rect: patch.region,
            store: &self.store,
        };
        // Where the skeleton did not change, neither did its nodes: only the changed cells'
        // neighbourhood is re-traced (links read 3 × 3, clusters follow links).
        if let Some(dirty) = patch.changed {
            stats.merge = retrace(
                &mut self.graph,
                dirty,
                &view,
                &self.store,
                self.config.id_match_radius_m,
            );
        }
        stats.merge_time = started.elapsed();
        stats.zone = Some(patch.zone);
        stats.dirty = patch.changed;
        stats.region = Some(patch.region);
    }

    /// The global graph on the raster bounding its skeleton, and each node's stable id.
    pub fn graph_with_ids(&self) -> (Graph, Vec<u32>) {
        export(&self.graph, &self.store)
    }

    /// The global graph on the raster bounding its skeleton.
    pub fn graph(&self) -> Graph {
        self.graph_with_ids().0
    }

    /// The nodes of the global map, in stable-id order.
    pub fn nodes(&self) -> Vec<GlobalNode> {
        self.graph.nodes()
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

    /// The graph of thinning the current grid once, over every window that holds its cells, its
    /// holes closed as the mapper closes them (for the comparison with the incremental map, run
    /// with eviction off).
    pub fn batch_graph(&self) -> Graph {
        super::batch::batch_graph(&self.grid, self.config.hole_limits)
    }

    /// Every scan's insert + thin + graph + merge time, in order.
    pub fn scan_times(&self) -> &[Duration] {
        &self.scan_times
    }

    pub fn memory(&self) -> MemoryReport {
        let grid = self.grid.memory();
        let [nodes, index] = self.graph.bytes_by_part();
        // The store encodes its written-back windows to count them: once.
        let skeleton_bytes = self.store.bytes();
        let topology_bytes = skeleton_bytes + self.graph.bytes();
        MemoryReport {
            windows_total: grid.windows_total,
            windows_with_grid_max: self.windows_with_grid_max,
            grid_bytes_peak: self.grid_bytes_peak,
            grid_bytes_full: grid.grid_bytes_full,
            topology_bytes,
            topology_parts: TopologyParts {
                skeleton_cells: self.store.cell_count(),
                skeleton_bytes,
                nodes: self.graph.node_count(),
                node_bytes: nodes,
                window_index_bytes: index,
                decoded_windows_bytes_peak: self.store.decoded_bytes_peak(),
            },
            evicted_bytes_peak: self.evicted_bytes_peak,
            kept_bytes: topology_bytes + self.evicted_bytes_peak,
        }
    }
}

/// What the checks of one thinning ask for.
enum Next {
    /// Both hold.
    Done,
    /// The zone to this many cells past the touched rectangle, the margins to these.
    Grow(i64, [i64; 4]),
    /// A check fails, but the zone and the margins are at their caps.
    Capped,
}

/// The checks of an adaptive zone and margin, on the free space `thinned_from` of `region`, its
/// thinned `skeleton` and the stored skeleton `stored` over it: the zone's and the margin's next
/// growth (cells, the margin per side), [`Next::Done`] when both checks pass, or
/// [`Next::Capped`] when one fails and neither may grow further.
/// - margin: thinning moves the skeleton up to about the clearance (to the nearest cell not
///   free) away, and the region's border is a wall to it; a skeleton cell of the zone (and of
///   the ring checked outside it) must be nearer a cell not free than the border, by
///   [`BORDER_SLACK_CELLS`];
/// - zone: the new skeleton must equal the stored one in the ring of [`CHECK_RING_CELLS`] just
///   outside the zone, else the change reached past it (doubled each time).
fn grown(
    thinned_from: &BitGrid,
    skeleton: &BitGrid,
    stored: &BitGrid,
    [zone, region]: [CellRect; 2],
    (influence, margins): (i64, [i64; 4]),
    caps: &Growth,
) -> Next {
    let mut not_free = thinned_from.clone();
    not_free.invert();
    // Read at the ring's skeleton cells only.
    let to_not_free = ColumnClearance::from_obstacles(&not_free);
    let ring = grow(zone, CHECK_RING_CELLS);
    let (width, height) = (skeleton.width() as i64, skeleton.height() as i64);
    // The deficit of each side's margin: how much farther its border must be, cells.
    let mut deficits = [0i64; 4];
    let mut changed = false;
    for (col, row) in skeleton.iter_ones() {
        let (c, r) = (col as i64, row as i64);
        let cell = CellIndex::new(region.min.x + c, region.max.y - r);
        if !ring.contains(cell) {
            continue;
        }
        // To the left, right, bottom and top borders (row 0 is the top).
        let borders = [c + 1, width - c, height - r, r + 1];
        let border = borders.into_iter().fold(i64::MAX, i64::min);
        let within = border - BORDER_SLACK_CELLS - 1;
        let nearest = ceil_distance(to_not_free.distance_sq_cells(col, row));
        if nearest.is_none_or(|d| d > within) {
            let reach = nearest.map_or(i64::MAX, |d| d + BORDER_SLACK_CELLS);
            for (deficit, side) in deficits.iter_mut().zip(borders) {
                if reach >= side {
                    *deficit = (*deficit).max(reach.saturating_sub(side).max(1));
                }
            }
        }
        changed |= !zone.contains(cell) && !stored.get(col, row);
    }
    // Cells of the old skeleton the new one lost in the ring.
    for (col, row) in stored.iter_ones() {
        let cell = CellIndex::new(region.min.x + col as i64, region.max.y - row as i64);
        changed |= ring.contains(cell) && !zone.contains(cell) && !skeleton.get(col, row);
    }
    // Where windows forget their cells, the region stays within the keep radius.
    let margin_cap = caps.margin.min(caps.total - influence);
    let mut margins_next = margins;
    for (next, deficit) in margins_next.iter_mut().zip(deficits) {
        // Half as much again: the distance was measured in the old region, often short of the
        // true one, and each step is a thinning more.
        let step = deficit.saturating_add(deficit / 2);
        *next = next.saturating_add(step).min(margin_cap).max(*next);
    }
    // Where the margin grows, the ring's skeleton may be the border's: it decides once the
    // margin holds.
    let widest = margins.into_iter().fold(0, i64::max);
    let influence_next = if changed && margins_next == margins {
        (2 * influence)
            .max(1)
            .min(caps.influence)
            .min(caps.total - widest)
    } else {
        influence
    }
    .max(influence);
    if influence_next > influence || margins_next != margins {
        Next::Grow(influence_next, margins_next)
    } else if changed || deficits.iter().any(|&d| d > 0) {
        Next::Capped
    } else {
        Next::Done
    }
}

/// The distance from a cell to the nearest set cell, rounded up, cells, from its squared
/// distance in cells² (`None`: the raster has none).
fn ceil_distance(distance_sq_cells: Option<u64>) -> Option<i64> {
    let d2 = distance_sq_cells?;
    let d = d2.isqrt();
    Some((d + u64::from(d * d < d2)) as i64)
}

/// What a patch of the skeleton is redone for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PatchOf {
    /// The cells a scan just inserted touched, around the robot.
    Scan,
    /// Windows rebuilt after their scans' poses moved, anywhere.
    Rebuild,
}

/// The caps of the zone's and the margin's growth and of both together, cells.
struct Growth {
    influence: i64,
    margin: i64,
    total: i64,
}

/// Grows a rectangle by the given cells on its left, right, bottom and top.
fn grow_sides(rect: CellRect, [left, right, bottom, top]: [i64; 4]) -> CellRect {
    CellRect {
        min: CellIndex::new(rect.min.x - left, rect.min.y - bottom),
        max: CellIndex::new(rect.max.x + right, rect.max.y + top),
    }
}

/// The bounding rectangle of the cells of `raster` where `old` and `new` differ within `mask`
/// (all three cover `raster` in image order); `None` where they agree.
fn changed_cells(
    old: &BitGrid,
    new: &BitGrid,
    mask: &BitGrid,
    raster: CellRect,
) -> Option<CellRect> {
    let mut bounds: Option<CellRect> = None;
    for row in 0..old.height() {
        let words = (old.row_words(row).iter().zip(new.row_words(row))).zip(mask.row_words(row));
        for (w, ((&a, &b), &m)) in words.enumerate() {
            let differ = (a ^ b) & m;
            if differ == 0 {
                continue;
            }
            let first = raster.cell_at(64 * w + differ.trailing_zeros() as usize, row);
            let last = raster.cell_at(64 * w + 63 - differ.leading_zeros() as usize, row);
            let rect = bounds.get_or_insert(CellRect::of_cell(first));
            rect.include(first);
            rect.include(last);
        }
    }
    bounds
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

/// Sets the cells of `rect` (clipped to `raster`) in `grid`, which covers `raster` in image order.
fn fill_rect(grid: &mut BitGrid, raster: CellRect, rect: CellRect) {
    let (x0, x1) = (rect.min.x.max(raster.min.x), rect.max.x.min(raster.max.x));
    let (y0, y1) = (rect.min.y.max(raster.min.y), rect.max.y.min(raster.max.y));
    if x0 > x1 || y0 > y1 {
        return;
    }
    let (c0, c1) = ((x0 - raster.min.x) as usize, (x1 - raster.min.x) as usize);
    for y in y0..=y1 {
        let words = grid.row_words_mut(raster.row_of(y));
        for (w, word) in words.iter_mut().enumerate().take(c1 / 64 + 1).skip(c0 / 64) {
            let lo = (c0.max(64 * w) - 64 * w) as u32;
            let hi = (c1.min(64 * w + 63) - 64 * w) as u32;
            *word |= (u64::MAX >> (63 - hi)) & (u64::MAX << lo);
        }
    }
}
