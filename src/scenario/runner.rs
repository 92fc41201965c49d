//! Running a scenario: simulate, map every scan, compare with batch thinning, judge the checks.

use std::convert::Infallible;
use std::time::Instant;

use super::check::Metric;
use super::report::{Report, RunFacts, Timing};
use super::{PoseSourceSpec, Scenario, ScenarioError};
use crate::mapping::{map_frames, MapRun};
use crate::sim::SimEvent;
use crate::topology::Graph;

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

    let pose_source = scenario.spec.pose_source;
    let frames = sim.by_ref().filter_map(|event| match event {
        SimEvent::Scan { frame, .. } => {
            let world_from_robot = match pose_source {
                PoseSourceSpec::Truth => frame.truth.unwrap_or(frame.odom),
                PoseSourceSpec::Odometry => frame.odom,
            };
            Some(Ok::<_, Infallible>((frame, world_from_robot)))
        }
        _ => None,
    });
    let Ok(mapped) = map_frames(frames, scenario.mapping.clone());
    let stats = sim.stats().clone();
    let MapRun {
        graph,
        node_ids,
        batch,
        scan_timing,
        memory,
        incremental_vs_batch,
        summary,
    } = mapped;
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
            Metric::CycleRankEqualsBatch => {
                f64::from(u8::from(incremental_vs_batch.cycle_rank_equal))
            }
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
