//! Skeleton → graph: group the skeleton's cells into nodes, trace the chains between them.

use std::collections::VecDeque;

use super::adjacency::Adjacency;
use super::assemble::{assemble, Traced};
use super::{ClearanceMap, Graph, NodeKind};
use crate::geom::RasterFrame;
use crate::thinning::BitGrid;

const NO_NODE: usize = usize::MAX;

/// The graph of a skeleton (set cells of `skeleton`, placed by `frame`, with `clearance` from
/// the same raster).
///
/// Cells are linked as in digital topology's m-adjacency: 4-neighbours always, diagonal
/// neighbours only when neither cell between them is a skeleton cell (so a staircase corner is a
/// bend, not a junction), and the top side of every full 2 × 2 window of skeleton cells is cut (so
/// a clump is not a cycle). A cell's degree is its number of links.
/// Nodes: every cell of degree 0 (isolated) or 1 (end); every 8-connected cluster of cells of
/// degree ≥ 3 (one junction, together with any degree-2 cell both of whose links go into the
/// cluster; a cluster that the links do not connect is split into its linked parts, so no cycle
/// is invented); and one ring node on each component made only of degree-2 cells. Edges: every
/// chain of degree-2 cells between two node cells, every link between two different nodes (an
/// edge with no cells), and every link inside a junction beyond a spanning tree of its cells (a
/// self-loop round a hole smaller than the junction). So every skeleton cell is in exactly one
/// node or edge, and the graph has the skeleton's components and holes.
///
/// Node ids follow the nodes' first cells in row-major order. Edges run from the lower id to the
/// higher (a self-loop in its lexicographically smaller direction) and are sorted by
/// (from, to, cells).
///
/// # Panics
/// When `skeleton`, `frame` and `clearance` differ in size: a caller's bug.
pub fn extract_graph(skeleton: &BitGrid, frame: &RasterFrame, clearance: &ClearanceMap) -> Graph {
    assert!(
        (skeleton.width(), skeleton.height()) == (frame.width, frame.height)
            && (clearance.width(), clearance.height()) == (frame.width, frame.height),
        "skeleton, frame and clearance must cover the same raster"
    );
    let adjacency = Adjacency::new(skeleton);
    let mut groups = Groups::new(&adjacency);
    groups.find_ends_and_junctions();
    let mut traced = Vec::new();
    let mut in_chain = vec![false; adjacency.len()];
    for group in 0..groups.members.len() {
        groups.trace_from(group, &mut in_chain, &mut traced);
    }
    // What is left is junction-free rings: a node on each, then its self-loop.
    for index in 0..adjacency.len() {
        if groups.owner[index] == NO_NODE && !in_chain[index] {
            let group = groups.add(vec![index], NodeKind::Ring);
            groups.trace_from(group, &mut in_chain, &mut traced);
        }
    }
    assemble(
        &adjacency,
        (&groups.members, &groups.kinds),
        traced,
        frame,
        clearance,
    )
}

/// Node candidates as groups of cell indices, and which group owns each cell.
pub(super) struct Groups<'a> {
    adjacency: &'a Adjacency,
    owner: Vec<usize>,
    pub members: Vec<Vec<usize>>,
    pub kinds: Vec<NodeKind>,
}

impl<'a> Groups<'a> {
    fn new(adjacency: &'a Adjacency) -> Self {
        Self {
            adjacency,
            owner: vec![NO_NODE; adjacency.len()],
            members: Vec::new(),
            kinds: Vec::new(),
        }
    }

    fn add(&mut self, mut cells: Vec<usize>, kind: NodeKind) -> usize {
        cells.sort_unstable();
        let group = self.members.len();
        for &cell in &cells {
            self.owner[cell] = group;
        }
        self.members.push(cells);
        self.kinds.push(kind);
        group
    }

