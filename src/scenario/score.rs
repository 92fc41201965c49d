//! Someone else's graph (a graph.json, ours or not) scored against a scenario's truth with the
//! metrics a run gives its own graph: the claim counts, the smallest clearance, junctions and
//! the drawing against the GVG of the true walls, and the cycle rank against the world's holes.

use std::collections::BTreeMap;

use serde::Serialize;

use super::graphs::{GraphMeasure, Versus};
use super::Scenario;
use crate::geom::{Cell, RasterFrame};
use crate::grid::holes;
use crate::io::graph_json::{GraphJson, NodeJsonKind};
use crate::navigation::NavMap;
use crate::thinning::BitGrid;
use crate::topology::{Edge, EdgeId, Graph, Node, NodeId, NodeKind};
use crate::truth::{hausdorff_m, match_junctions, min_clearance_m, ClaimCounts, TruthError};

/// `thinmap score`'s report.json: the sections of a run's report that a graph alone decides.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScoreReport {
    /// As a run's `claims.thinning`; `frontier_end_points` counts only with a map (else 0).
    pub claims: ClaimCounts,
    /// As a run's `graph_measures.thinning`.
    pub graph_measures: GraphMeasure,
    /// The true world's holes (its obstacles inside free space, rasterized at the graph's
    /// resolution): a graph true to the world has as many cycles.
    pub world_holes: usize,
    pub cycle_rank_equals_world_holes: bool,
    /// Whether unknown cells were known (a map was given) for frontier end points.
    pub frontier_measured: bool,
}

/// The map the graph was drawn on: its frame (the GVG is drawn there) and its unknown cells.
pub struct ScoredMap<'a> {
    pub frame: RasterFrame,
    pub unknown: &'a BitGrid,
}

/// Scores `file` against `scenario`'s world. Feature, room and door nodes are not the
/// skeleton's: an edge cut by a feature node is joined again, and the room graph left out.
pub fn score_graph(
    file: &GraphJson,
    scenario: &Scenario,
    map: Option<ScoredMap>,
) -> Result<ScoreReport, TruthError> {
    let truth = NavMap::of_world(&scenario.world, file.resolution_m);
    let frame = map.as_ref().map_or(truth.frame, |m| m.frame);
    let graph = skeleton_of(file, frame);
    let claims = ClaimCounts::of(&graph, &scenario.claims, map.as_ref().map(|m| m.unknown))?;
    let gvg = scenario.world.gvg(&frame, &scenario.gvg)?;
    let matched = match_junctions(&graph, &gvg, scenario.claims.junction_tolerance_m())?;
    let distance = hausdorff_m(&graph, &gvg, frame.resolution_m / 2.0)?;
    let world_holes = holes(&truth.free, &truth.occupied).total;
    Ok(ScoreReport {
        claims,
        graph_measures: GraphMeasure {
            min_clearance_m: Some(min_clearance_m(&graph)).filter(|c| c.is_finite()),
            versus_gvg: Some(Versus {
                junction_precision: matched.precision,
                junction_recall: matched.recall,
                hausdorff_m: Some(distance.symmetric_m()).filter(|d| d.is_finite()),
            }),
        },
        cycle_rank_equals_world_holes: graph.cycle_rank() == world_holes,
        world_holes,
        frontier_measured: map.is_some(),
    })
}

/// The file's skeleton as a [`Graph`] on `frame`: a node's cell is the one holding it; an
/// edge keeps its polyline, length and clearances (an infinite one is null in the file).
fn skeleton_of(file: &GraphJson, frame: RasterFrame) -> Graph {
    let (nodes, index) = skeleton_nodes(file, frame);
    let edges = joined_edges(file, &index);
    Graph {
        frame,
        nodes,
        edges,
    }
}

