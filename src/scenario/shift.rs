//! The stability law under a shift: the scenario mapped again in a moved world, and its graph
//! moved back and compared with the run's.

use std::path::Path;

use super::report::{BatchShift, ShiftStability};
use super::{Scenario, ScenarioError};
use crate::grid::{HoleLimits, LocalRaster};
use crate::mapping::{batch_graph_of, HoleSettings, MapRun};
use crate::topology::{Graph, NodeKind};
use crate::truth::match_junctions;

/// Junctions of the two graphs within this distance are the same junction, m (the issue's
/// 0.3 m: three cells).
const TOLERANCE_M: f64 = 0.3;

/// What the comparison reads of the run in the moved world: its incremental graph, its batch
/// graph and its final grid's raster (`None` when nothing was mapped).
pub struct MovedRun {
    pub graph: Graph,
    pub batch: Graph,
    pub raster: Option<LocalRaster>,
}

/// With the scenario's `shift_beside`, maps it again (`run`: a scenario and the world's shift to
/// its run) with the world moved by that much more than `shifted_m`, the run's own shift, and
/// compares that graph, moved back, with `this` run's; then the two runs' batch graphs, and the
/// same with `open_free_space` on as well. `None` without.
pub fn shift_beside(
    scenario: &Scenario,
    shifted_m: [f64; 2],
    this: &MapRun,
    run: impl FnOnce(&Scenario, [f64; 2]) -> Result<MovedRun, ScenarioError>,
) -> Result<Option<(ShiftStability, Option<BatchShift>)>, ScenarioError> {
    let Some(shift_m) = scenario.spec.shift_beside else {
        return Ok(None);
    };
    let mut spec = scenario.spec.clone();
    // Only the graph is compared: no checks, modes beside, snapshots or recording.
    spec.shift_beside = None;
    spec.checks.clear();
    spec.evicted_cells_beside.clear();
    spec.snapshot_every_scans = 0;
    let shifted = Scenario::with_world(spec, Path::new(&scenario.path), scenario.world.clone())?;
    let moved = run(
        &shifted,
        [shifted_m[0] + shift_m[0], shifted_m[1] + shift_m[1]],
    )?;
    let incremental = compare(&this.graph, &moved_back(&moved.graph, shift_m), shift_m);
    let batch = (this.raster.as_ref().zip(moved.raster.as_ref())).map(|(base, raster)| {
        let width =
            (scenario.mapping.holes.open_free_space_m).unwrap_or(HoleSettings::OPEN_FREE_SPACE_M);
        let opened = HoleLimits {
            open_radius: Some(HoleSettings::open_radius(width, base.frame.resolution_m)),
            ..scenario.mapping.hole_limits
        };
        let moved_opened = moved_back(&batch_graph_of(raster, opened), shift_m);
        BatchShift {
            // Each run's batch graph is its final grid thinned with the run's stages already.
            as_run: compare(&this.batch, &moved_back(&moved.batch, shift_m), shift_m),
            open_free_space: compare(&batch_graph_of(base, opened), &moved_opened, shift_m),
        }
    });
    Ok(Some((incremental, batch)))
}

/// `graph` with its nodes moved by −`shift_m` (what the comparison reads of it).
fn moved_back(graph: &Graph, shift_m: [f64; 2]) -> Graph {
    let mut back = graph.clone();
    for node in &mut back.nodes {
        node.position_m[0] -= shift_m[0];
        node.position_m[1] -= shift_m[1];
    }
    back
}

fn compare(base: &Graph, moved: &Graph, shift_m: [f64; 2]) -> ShiftStability {
    let matched =
        match_junctions(base, moved, TOLERANCE_M).expect("a positive, finite tolerance matches");
    let junctions = |g: &Graph| -> Vec<[f64; 2]> {
        (g.nodes.iter())
            .filter(|n| n.kind == NodeKind::Junction)
            .map(|n| n.position_m)
            .collect()
    };
    let (a, b) = (junctions(base), junctions(moved));
    let farthest = |these: &[[f64; 2]], those: &[[f64; 2]]| {
        (these.iter())
            .map(|p| {
                (those.iter())
                    .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    ShiftStability {
        shift_m,
        nodes: [base.nodes.len(), moved.nodes.len()],
        edges: [base.edges.len(), moved.edges.len()],
        junctions: [a.len(), b.len()],
        cycles: [base.cycle_rank(), moved.cycle_rank()],
        junctions_matched: [matched.precision, matched.recall],
        tolerance_m: TOLERANCE_M,
        farthest_junction_m: farthest(&a, &b).max(farthest(&b, &a)),
    }
}
