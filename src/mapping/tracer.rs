//! The tracer of the merge: nodes from the patched skeleton, with ids taken over from the nodes
//! they replace, and its chains walked out to the nearest nodes (for rings, and for repairs).

use std::collections::{BTreeMap, VecDeque};

use crate::grid::CellIndex;
use crate::topology::NodeKind;

use super::global_graph::{GlobalGraph, GlobalNode};
use super::view::SkeletonView;
use crate::fast_hash::FastSet;
use crate::geom::row_major_key;

pub(super) struct Tracer<'g, 'v> {
    pub(super) graph: &'g mut GlobalGraph,
    pub(super) view: &'v SkeletonView<'v>,
    pub(super) retired: Vec<Retired>,
    pub(super) id_match_radius_m: f64,
    pub(super) stats: MergeStats,
    /// Chain cells walked in this merge.
    pub(super) visited: FastSet<CellIndex>,
}

impl Tracer<'_, '_> {
    /// A node on `cells`, taking the id of a retired node of the same kind at the same anchor,
    /// else the nearest within the match radius, else a fresh one.
    pub(super) fn add_node(&mut self, mut cells: Vec<CellIndex>, kind: NodeKind) {
        cells.sort_unstable_by_key(|&c| row_major_key(c));
        let (position_m, _) = GlobalNode::place(&cells, &self.graph.geometry);
        let distance = |p: [f64; 2]| (p[0] - position_m[0]).hypot(p[1] - position_m[1]);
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
            cells: cells.into_boxed_slice(),
        });
    }

    /// The junction nodes of the cluster of cells of degree ≥ 3 that holds `start`, as
    /// `extract_graph` forms them: 8-connected junction cells, plus each degree-2 cell both of
    /// whose links go into the cluster, split into parts the links connect.
    pub(super) fn add_junctions(&mut self, start: CellIndex, seen: &mut FastSet<CellIndex>) {
        let view = self.view;
        let mut cluster = flood(start, seen, |c| {
            view.touching(c).filter(|&j| view.degree(j) >= 3).collect()
        });
        // A surviving node here means the dirty zone missed a change: take it in.
        let stale: BTreeMap<u32, CellIndex> = cluster
            .iter()
            .filter_map(|&c| Some((self.graph.node_at(c)?, c)))
            .collect();
        if !stale.is_empty() {
            self.stats.repairs += 1;
            retire(self.graph, &stale, &mut self.retired, &mut self.stats);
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

    /// Walks the chain of degree-2 cells through `start` (no node) both ways to its ends. Ends
    /// at nodes: an edge, nothing to do. Closed on itself: a ring, which gets a node at its
    /// anchor (first cell in row-major order). An end on a cell that is no node although its
    /// degree is not 2 becomes a node (a repair: the dirty zone missed a change).
    ///
    /// A ring's node outside the dirty zone is not re-derived when the zone puts a node on its
    /// chain or cuts it: a chain that ends at a ring's node one way and at another node the
    /// other way is no ring, and that node goes; the chain is then walked again through its
    /// cell (two rings joined into one loop get one node again).
    pub(super) fn walk_chain(&mut self, start: CellIndex) {
        self.visited.insert(start);
        let mut anchor = start;
        let mut ends = Vec::new();
        let firsts: Vec<CellIndex> = self.view.linked(start).collect();
        for first in firsts {
            let (mut previous, mut current) = (start, first);
            loop {
                if current == start {
                    self.add_node(vec![anchor], NodeKind::Ring);
                    return;
                }
                if let Some(id) = self.graph.node_at(current) {
                    ends.push((id, current));
                    break;
                }
                let links: Vec<CellIndex> = self.view.linked(current).collect();
                if links.len() != 2 {
                    self.stats.repairs += 1;
                    let kind = match links.len() {
                        0 => NodeKind::Isolated,
                        1 => NodeKind::End,
                        _ => NodeKind::Junction,
                    };
                    self.add_node(vec![current], kind);
                    ends.extend(self.graph.node_at(current).map(|id| (id, current)));
                    break;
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
        }
        let [(a, at_a), (b, at_b)] = ends[..] else {
            return;
        };
        let mut removed = false;
        for (id, cell) in [(a, at_a), (b, at_b)] {
            if a != b
                && self.graph.kind(id) == Some(NodeKind::Ring)
                && self.graph.remove_node(id, cell).is_some()
            {
                self.stats.nodes_removed += 1;
                removed = true;
            }
        }
        if removed {
            self.walk_chain(start);
        }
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

/// What one merge changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MergeStats {
    /// Nodes taken out (they had a cell in the dirty zone).
    pub nodes_removed: usize,
    /// Nodes traced anew; those that took over a removed node's id are `nodes_kept_id`.
    pub nodes_added: usize,
    pub nodes_kept_id: usize,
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

/// Removes the doomed nodes (by id, each with one of its cells), offering their ids to the nodes
/// derived in their place; the cells they had.
pub(super) fn retire(
    graph: &mut GlobalGraph,
    doomed: &BTreeMap<u32, CellIndex>,
    retired: &mut Vec<Retired>,
    stats: &mut MergeStats,
) -> Vec<CellIndex> {
    let mut cells = Vec::new();
    for (&n, &cell) in doomed {
        if let Some(node) = graph.remove_node(n, cell) {
            cells.extend(node.cells.iter().copied());
            stats.nodes_removed += 1;
            retired.push(Retired {
                id: node.id,
                kind: node.kind,
                anchor: node.cells[0],
                position_m: node.position_m(&graph.geometry),
                taken: false,
            });
        }
    }
    cells
}
