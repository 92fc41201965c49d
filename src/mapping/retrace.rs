//! The merge: replace what the global graph had around a patched zone of the skeleton, and
//! trace it again from the patched skeleton out to the nodes that did not change.

use std::collections::{BTreeSet, VecDeque};

use crate::grid::{CellIndex, CellRect};
use crate::topology::NodeKind;

use super::fast_hash::FastSet;
use super::global_graph::{GlobalGraph, GlobalNode};
use super::skeleton_store::SkeletonStore;
use super::view::{row_major_key, SkeletonView};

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
struct Retired {
    id: u32,
    kind: NodeKind,
    anchor: CellIndex,
    position_m: [f64; 2],
    taken: bool,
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
        if let Some(index) = graph.index.get(key) {
            for &n in &index.nodes {
                let cells = graph.nodes.get(&n).map_or(&[][..], |node| &node.cells[..]);
                if cells.iter().any(|&c| dirty.contains(c)) {
                    doomed_nodes.insert(n);
                }
            }
            for &e in &index.edges {
                let meets = |r: &CellRect| {
                    r.min.x <= dirty.max.x
                        && dirty.min.x <= r.max.x
                        && r.min.y <= dirty.max.y
                        && dirty.min.y <= r.max.y
                };
                let boxes = graph
                    .edges
                    .get(&e)
                    .map_or(&[][..], |edge| &edge.windows[..]);
                if boxes.iter().any(|(k, r)| k == key && meets(r)) {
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
        store,
        retired,
        id_match_radius_m,
        stats,
        to_trace: BTreeSet::new(),
        visited: FastSet::default(),
    };
    tracer.to_trace.extend(stubs);
    let mut seen = FastSet::default();
    for &cell in &cells {
        if tracer.graph.node_at.contains_key(&cell) {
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
        if !tracer.graph.node_at.contains_key(&cell)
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
fn retire(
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
                position_m: node.position_m,
                taken: false,
            });
        }
        stubs.remove(&n);
    }
}

struct Tracer<'g, 'v> {
    graph: &'g mut GlobalGraph,
    view: &'v SkeletonView<'v>,
    store: &'v SkeletonStore,
    retired: Vec<Retired>,
    id_match_radius_m: f64,
    stats: MergeStats,
    to_trace: BTreeSet<u32>,
    /// Chain cells walked in this merge.
    visited: FastSet<CellIndex>,
}

impl Tracer<'_, '_> {
    /// A node on `cells`, taking the id of a retired node of the same kind at the same anchor,
    /// else the nearest within the match radius, else a fresh one.
    fn add_node(&mut self, mut cells: Vec<CellIndex>, kind: NodeKind) {
        cells.sort_unstable_by_key(|&c| row_major_key(c));
        let geometry = self.graph.geometry;
        let n = cells.len() as f64;
        let sum = cells
            .iter()
            .map(|&c| geometry.cell_center(c))
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        let position_m = [sum[0] / n, sum[1] / n];
        let distance = |p: [f64; 2]| (p[0] - position_m[0]).hypot(p[1] - position_m[1]);
        let nearest = cells.iter().copied().min_by(|&a, &b| {
            distance(geometry.cell_center(a)).total_cmp(&distance(geometry.cell_center(b)))
        });
        let clearance_m = nearest
            .and_then(|c| self.store.clearance_m(c))
            .unwrap_or(f64::NAN);
        let anchor = cells[0];
        let same_place = self
            .retired
            .iter()
            .position(|r| !r.taken && r.kind == kind && r.anchor == anchor);
        let near = || {
            self.retired
                .iter()
                .enumerate()
                .filter(|(_, r)| !r.taken && r.kind == kind)
                .map(|(i, r)| (i, distance(r.position_m)))
                .filter(|&(_, d)| d <= self.id_match_radius_m)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        };
        let id = match same_place.or_else(near) {
            Some(i) => {
                self.retired[i].taken = true;
                self.stats.nodes_kept_id += 1;
                self.retired[i].id
            }
            None => {
                let id = self.graph.next_node_id;
                self.graph.next_node_id += 1;
                id
            }
        };
        self.stats.nodes_added += 1;
        self.graph.insert_node(GlobalNode {
            id,
            kind,
            cells,
            position_m,
            clearance_m,
            edges: Vec::new(),
        });
        self.to_trace.insert(id);
    }

    /// The junction nodes of the cluster of cells of degree ≥ 3 that holds `start`, as
    /// `extract_graph` forms them: 8-connected junction cells, plus each degree-2 cell both of
    /// whose links go into the cluster, split into parts the links connect.
    fn add_junctions(&mut self, start: CellIndex, seen: &mut FastSet<CellIndex>) {
        let view = self.view;
        let mut cluster = flood(start, seen, |c| {
            view.touching(c).filter(|&j| view.degree(j) >= 3).collect()
        });
        // A surviving node here means the dirty zone missed a change: take it in.
        let stale: BTreeSet<u32> = cluster
            .iter()
            .filter_map(|c| self.graph.node_at.get(c).copied())
            .collect();
        if !stale.is_empty() {
            self.stats.repairs += 1;
            let mut stubs = BTreeSet::new();
            retire(
                self.graph,
                &stale,
                BTreeSet::new(),
                &mut self.retired,
                &mut stubs,
                &mut self.stats,
            );
            self.to_trace.extend(stubs);
            for n in &stale {
                self.to_trace.remove(n);
            }
        }
        let mut in_cluster: FastSet<CellIndex> = cluster.iter().copied().collect();
        let mut k = 0;
        while k < cluster.len() {
            let linked: Vec<CellIndex> = view.linked(cluster[k]).collect();
            for j in linked {
                if !in_cluster.contains(&j)
                    && view.degree(j) == 2
                    && view.linked(j).all(|l| in_cluster.contains(&l))
                {
                    in_cluster.insert(j);
                    cluster.push(j);
                }
            }
            k += 1;
        }
        cluster.sort_unstable_by_key(|&c| row_major_key(c));
        let mut split_seen = FastSet::default();
        for &cell in &cluster {
            if !split_seen.contains(&cell) {
                let part = flood(cell, &mut split_seen, |c| {
                    view.linked(c).filter(|j| in_cluster.contains(j)).collect()
                });
                self.add_node(part, NodeKind::Junction);
            }
        }
    }

