//! The one pruning stage, optional and named: indent branches off, raw graph kept beside it.

use super::branches::incidence;
use super::claims::{check_size, touches};
use super::{ClaimSettings, TruthError};
use crate::thinning::BitGrid;
use crate::topology::{Edge, EdgeId, Graph, Node, NodeId, NodeKind};

/// `graph` without its indent branches. One round removes, at every junction J (degree ≥ 3),
/// each edge J–E to an end point E (degree 1) that lies within clearance(J) + τ of J and is not a
/// frontier end point (next to `unknown`, on the graph's frame), shortest first and at most
/// degree(J) − 1 of them, so J keeps one branch; E goes with its edge. A node left with degree 2
/// is then dissolved: its two edges become one (cells, polylines and lengths joined, the node's
/// cells between them); left with only a self-loop, it becomes a ring node. Rounds repeat until
/// none removes anything, so a small tree of branches (the GVG's two corner edges of an indent
/// and the edge to them) goes tip first. Nothing else changes: junctions whose branches are long,
/// frontier ends and cycles stay.
///
/// Node ids keep the original order, edges are renumbered in (from, to) order. The mean
/// clearance of a joined edge weights its parts by their cells and nodes.
pub fn prune_indent_branches(
    graph: &Graph,
    settings: &ClaimSettings,
    unknown: Option<&BitGrid>,
) -> Result<Graph, TruthError> {
    if let Some(unknown) = unknown {
        check_size("unknown", unknown, graph)?;
    }
    let mut current = graph.clone();
    loop {
        let (removed_nodes, removed_edges) = indent_tips(&current, settings, unknown);
        if !removed_edges.contains(&true) {
            return Ok(current);
        }
        current = rebuild(&current, &removed_nodes, &removed_edges);
    }
}

/// The end points and edges one round removes.
fn indent_tips(
    graph: &Graph,
    settings: &ClaimSettings,
    unknown: Option<&BitGrid>,
) -> (Vec<bool>, Vec<bool>) {
    let degrees = graph.degrees();
    let incident = incidence(graph);
    let mut nodes = vec![false; graph.nodes.len()];
    let mut edges = vec![false; graph.edges.len()];
    for junction in &graph.nodes {
        let j = junction.id.0 as usize;
        if degrees[j] < 3 {
            continue;
        }
        let reach_m = junction.clearance_m + settings.indent_tolerance_m();
        let mut tips: Vec<(f64, EdgeId, NodeId)> = incident[j]
            .iter()
            .filter(|&&(_, end)| {
                let node = &graph.nodes[end.0 as usize];
                let p = node.position_m;
                end.0 as usize != j
                    && degrees[end.0 as usize] == 1
                    && !unknown.is_some_and(|u| touches(u, node))
                    && (p[0] - junction.position_m[0]).hypot(p[1] - junction.position_m[1])
                        <= reach_m
            })
            .map(|&(e, end)| (graph.edges[e.0 as usize].length_m, e, end))
            .collect();
        tips.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, e, end) in tips.iter().take(degrees[j] - 1) {
            edges[e.0 as usize] = true;
            nodes[end.0 as usize] = true;
        }
    }
    (nodes, edges)
}

