//! The merge: replace what the global graph had around a patched zone of the skeleton, and
//! trace it again from the patched skeleton out to the nodes that did not change.

use std::collections::BTreeSet;

use crate::grid::{CellIndex, CellRect};
use crate::topology::NodeKind;

use super::fast_hash::FastSet;
use super::global_graph::GlobalGraph;
use super::skeleton_store::SkeletonStore;
use super::tracer::Tracer;
use super::view::SkeletonView;

/// What one merge changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MergeStats {
    /// Nodes taken out (they had a cell in the dirty zone).
    pub nodes_removed: usize,
    /// Nodes traced anew; those that took over a removed node's id are `nodes_kept_id`.
    pub nodes_added: usize,
    pub nodes_kept_id: usize,
    pub edges_removed: usize,
    pub edges_added: usize,
    /// Chains that ended on a cell that was no node although its degree is not 2: the zone was
    /// too small for the change. Each one becomes a node; zero in every test.
    pub repairs: usize,
}

impl MergeStats {
    /// Nodes with a new id: appeared in this scan (the flicker count's births).
    pub fn nodes_appeared(&self) -> usize {
        self.nodes_added - self.nodes_kept_id
    }

    /// Removed nodes whose id no re-derived node took: vanished in this scan.
    pub fn nodes_vanished(&self) -> usize {
        self.nodes_removed - self.nodes_kept_id
    }
}

/// A replaced node, offered for id reuse.
pub(super) struct Retired {
    pub(super) id: u32,
    pub(super) kind: NodeKind,
    pub(super) anchor: CellIndex,
    pub(super) position_m: [f64; 2],
    pub(super) taken: bool,
}

/// Re-traces the graph around `dirty`, whose skeleton was just patched. `dirty` must contain the
/// patched zone grown by two cells (a cell's links depend on its 3 × 3 neighbourhood, and a
/// cluster's membership on its cells' links), so that every node and edge wholly outside it is
/// unchanged. `view` must cover `dirty` densely.
pub(crate) fn retrace(
    graph: &mut GlobalGraph,
    dirty: CellRect,
    view: &SkeletonView,
    store: &SkeletonStore,
    id_match_radius_m: f64,
) -> MergeStats {
    let mut stats = MergeStats::default();
    // 1. What the zone touches: nodes with a cell in it, edges whose cells' box in a window over
    // it meets it (an edge's cells are not stored, its boxes stand for them), and every edge of
    // a removed node.
    let keys = store.window_keys_over(dirty);
    let mut doomed_nodes = BTreeSet::new();
    let mut doomed_edges = BTreeSet::new();
    for key in &keys {
        for (cell, n) in graph.node_cells_in(*key) {
            if dirty.contains(cell) {
                doomed_nodes.insert(n);
            }
        }
        if let Some(index) = graph.index.get(key) {
            for &e in &index.edges {
                let boxes = graph
                    .edges
                    .get(&e)
                    .map_or(&[][..], |edge| &edge.windows[..]);
                if boxes
                    .iter()
                    .any(|b| b.key == *key && b.meets(&graph.geometry, dirty))
                {
                    doomed_edges.insert(e);
                }
            }
        }
    }
    let mut retired = Vec::new();
    let mut stubs = BTreeSet::new();
    retire(
        graph,
        &doomed_nodes,
        doomed_edges,
        &mut retired,
        &mut stubs,
        &mut stats,
    );

    // 2. The nodes of the dirty zone, from the patched skeleton.
    let cells: Vec<CellIndex> = dense_cells_in(view, dirty);
    let mut tracer = Tracer {
        graph,
        view,
        retired,
        id_match_radius_m,
        stats,
        to_trace: BTreeSet::new(),
        visited: FastSet::default(),
    };
    tracer.to_trace.extend(stubs);
    let mut seen = FastSet::default();
    for &cell in &cells {
        if tracer.graph.node_at(cell).is_some() {
            continue;
        }
        match view.degree(cell) {
            0 => tracer.add_node(vec![cell], NodeKind::Isolated),
            1 => tracer.add_node(vec![cell], NodeKind::End),
            2 => {}
            _ if !seen.contains(&cell) => tracer.add_junctions(cell, &mut seen),
            _ => {}
        }
    }
    // 3. Edges from every new node and every node that lost an edge.
    while let Some(id) = tracer.to_trace.pop_first() {
        tracer.trace_from(id);
    }
    // 4. What no walk reached is a ring without a junction: a node on it, then its loop.
    for &cell in &cells {
        if tracer.graph.node_at(cell).is_none()
            && !tracer.visited.contains(&cell)
            && view.degree(cell) == 2
        {
            if let Some(anchor) = tracer.ring_anchor(cell) {
                tracer.add_node(vec![anchor], NodeKind::Ring);
                while let Some(id) = tracer.to_trace.pop_first() {
                    tracer.trace_from(id);
                }
            }
        }
    }
    tracer.stats
}

/// The skeleton cells of `dirty` in row-major order (top row first), read from the dense raster.
fn dense_cells_in(view: &SkeletonView, dirty: CellRect) -> Vec<CellIndex> {
    let rect = view.rect;
    view.dense
        .iter_ones()
        .map(|(col, row)| CellIndex::new(rect.min.x + col as i64, rect.max.y - row as i64))
        .filter(|&c| dirty.contains(c))
        .collect()
}

/// Removes the doomed edges and nodes (and the edges of doomed nodes); the surviving ends of
/// removed edges become stubs to trace from again.
pub(super) fn retire(
    graph: &mut GlobalGraph,
    doomed_nodes: &BTreeSet<u32>,
    mut doomed_edges: BTreeSet<u32>,
    retired: &mut Vec<Retired>,
    stubs: &mut BTreeSet<u32>,
    stats: &mut MergeStats,
) {
    for n in doomed_nodes {
        if let Some(node) = graph.nodes.get(n) {
            doomed_edges.extend(node.edges.iter().copied());
        }
    }
    for e in doomed_edges {
        if let Some(edge) = graph.remove_edge(e) {
            stats.edges_removed += 1;
            stubs.extend([edge.from, edge.to]);
        }
    }
    for &n in doomed_nodes {
        if let Some(node) = graph.remove_node(n) {
            stats.nodes_removed += 1;
            retired.push(Retired {
                id: node.id,
                kind: node.kind,
                anchor: node.cells[0],
                position_m: node.position_m(&graph.geometry),
                taken: false,
            });
        }
        stubs.remove(&n);
    }
}