    /// Traces every edge leaving node `id` that is not in the graph yet, and the links inside it
    /// beyond a spanning tree of its cells (self-loops round holes smaller than the node).
    fn trace_from(&mut self, id: u32) {
        let Some(cells) = self.graph.nodes.get(&id).map(|n| n.cells.clone()) else {
            return;
        };
        for &a in &cells {
            let nexts: Vec<CellIndex> = self.view.linked(a).collect();
            for n in nexts {
                if self.graph.has_half_edge(id, a, n) {
                    continue;
                }
                match self.graph.node_at.get(&n).copied() {
                    Some(other) if other == id => {}
                    Some(other) => {
                        self.graph.insert_edge(id, other, &[a, n]);
                        self.stats.edges_added += 1;
                    }
                    None => {
                        let path = self.walk(a, n);
                        let last = path[path.len() - 1];
                        if let Some(&to) = self.graph.node_at.get(&last) {
                            // An edge still entering `to` this way is this chain's stale copy.
                            let stale = self.graph.edge_at_half(to, last, path[path.len() - 2]);
                            if let Some(stale) = stale {
                                self.stats.repairs += 1;
                                self.graph.remove_edge(stale);
                            }
                            self.graph.insert_edge(id, to, &path);
                            self.stats.edges_added += 1;
                        }
                    }
                }
            }
        }
        if cells.len() < 3 {
            return;
        }
        let local = |c: CellIndex| cells.iter().position(|&m| m == c);
        let mut parent = vec![usize::MAX; cells.len()];
        parent[0] = 0;
        let mut queue = VecDeque::from([0]);
        while let Some(k) = queue.pop_front() {
            for j in self.view.linked(cells[k]).filter_map(local) {
                if parent[j] == usize::MAX {
                    parent[j] = k;
                    queue.push_back(j);
                }
            }
        }
        for (k, &cell) in cells.iter().enumerate() {
            let linked: Vec<usize> = self.view.linked(cell).filter_map(local).collect();
            for j in linked {
                if k < j
                    && parent[j] != k
                    && parent[k] != j
                    && !self.graph.has_half_edge(id, cell, cells[j])
                {
                    self.graph.insert_edge(id, id, &[cell, cells[j]]);
                    self.stats.edges_added += 1;
                }
            }
        }
    }

    /// Walks the chain from node cell `start` through `next` to a node cell: the path, both
    /// node cells included. A chain cell whose degree is not 2 becomes a node (a repair).
    fn walk(&mut self, start: CellIndex, next: CellIndex) -> Vec<CellIndex> {
        let mut path = vec![start];
        let (mut previous, mut current) = (start, next);
        while !self.graph.node_at.contains_key(&current) {
            let links: Vec<CellIndex> = self.view.linked(current).collect();
            let following = links.iter().copied().find(|&j| j != previous);
            if links.len() != 2 || following.is_none() {
                self.stats.repairs += 1;
                let kind = match links.len() {
                    0 => NodeKind::Isolated,
                    1 => NodeKind::End,
                    _ => NodeKind::Junction,
                };
                self.add_node(vec![current], kind);
                break;
            }
            self.visited.insert(current);
            path.push(current);
            if let Some(following) = following {
                (previous, current) = (current, following);
            }
        }
        path.push(current);
        path
    }

    /// The anchor (first cell in row-major order) of the ring of degree-2 cells through `start`,
    /// or `None` (a repair) when the chain meets a node or a cell of another degree.
    fn ring_anchor(&mut self, start: CellIndex) -> Option<CellIndex> {
        let mut anchor = start;
        let first = self.view.linked(start).next()?;
        let (mut previous, mut current) = (start, first);
        self.visited.insert(start);
        while current != start {
            let links: Vec<CellIndex> = self.view.linked(current).collect();
            if links.len() != 2 || self.graph.node_at.contains_key(&current) {
                self.stats.repairs += 1;
                return None;
            }
            self.visited.insert(current);
            if row_major_key(current) < row_major_key(anchor) {
                anchor = current;
            }
            let following = if links[0] == previous {
                links[1]
            } else {
                links[0]
            };
            (previous, current) = (current, following);
        }
        Some(anchor)
    }
}

/// Breadth-first flood from `start` over `next(c)`, marking `seen`; the cells reached.
fn flood(
    start: CellIndex,
    seen: &mut FastSet<CellIndex>,
    next: impl Fn(CellIndex) -> Vec<CellIndex>,
) -> Vec<CellIndex> {
    let mut queue = VecDeque::from([start]);
    seen.insert(start);
    let mut reached = Vec::new();
    while let Some(c) = queue.pop_front() {
        reached.push(c);
        for j in next(c) {
            if seen.insert(j) {
                queue.push_back(j);
            }
        }
    }
    reached
}
