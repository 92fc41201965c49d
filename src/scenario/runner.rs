//! Running a scenario: simulate, map every scan, compare with batch thinning, judge the checks.

use std::time::Instant;

use super::check::Metric;
use super::report::{Report, RunFacts, Timing};
use super::{PoseSourceSpec, Scenario, ScenarioError};
use crate::grid::{CellIndex, CellRect, OccupancyGrid};
use crate::mapping::{GraphSummary, IncrementalVsBatch, Mapper, ScanTiming};
use crate::sim::SimEvent;
use crate::thinning::Thinner;
use crate::topology::{extract_graph, ClearanceMap, Graph};

/// How a run differs from its scenario file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Moves the world and the start by this much, metres.
    pub shift_m: [f64; 2],
}

/// Everything a run produced.
pub struct RunOutput {
    pub report: Report,
    /// The incremental global graph, and each node's stable id.
    pub graph: Graph,
    pub node_ids: Vec<u32>,
    /// Thinning of the final full grid, once.
    pub batch: Graph,
}

/// Runs a scenario to its end. Errors are the scenario's (a start pose in collision).
pub fn run_scenario(scenario: &Scenario, options: &RunOptions) -> Result<RunOutput, ScenarioError> {
    let started = Instant::now();
    let shifted;
    let world = if options.shift_m == [0.0, 0.0] {
        &scenario.world
    } else {
        shifted = scenario.world.translated(options.shift_m);
        &shifted
    };
    let mut config = scenario.config.clone();
    config.start.x += options.shift_m[0];
    config.start.y += options.shift_m[1];
    config.drive = config.drive.translated(options.shift_m);
    let mut sim =
        crate::sim::Simulation::new(world, config).map_err(|source| ScenarioError::Start {
            path: scenario.path.clone(),
            source,
        })?;

    let mut mapper = Mapper::new(scenario.mapping.clone());
    // The batch comparison needs every cell of the final map, which the mapper may have dropped.
    let mut full_config = scenario.mapping.grid.clone();
    full_config.evict_far_windows = false;
    let mut full_grid = OccupancyGrid::new(full_config);
    for event in sim.by_ref() {
        let SimEvent::Scan { frame, .. } = event else {
            continue;
        };
        let world_from_robot = match scenario.spec.pose_source {
            PoseSourceSpec::Truth => frame.truth.unwrap_or(frame.odom),
            PoseSourceSpec::Odometry => frame.odom,
        };
        mapper.process(&frame, world_from_robot);
        full_grid.insert_scan(&world_from_robot, &frame.scan);
    }
    let stats = sim.stats().clone();

    let (graph, node_ids) = mapper.graph_with_ids();
    let batch = batch_graph(&full_grid);
    let scan_timing = ScanTiming::of(mapper.scan_times());
    let memory = mapper.memory();
    let incremental_vs_batch = IncrementalVsBatch::compare(&graph, &batch);
    let summary = GraphSummary::of(&graph);
    let timing = Timing {
        scans: scan_timing.scans,
        per_scan_ms_p50: scan_timing.per_scan_ms_p50,
        per_scan_ms_p99: scan_timing.per_scan_ms_p99,
        sim_time_s: stats.sim_time_s,
        wall_time_s: started.elapsed().as_secs_f64(),
    };

    let measure = |metric: Metric| -> Option<f64> {
        Some(match metric {
            Metric::Junctions => summary.junctions as f64,
            Metric::EndPoints => summary.end_points as f64,
            Metric::Cycles | Metric::CycleRank => summary.cycles as f64,
            Metric::HausdorffToBatchM => incremental_vs_batch.hausdorff_m,
            Metric::CycleRankEqualsBatch => f64::from(u8::from(incremental_vs_batch.cycle_rank_equal)),
            Metric::PerScanMsP50 => timing.per_scan_ms_p50,
            Metric::PerScanMsP99 => timing.per_scan_ms_p99,
            Metric::TopologyToGridRatio if memory.grid_bytes_full > 0 => {
                memory.topology_bytes as f64 / memory.grid_bytes_full as f64
            }
            _ => return None,
        })
    };
    let checks: Vec<_> = scenario
        .checks
        .iter()
        .map(|check| {
            // Graph metrics measured so far are of the thinning graph only.
            let on_thinning = check.graph.is_none_or(|g| g == super::GraphKind::Thinning);
            check.judge(on_thinning.then(|| measure(check.metric)).flatten())
        })
        .collect();

    let report = Report {
        scenario: scenario.path.display().to_string(),
        seed: scenario.config.seed,
        passed: checks.iter().all(|c| c.passed),
        checks,
        timing,
        memory,
        incremental_vs_batch,
        graph: summary,
        run: RunFacts {
            pose_source: match scenario.spec.pose_source {
                PoseSourceSpec::Truth => "truth",
                PoseSourceSpec::Odometry => "odometry",
            },
            shift_m: options.shift_m,
            collisions: stats.collisions,
            distance_m: stats.distance_m,
        },
    };
    Ok(RunOutput {
        report,
        graph,
        node_ids,
        batch,
    })
}

/// Thins the free space of every window of `grid` at once and extracts its graph.
pub fn batch_graph(grid: &OccupancyGrid) -> Graph {
    let geometry = grid.geometry();
    let n = geometry.window_cells() as i64;
    let mut bounds: Option<CellRect> = None;
    for info in grid.windows().into_iter().filter(|w| w.has_grid) {
        let first = geometry.first_cell(info.key);
        let rect = bounds.get_or_insert(CellRect::of_cell(first));
        rect.include(first);
        rect.include(CellIndex::new(first.x + n - 1, first.y + n - 1));
    }
    let empty = || Graph {
        frame: crate::geom::RasterFrame {
            width: 0,
            height: 0,
            resolution_m: geometry.cell_m(),
            origin_m: [0.0, 0.0],
        },
        nodes: Vec::new(),
        edges: Vec::new(),
    };
    let Some(bounds) = bounds else {
        return empty();
    };
    // Windows are bounded by the world's extent limit, so the region fits MAX_RASTER_CELLS.
    let Ok(raster) = grid.region(bounds.min, bounds.max) else {
        return empty();
    };
    let mut skeleton = raster.free.clone();
    Thinner::new().thin_in_place(&mut skeleton);
    let clearance = ClearanceMap::from_obstacles(&raster.occupied, geometry.cell_m());
    extract_graph(&skeleton, &raster.frame, &clearance)
}