/// The graph without the marked nodes and edges, degree-2 nodes dissolved, renumbered.
fn rebuild(graph: &Graph, removed_nodes: &[bool], removed_edges: &[bool]) -> Graph {
    let mut edges: Vec<Option<Edge>> = graph
        .edges
        .iter()
        .zip(removed_edges)
        .map(|(e, &gone)| (!gone).then(|| e.clone()))
        .collect();
    let mut nodes: Vec<Option<Node>> = graph
        .nodes
        .iter()
        .zip(removed_nodes)
        .map(|(n, &gone)| (!gone).then(|| n.clone()))
        .collect();
    for slot in nodes.iter_mut() {
        let Some(node) = slot.clone() else {
            continue;
        };
        let id = node.id;
        let around: Vec<usize> = (0..edges.len())
            .filter(|&e| {
                edges[e]
                    .as_ref()
                    .is_some_and(|e| e.from == id || e.to == id)
            })
            .collect();
        let degree: usize = around
            .iter()
            .filter_map(|&e| edges[e].as_ref())
            .map(|e| 1 + usize::from(e.from == e.to))
            .sum();
        if degree != 2 || node.kind == NodeKind::Ring {
            continue;
        }
        if let [e1, e2] = around[..] {
            let (Some(a), Some(b)) = (edges[e1].take(), edges[e2].take()) else {
                continue;
            };
            edges[e1] = Some(join(&node, a, b));
            *slot = None;
        } else if let Some(n) = slot.as_mut() {
            n.kind = NodeKind::Ring; // its one edge is a self-loop
        }
    }
    compact(graph, nodes, edges)
}

/// One edge through `node` from edges `a` and `b`, which both end there.
fn join(node: &Node, a: Edge, b: Edge) -> Edge {
    let towards = |mut e: Edge| {
        if e.to != node.id {
            std::mem::swap(&mut e.from, &mut e.to);
            e.cells.reverse();
            e.polyline_m.reverse();
        }
        e
    };
    let (a, mut b) = (towards(a), towards(b));
    std::mem::swap(&mut b.from, &mut b.to);
    b.cells.reverse();
    b.polyline_m.reverse();
    let weight = |e: &Edge| (e.cells.len() + 2) as f64;
    let mean = (a.mean_clearance_m * weight(&a) + b.mean_clearance_m * weight(&b)
        - node.clearance_m)
        / (weight(&a) + weight(&b) - 1.0);
    let mut cells = a.cells;
    cells.extend(node.cells.iter().copied());
    cells.extend(b.cells);
    let mut polyline_m = a.polyline_m;
    polyline_m.extend(b.polyline_m.into_iter().skip(1));
    Edge {
        id: a.id,
        from: a.from,
        to: b.to,
        cells,
        length_m: a.length_m + b.length_m,
        polyline_m,
        min_clearance_m: a.min_clearance_m.min(b.min_clearance_m),
        mean_clearance_m: mean,
    }
}

/// Renumbers the surviving nodes (in their order) and edges (oriented from the lower id, sorted
/// by (from, to, cells)); kinds follow the new degrees.
fn compact(graph: &Graph, nodes: Vec<Option<Node>>, edges: Vec<Option<Edge>>) -> Graph {
    let mut new_id = vec![u32::MAX; nodes.len()];
    let mut kept: Vec<Node> = Vec::new();
    for node in nodes.into_iter().flatten() {
        new_id[node.id.0 as usize] = kept.len() as u32;
        kept.push(Node {
            id: NodeId(kept.len() as u32),
            ..node
        });
    }
    let mut kept_edges: Vec<Edge> = edges
        .into_iter()
        .flatten()
        .map(|mut e| {
            (e.from, e.to) = (
                NodeId(new_id[e.from.0 as usize]),
                NodeId(new_id[e.to.0 as usize]),
            );
            if e.from > e.to {
                std::mem::swap(&mut e.from, &mut e.to);
                e.cells.reverse();
                e.polyline_m.reverse();
            }
            e
        })
        .collect();
    kept_edges.sort_by(|a, b| (a.from, a.to, &a.cells).cmp(&(b.from, b.to, &b.cells)));
    for (i, e) in kept_edges.iter_mut().enumerate() {
        e.id = EdgeId(i as u32);
    }
    let mut out = Graph {
        frame: graph.frame,
        nodes: kept,
        edges: kept_edges,
    };
    let degrees = out.degrees();
    for (node, d) in out.nodes.iter_mut().zip(degrees) {
        node.kind = match (node.kind, d) {
            (NodeKind::Ring, 2) => NodeKind::Ring,
            (_, 0) => NodeKind::Isolated,
            (_, 1) => NodeKind::End,
            (kind, 2) => kind,
            _ => NodeKind::Junction,
        };
    }
    out
}