/// The file's skeleton nodes (features, rooms and doors left out), and each one's index by
/// its id in the file.
fn skeleton_nodes(file: &GraphJson, frame: RasterFrame) -> (Vec<Node>, BTreeMap<u32, NodeId>) {
    let skeleton = |k: NodeJsonKind| -> Option<NodeKind> {
        match k {
            NodeJsonKind::End => Some(NodeKind::End),
            NodeJsonKind::Junction => Some(NodeKind::Junction),
            NodeJsonKind::Isolated => Some(NodeKind::Isolated),
            NodeJsonKind::Ring => Some(NodeKind::Ring),
            NodeJsonKind::Feature | NodeJsonKind::Room | NodeJsonKind::Door => None,
        }
    };
    let mut index = BTreeMap::new();
    let mut nodes = Vec::new();
    for n in file.nodes.iter() {
        let Some(kind) = skeleton(n.kind) else {
            continue;
        };
        let id = NodeId(nodes.len() as u32);
        index.insert(n.id, id);
        let cells = frame
            .cell_of_world([n.x, n.y])
            .map(|(c, r)| vec![Cell::new(c, r)])
            .unwrap_or_default();
        nodes.push(Node {
            id,
            kind,
            position_m: [n.x, n.y],
            clearance_m: n.clearance_m.unwrap_or(f64::INFINITY),
            cells,
        });
    }
    (nodes, index)
}

/// The file's edges between skeleton nodes, those cut by feature nodes joined again.
fn joined_edges(file: &GraphJson, index: &BTreeMap<u32, NodeId>) -> Vec<Edge> {
    let kinds: BTreeMap<u32, NodeJsonKind> = file.nodes.iter().map(|n| (n.id, n.kind)).collect();
    // The pieces at a feature node, joined: walk from each skeleton node through feature nodes.
    let mut at: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (k, e) in file.edges.iter().enumerate() {
        at.entry(e.from).or_default().push(k);
        at.entry(e.to).or_default().push(k);
    }
    let is_feature = |id: u32| kinds.get(&id) == Some(&NodeJsonKind::Feature);
    let mut used = vec![false; file.edges.len()];
    let mut edges = Vec::new();
    for (k, first) in file.edges.iter().enumerate() {
        // A chain starts at its skeleton end, whichever way its first piece is stored.
        let (start, forward) = match (
            index.contains_key(&first.from),
            index.contains_key(&first.to),
        ) {
            _ if used[k] => continue,
            (true, _) => (first.from, true),
            (false, true) => (first.to, false),
            (false, false) => continue,
        };
        let mut polyline = first.polyline.clone();
        if !forward {
            polyline.reverse();
        }
        let mut length_m = first.length_m;
        let mut lowest = first.min_clearance_m.unwrap_or(f64::INFINITY);
        let mut weighted = first.mean_clearance_m.unwrap_or(f64::INFINITY) * first.length_m;
        let mut end = if forward { first.to } else { first.from };
        let mut last = k;
        used[k] = true;
        while is_feature(end) {
            let Some(&next) = at[&end].iter().find(|&&j| j != last && !used[j]) else {
                break;
            };
            let e = &file.edges[next];
            used[next] = true;
            let forward = e.from == end;
            let mut piece = e.polyline.clone();
            if !forward {
                piece.reverse();
            }
            polyline.extend(piece.into_iter().skip(1));
            length_m += e.length_m;
            lowest = lowest.min(e.min_clearance_m.unwrap_or(f64::INFINITY));
            weighted += e.mean_clearance_m.unwrap_or(f64::INFINITY) * e.length_m;
            end = if forward { e.to } else { e.from };
            last = next;
        }
        let (Some(&from), Some(&to)) = (index.get(&start), index.get(&end)) else {
            continue;
        };
        edges.push(Edge {
            id: EdgeId(edges.len() as u32),
            from,
            to,
            cells: Vec::new(),
            length_m,
            polyline_m: polyline,
            min_clearance_m: lowest,
            mean_clearance_m: if length_m > 0.0 {
                weighted / length_m
            } else {
                lowest
            },
        });
    }
    edges
}
