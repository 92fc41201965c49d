//! The stability law under a shift: the scenario mapped again in a moved world, and its graph
//! moved back and compared with the run's.

use std::path::Path;

use super::report::{BatchShift, ShiftStability};
use super::{Scenario, ScenarioError};
use crate::grid::{HoleLimits, LocalRaster};
use crate::mapping::{batch_graph_of, HoleSettings};
use crate::topology::{Graph, NodeKind};
use crate::truth::match_junctions;

/// Junctions of the two graphs within this distance are the same junction, m (the issue's
/// 0.3 m: three cells).
const TOLERANCE_M: f64 = 0.3;

/// A run's graph and its final grid's raster (`None` when nothing was mapped).
pub type Mapped = (Graph, Option<LocalRaster>);

/// With the scenario's `shift_beside`, maps it again (`run`: a scenario and the world's shift to
/// its graph and raster) with the world moved by that much more than `shifted_m`, the run's own
/// shift, and compares that graph, moved back, with `this` run's; then the batch graphs of the
/// two final grids, with the run's free-space stages and with `open_free_space` on as well.
/// `None` without.
pub fn shift_beside(
    scenario: &Scenario,
    shifted_m: [f64; 2],
    this: (&Graph, Option<&LocalRaster>),
    run: impl FnOnce(&Scenario, [f64; 2]) -> Result<Mapped, ScenarioError>,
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
    let (moved, moved_raster) = run(
        &shifted,
        [shifted_m[0] + shift_m[0], shifted_m[1] + shift_m[1]],
    )?;
    let incremental = compare(this.0, &moved_back(&moved, shift_m), shift_m);
    let batch = this.1.zip(moved_raster.as_ref()).map(|(base, moved)| {
        let limits = scenario.mapping.hole_limits;
        let cell_m = base.frame.resolution_m;
        let open = HoleSettings {
            open_free_space_m: Some(
                (scenario.mapping.holes.open_free_space_m)
                    .unwrap_or(HoleSettings::OPEN_FREE_SPACE_M),
            ),
            ..HoleSettings::none()
        };
        let opened = HoleLimits {
            open_radius: open.limits(cell_m).open_radius,
            ..limits
        };
        let both = |limits: HoleLimits| {
            let moved = moved_back(&batch_graph_of(moved, limits), shift_m);
            compare(&batch_graph_of(base, limits), &moved, shift_m)
        };
        BatchShift {
            as_run: both(limits),
            open_free_space: both(opened),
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