    fn find_ends_and_junctions(&mut self) {
        let adjacency = self.adjacency;
        let is_junction = |i: usize| adjacency.degree(i) >= 3;
        let mut seen = vec![false; adjacency.len()];
        // Scratch marks, cleared after each cluster so the pass stays linear.
        let mut in_cluster = vec![false; adjacency.len()];
        let mut split_seen = vec![false; adjacency.len()];
        for index in 0..adjacency.len() {
            match adjacency.degree(index) {
                0 => {
                    self.add(vec![index], NodeKind::Isolated);
                }
                1 => {
                    self.add(vec![index], NodeKind::End);
                }
                2 => {}
                _ if !seen[index] => {
                    let mut cluster = flood(index, &mut seen, |i| {
                        adjacency.touching(i).filter(|&j| is_junction(j)).collect()
                    });
                    for &i in &cluster {
                        in_cluster[i] = true;
                    }
                    for k in 0..cluster.len() {
                        for j in adjacency.linked(cluster[k]) {
                            if adjacency.degree(j) == 2
                                && !in_cluster[j]
                                && adjacency.linked(j).all(|l| in_cluster[l])
                            {
                                in_cluster[j] = true;
                                cluster.push(j);
                            }
                        }
                    }
                    for &start in &cluster {
                        if !split_seen[start] {
                            let part = flood(start, &mut split_seen, |i| {
                                adjacency.linked(i).filter(|&j| in_cluster[j]).collect()
                            });
                            self.add(part, NodeKind::Junction);
                        }
                    }
                    for &i in &cluster {
                        in_cluster[i] = false;
                    }
                }
                _ => {}
            }
        }
    }

    /// Traces every edge that leaves a cell of `group` and was not traced before, and the links
    /// inside the group beyond a spanning tree of it (self-loops).
    fn trace_from(&self, group: usize, in_chain: &mut [bool], traced: &mut Vec<Traced>) {
        let adjacency = self.adjacency;
        let members = &self.members[group];
        for &start in members {
            for next in adjacency.linked(start) {
                let owner = self.owner[next];
                if owner == group {
                    continue;
                } else if owner != NO_NODE {
                    if start < next {
                        traced.push(Traced {
                            from: group,
                            to: owner,
                            path: vec![start, next],
                        });
                    }
                } else if !in_chain[next] {
                    traced.push(self.walk(group, start, next, in_chain));
                }
            }
        }
        // Members are sorted: a linked cell's index among them by binary search.
        let local = |i: usize| members.binary_search(&i).ok();
        let inner = links_beyond_spanning_tree(members.len(), |k| {
            adjacency.linked(members[k]).filter_map(local)
        });
        for (k, j) in inner {
            traced.push(Traced {
                from: group,
                to: group,
                path: vec![members[k], members[j]],
            });
        }
    }

    /// Walks a chain of degree-2 cells from node cell `start` through `next` to a node cell.
    fn walk(&self, group: usize, start: usize, next: usize, in_chain: &mut [bool]) -> Traced {
        let mut path = vec![start];
        let (mut previous, mut current) = (start, next);
        while self.owner[current] == NO_NODE {
            in_chain[current] = true;
            path.push(current);
            let Some(following) = self.adjacency.linked(current).find(|&j| j != previous) else {
                unreachable!("a cell of degree 2 has a link besides the one it was entered by");
            };
            (previous, current) = (current, following);
        }
        path.push(current);
        Traced {
            from: group,
            to: self.owner[current],
            path,
        }
    }
}

/// Breadth-first flood from `start` over `next(i)`, marking `seen`; the cells reached.
fn flood(start: usize, seen: &mut [bool], next: impl Fn(usize) -> Vec<usize>) -> Vec<usize> {
    let mut queue = VecDeque::from([start]);
    seen[start] = true;
    let mut reached = Vec::new();
    while let Some(i) = queue.pop_front() {
        reached.push(i);
        for j in next(i) {
            if !seen[j] {
                seen[j] = true;
                queue.push_back(j);
            }
        }
    }
    reached
}

/// The links among a node's `n` cells beyond a breadth-first spanning tree of them from its
/// first cell, each as (k, j) with k < j, in order of k: each closes a loop inside the node (a
/// self-loop round a hole smaller than the node). `linked(k)` gives the indices of the node's
/// cells linked to cell `k`.
pub(crate) fn links_beyond_spanning_tree<I: Iterator<Item = usize>>(
    n: usize,
    linked: impl Fn(usize) -> I,
) -> Vec<(usize, usize)> {
    if n < 3 {
        return Vec::new(); // too few cells for an inner cycle
    }
    let mut parent = vec![usize::MAX; n];
    parent[0] = 0;
    let mut queue = VecDeque::from([0]);
    while let Some(k) = queue.pop_front() {
        for j in linked(k) {
            if parent[j] == usize::MAX {
                parent[j] = k;
                queue.push_back(j);
            }
        }
    }
    (0..n)
        .flat_map(|k| linked(k).map(move |j| (k, j)))
        .filter(|&(k, j)| k < j && parent[j] != k && parent[k] != j)
        .collect()
}
