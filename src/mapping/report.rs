//! What a run reports about its map: memory, the graph's shape, incremental against batch, and
//! the per-scan times (issue 4's report.json fields, by these names).

use std::time::Duration;

use serde::Serialize;

use crate::grid::{
    close_holes, holes, open, CellIndex, CellRect, GridConfig, HoleLimits, Holes, LocalRaster,
};
use crate::thinning::BitGrid;
use crate::topology::{ClearanceMap, Graph, NodeKind};

/// Memory of the grid and of the topology.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct MemoryReport {
    /// Windows ever touched.
    pub windows_total: usize,
    /// The most windows holding their cells at once, after any scan.
    pub windows_with_grid_max: usize,
    /// The most bytes of grid cells held at once.
    pub grid_bytes_peak: usize,
    /// What the cells of every window touched would take.
    pub grid_bytes_full: usize,
    /// The global topology as stored: the per-window skeleton, the nodes and their index (edges
    /// are the skeleton's chains between nodes, traced when the graph is read, not stored).
    pub topology_bytes: usize,
    /// Where `topology_bytes` go.
    pub topology_parts: TopologyParts,
    /// The most bytes of copies evicted windows held at once (0 unless the grid keeps them,
    /// `evicted_cells: run_length` or `states`).
    pub evicted_bytes_peak: usize,
    /// What the map keeps beside the grids near the robot: the topology at the end plus the
    /// most copies of evicted cells held at once (`topology_bytes` + `evicted_bytes_peak`; the
    /// two need not peak together, so this bounds what is held at once from above). What
    /// eviction saves is `grid_bytes_full` against this.
    pub kept_bytes: usize,
}

/// The parts of [`MemoryReport::topology_bytes`], as allocated, and what they hold.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TopologyParts {
    pub skeleton_cells: usize,
    /// The per-window skeleton, chain-coded: cells, clearances, free radii.
    pub skeleton_bytes: usize,
    pub nodes: usize,
    /// Nodes: each one's id and kind (its cells are in the window index).
    pub node_bytes: usize,
    /// Which node cells each window holds.
    pub window_index_bytes: usize,
    /// Not in `topology_bytes`: the most bytes the skeleton's recently used windows took
    /// decoded at once, scratch rebuilt from the packed ones.
    pub decoded_windows_bytes_peak: usize,
}

/// The free space that was thinned, read for what makes the graph's cycles.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TopologyReport {
    /// The holes of the free space the batch graph is thinned from, after every stage.
    pub holes: Holes,
    /// The same of the raw grid: the paper's sensor model (rays alone), no stage.
    pub holes_raw: Holes,
    /// Each stage in pipeline order, on or off, and what it did to the holes; each hole is one
    /// loop of the batch graph, so `loops_removed` is the stage's effect on its cycle rank.
    pub stages: Vec<StageEffect>,
}

/// What one stage did to the holes of the full grid.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct StageEffect {
    /// `free_wedge` (grid), `open_free_space`, `close_unknown_holes`, `small_obstacles`
    /// (mapping.holes).
    pub stage: &'static str,
    pub on: bool,
    /// The holes after this stage and every one before it.
    pub holes_after: Holes,
    /// Holes before the stage less holes after (negative if it made some).
    pub loops_removed: i64,
}

