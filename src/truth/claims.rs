//! The GUIDE's words as functions on any [`Graph`]: junctions, boundary edges, weak and indent
//! meet points, frontier end points, and their counts for report.json.

use serde::{Deserialize, Serialize};

use super::branches::{branches_at, incidence};
use super::{ClaimSettings, TruthError};
use crate::thinning::BitGrid;
use crate::topology::{EdgeId, Graph, NodeId};

/// The integers report.json holds per graph under `"claims"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimCounts {
    pub boundary_edges: usize,
    pub weak_meet_points: usize,
    pub indent_meet_points: usize,
    pub frontier_end_points: usize,
    pub junctions: usize,
    /// Cycle rank E − V + C.
    pub cycles: usize,
}

impl ClaimCounts {
    /// All counts of `graph`; `unknown` (on the graph's frame) marks unknown space for frontier
    /// end points, none without it.
    pub fn of(
        graph: &Graph,
        settings: &ClaimSettings,
        unknown: Option<&BitGrid>,
    ) -> Result<Self, TruthError> {
        Ok(Self {
            boundary_edges: boundary_edges(graph, settings).len(),
            weak_meet_points: weak_meet_points(graph, settings).len(),
            indent_meet_points: indent_meet_points(graph, settings).len(),
            frontier_end_points: frontier_end_points(graph, unknown)?.len(),
            junctions: junctions(graph).len(),
            cycles: graph.cycle_rank(),
        })
    }
}

/// Junctions (meet points): nodes of degree ≥ 3 (a self-loop counts twice), ascending.
pub fn junctions(graph: &Graph) -> Vec<NodeId> {
    nodes_of_degree(graph, |d| d >= 3)
}

fn nodes_of_degree(graph: &Graph, keep: impl Fn(usize) -> bool) -> Vec<NodeId> {
    graph
        .degrees()
        .into_iter()
        .enumerate()
        .filter(|&(_, d)| keep(d))
        .map(|(i, _)| NodeId(i as u32))
        .collect()
}

/// End points (degree 1) whose clearance is at most δ (`boundary_clearance_cells` cells of the
/// graph's frame): they touch the wall.
fn wall_ends(graph: &Graph, settings: &ClaimSettings) -> Vec<bool> {
    let limit_m = settings.boundary_clearance_cells() * graph.frame.resolution_m;
    let degrees = graph.degrees();
    graph
        .nodes
        .iter()
        .zip(&degrees)
        .map(|(n, &d)| d == 1 && n.clearance_m <= limit_m)
        .collect()
}

/// Boundary edges: edges with an end that is an end point of clearance ≤ δ, ascending (an edge
/// with two such ends counts once).
pub fn boundary_edges(graph: &Graph, settings: &ClaimSettings) -> Vec<EdgeId> {
    let on_wall = wall_ends(graph, settings);
    let at = |n: NodeId| on_wall.get(n.0 as usize) == Some(&true);
    graph
        .edges
        .iter()
        .filter(|e| at(e.from) || at(e.to))
        .map(|e| e.id)
        .collect()
}

/// Weak meet points (Choset): junctions that are junctions only because of boundary edges, i.e.
/// degree − incident boundary edges < 3. Ascending.
pub fn weak_meet_points(graph: &Graph, settings: &ClaimSettings) -> Vec<NodeId> {
    let on_wall = wall_ends(graph, settings);
    let mut into_wall = vec![0usize; graph.nodes.len()];
    for e in &graph.edges {
        let (a, b) = (e.from.0 as usize, e.to.0 as usize);
        if a != b && on_wall.get(b) == Some(&true) {
            if let Some(count) = into_wall.get_mut(a) {
                *count += 1;
            }
        }
        if a != b && on_wall.get(a) == Some(&true) {
            if let Some(count) = into_wall.get_mut(b) {
                *count += 1;
            }
        }
    }
    let degrees = graph.degrees();
    junctions(graph)
        .into_iter()
        .filter(|n| {
            let i = n.0 as usize;
            degrees[i] - into_wall[i].min(degrees[i]) < 3
        })
        .collect()
}

/// Indent meet points (the paper's Fig. 7): junctions J with a dead-end branch (see
/// [`super::dead_end_branches`]: a tree hanging off J by one edge) all of whose end points lie
/// within clearance(J) + τ of J's position. A Zhang-Suen branch into an indent is one edge to an
/// end point; the GVG's is often a small tree (two boundary edges into the indent's corners), so
/// a branch is a tree, not only an edge. Ascending.
pub fn indent_meet_points(graph: &Graph, settings: &ClaimSettings) -> Vec<NodeId> {
    let incident = incidence(graph);
    let degrees = graph.degrees();
    junctions(graph)
        .into_iter()
        .filter(|&j| {
            let node = &graph.nodes[j.0 as usize];
            let reach_m = node.clearance_m + settings.indent_tolerance_m();
            branches_at(&incident, &degrees, j).iter().any(|branch| {
                !branch.ends.is_empty()
                    && branch.ends.iter().all(|end| {
                        let p = graph.nodes[end.0 as usize].position_m;
                        (p[0] - node.position_m[0]).hypot(p[1] - node.position_m[1]) <= reach_m
                    })
            })
        })
        .collect()
}

/// Frontier end points: end points (degree 1) with an `unknown` cell among or next to (8
/// neighbours) their cells: exits for exploration. `unknown` covers the graph's frame; without
/// it there are none.
pub fn frontier_end_points(
    graph: &Graph,
    unknown: Option<&BitGrid>,
) -> Result<Vec<NodeId>, TruthError> {
    let Some(unknown) = unknown else {
        return Ok(Vec::new());
    };
    check_size("unknown", unknown, graph)?;
    let degrees = graph.degrees();
    Ok(graph
        .nodes
        .iter()
        .filter(|n| degrees[n.id.0 as usize] == 1 && touches(unknown, n))
        .map(|n| n.id)
        .collect())
}

pub(super) fn touches(unknown: &BitGrid, node: &crate::topology::Node) -> bool {
    node.cells.iter().any(|c| {
        (-1..=1).any(|dr| {
            (-1..=1).any(|dc| unknown.get_signed(c.col() as isize + dc, c.row() as isize + dr))
        })
    })
}

pub(super) fn check_size(
    what: &'static str,
    grid: &BitGrid,
    graph: &Graph,
) -> Result<(), TruthError> {
    let frame = &graph.frame;
    if (grid.width(), grid.height()) == (frame.width, frame.height) {
        Ok(())
    } else {
        Err(TruthError::RasterSize {
            what,
            width: grid.width(),
            height: grid.height(),
            expected_width: frame.width,
            expected_height: frame.height,
        })
    }
}

/// The smallest clearance anywhere on the graph (m): over all edges and nodes; infinite for an
/// empty graph.
pub fn min_clearance_m(graph: &Graph) -> f64 {
    let nodes = graph.nodes.iter().map(|n| n.clearance_m);
    let edges = graph.edges.iter().map(|e| e.min_clearance_m);
    nodes.chain(edges).fold(f64::INFINITY, f64::min)
}