impl TopologyReport {
    /// The holes of the raw grid's raster (`raw`: rays alone) and of the mapped grid's
    /// (`mapped`: with the free wedge where on), then with the free-space stages of `limits`
    /// one after the other (opening, then closing holes); none while nothing was mapped.
    pub fn of(
        raw: Option<&LocalRaster>,
        mapped: Option<&LocalRaster>,
        free_wedge: bool,
        limits: HoleLimits,
    ) -> Self {
        let holes_raw = raw.map(LocalRaster::holes).unwrap_or_default();
        let mut stages = Vec::new();
        let mut before = holes_raw;
        let mut push = |stage, on, after: Holes| {
            stages.push(StageEffect {
                stage,
                on,
                holes_after: after,
                loops_removed: before.total as i64 - after.total as i64,
            });
            before = after;
        };
        push(
            "free_wedge",
            free_wedge,
            mapped.map(LocalRaster::holes).unwrap_or_default(),
        );
        let opened = mapped.map(|raster| {
            let free = match limits.open_radius {
                Some(radius) => open(&raster.free, radius),
                None => raster.free.clone(),
            };
            (free, &raster.occupied)
        });
        let opened_holes = opened
            .as_ref()
            .map_or_else(Holes::default, |(free, occupied)| holes(free, occupied));
        push(
            "open_free_space",
            limits.open_radius.is_some(),
            opened_holes,
        );
        // The two kinds are closed apart (filling one hole leaves the others as they were), so
        // one closing gives both stages: each removes the holes of its kind it closed.
        let closed = opened.map_or_else(Holes::default, |(mut free, occupied)| {
            close_holes(&mut free, occupied, limits)
        });
        let unknown_closed = Holes {
            total: opened_holes.total - closed.unknown_only,
            unknown_only: opened_holes.unknown_only - closed.unknown_only,
            ..opened_holes
        };
        push(
            "close_unknown_holes",
            limits.unknown_only.is_some(),
            unknown_closed,
        );
        let holes = Holes {
            total: unknown_closed.total - closed.with_occupied,
            with_occupied: unknown_closed.with_occupied - closed.with_occupied,
            ..unknown_closed
        };
        push("small_obstacles", limits.with_occupied.is_some(), holes);
        Self {
            holes,
            holes_raw,
            stages,
        }
    }
}

/// The shape of a graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct GraphSummary {
    pub nodes: usize,
    pub junctions: usize,
    pub end_points: usize,
    pub edges: usize,
    /// Cycle rank E − V + C.
    pub cycles: usize,
}

impl GraphSummary {
    pub fn of(graph: &Graph) -> Self {
        Self {
            nodes: graph.nodes.len(),
            junctions: graph.count_kind(NodeKind::Junction),
            end_points: graph.count_kind(NodeKind::End),
            edges: graph.edges.len(),
            cycles: graph.cycle_rank(),
        }
    }
}

/// The incremental global graph against thinning the final grid once.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IncrementalVsBatch {
    pub cycle_rank_equal: bool,
    pub junctions_incremental: usize,
    pub junctions_batch: usize,
    /// Hausdorff distance between the two graphs' cells (every node and edge cell), metres;
    /// 0 when both are empty, infinite (null in JSON) when only one is.
    pub hausdorff_m: f64,
    /// Why the eviction mode can break the law by design (`GridConfig::why_not_exact`); null
    /// where eviction changes memory only, so any difference is the mapper's.
    pub why_not_exact: Option<&'static str>,
}

impl IncrementalVsBatch {
    /// The two graphs compared, as if eviction changed memory only.
    pub fn compare(incremental: &Graph, batch: &Graph) -> Self {
        Self {
            cycle_rank_equal: incremental.cycle_rank() == batch.cycle_rank(),
            junctions_incremental: incremental.count_kind(NodeKind::Junction),
            junctions_batch: batch.count_kind(NodeKind::Junction),
            hausdorff_m: hausdorff_m(incremental, batch),
            why_not_exact: None,
        }
    }

    /// The law as issue 19 states it: equal cycle rank, and the graphs within
    /// [`Self::LAW_HAUSDORFF_M`] of each other.
    pub fn holds(&self) -> bool {
        self.cycle_rank_equal && self.hausdorff_m <= Self::LAW_HAUSDORFF_M
    }

    /// The law's Hausdorff bound, metres (two 10 cm cells).
    pub const LAW_HAUSDORFF_M: f64 = 0.2;

    /// The comparison of an incremental map built under `grid`'s eviction.
    pub fn under(self, grid: &GridConfig) -> Self {
        Self {
            why_not_exact: grid.why_not_exact(),
            ..self
        }
    }
}

/// The global cells of a graph's nodes and edges (its frame lies on the grid's lattice).
fn graph_cells(graph: &Graph) -> Vec<CellIndex> {
    let frame = &graph.frame;
    let to_global = |c: &crate::topology::Cell| {
        let p = frame.cell_center_in_world(c.col(), c.row());
        CellIndex::new(
            (p[0] / frame.resolution_m).floor() as i64,
            (p[1] / frame.resolution_m).floor() as i64,
        )
    };
    graph
        .nodes
        .iter()
        .flat_map(|n| n.cells.iter())
        .chain(graph.edges.iter().flat_map(|e| e.cells.iter()))
        .map(to_global)
        .collect()
}

/// The Hausdorff distance between two graphs' cell sets, exact on the lattice: a distance
/// transform of each set, read at the other's cells.
pub fn hausdorff_m(a: &Graph, b: &Graph) -> f64 {
    let (cells_a, cells_b) = (graph_cells(a), graph_cells(b));
    let (Some(&first), false) = (
        cells_a.first().or(cells_b.first()),
        cells_a.is_empty() && cells_b.is_empty(),
    ) else {
        return 0.0;
    };
    if cells_a.is_empty() || cells_b.is_empty() {
        return f64::INFINITY;
    }
    let mut bounds = CellRect::of_cell(first);
    for &c in cells_a.iter().chain(&cells_b) {
        bounds.include(c);
    }
    let (width, height) = (bounds.width() as usize, bounds.height() as usize);
    let directed = |from: &[CellIndex], to: &[CellIndex]| {
        let mut targets = BitGrid::new(width, height);
        for &c in to {
            let (col, row) = bounds.col_row(c);
            targets.set(col, row, true);
        }
        let distance = ClearanceMap::from_obstacles(&targets, a.frame.resolution_m);
        from.iter()
            .map(|&c| {
                let (col, row) = bounds.col_row(c);
                distance.clearance_m(col, row)
            })
            .fold(0.0, f64::max)
    };
    directed(&cells_a, &cells_b).max(directed(&cells_b, &cells_a))
}

/// How often the adaptive zone and margin grew over a run, each growth a thinning more: what
/// the law "incremental = batch" costs in wide halls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct GrowthCounts {
    /// Scans whose zone grew past `influence_m`, whose margin grew past the thinned margin.
    pub scans_zone_grown: usize,
    pub scans_margin_grown: usize,
    /// Thinnings beyond the first, over all scans.
    pub extra_thinnings: usize,
    /// Scans whose zone or margin stopped at its cap with a check still failing: where the
    /// law "incremental = batch" may fail by the caps, not by a fault of the mapper.
    pub scans_capped: usize,
}

impl GrowthCounts {
    /// Counts a scan whose zone grew `zone` times, margin `margin` times, thinned `rethinnings`
    /// times more and stopped at a cap or not (`ScanStats`' counts).
    pub fn add(&mut self, [zone, margin, rethinnings]: [u32; 3], capped: bool) {
        self.scans_zone_grown += usize::from(zone > 0);
        self.scans_margin_grown += usize::from(margin > 0);
        self.extra_thinnings += rethinnings as usize;
        self.scans_capped += usize::from(capped);
    }
}

/// Where the per-scan time goes: each stage's mean over the scans, ms (wall-clock).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    pub insert_ms: f64,
    pub thin_ms: f64,
    pub graph_ms: f64,
    pub merge_ms: f64,
}

impl StageTimes {
    /// The means over the scans of each one's insert, thin, graph and merge times.
    pub fn mean_of(scans: impl IntoIterator<Item = [Duration; 4]>) -> Self {
        let (mut sums, mut n) = ([0.0; 4], 0usize);
        for times in scans {
            for (sum, t) in sums.iter_mut().zip(times) {
                *sum += t.as_secs_f64() * 1e3;
            }
            n += 1;
        }
        let [insert_ms, thin_ms, graph_ms, merge_ms] = sums.map(|t| t / n.max(1) as f64);
        Self {
            insert_ms,
            thin_ms,
            graph_ms,
            merge_ms,
        }
    }
}

/// Per-scan times as the report gives them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ScanTiming {
    pub scans: usize,
    pub per_scan_ms_p50: f64,
    pub per_scan_ms_p99: f64,
}

impl ScanTiming {
    /// Nearest-rank percentiles of `times` (zero when there are none).
    pub fn of(times: &[Duration]) -> Self {
        let mut ms: Vec<f64> = times.iter().map(|t| t.as_secs_f64() * 1e3).collect();
        ms.sort_unstable_by(f64::total_cmp);
        let percentile = |p: f64| {
            if ms.is_empty() {
                return 0.0;
            }
            let rank = ((p / 100.0) * ms.len() as f64).ceil() as usize;
            ms[rank.clamp(1, ms.len()) - 1]
        };
        Self {
            scans: times.len(),
            per_scan_ms_p50: percentile(50.0),
            per_scan_ms_p99: percentile(99.0),
        }
    }
}
