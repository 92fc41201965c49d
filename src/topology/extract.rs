//! Skeleton → graph: group the skeleton's cells into nodes, trace the chains between them.

use std::collections::VecDeque;

use super::adjacency::Adjacency;
use super::simplify::douglas_peucker;
use super::{ClearanceMap, Edge, EdgeId, Graph, Node, NodeId, NodeKind};
use crate::geom::RasterFrame;
use crate::thinning::BitGrid;

/// Douglas-Peucker tolerance of edge polylines, in cells. A Zhang-Suen skeleton runs a slanted
/// line as a staircase that strays up to about 0.7 cells from the straight line; one cell drops
/// that noise and keeps every bend wider than a cell.
pub const POLYLINE_TOLERANCE_CELLS: f64 = 1.0;

const NO_NODE: usize = usize::MAX;

/// The graph of a skeleton (set cells of `skeleton`, placed by `frame`, with `clearance` from
/// the same raster).
///
/// Cells are linked by the rule of [`super::adjacency`]; a cell's degree is its link count.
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
    assemble(&adjacency, &groups, traced, frame, clearance)
}

/// Node candidates as groups of cell indices, and which group owns each cell.
struct Groups<'a> {
    adjacency: &'a Adjacency,
    owner: Vec<usize>,
    members: Vec<Vec<usize>>,
    kinds: Vec<NodeKind>,
}

/// One edge as found: its two groups and the cells from one node cell to the other, inclusive.
struct Traced {
    from: usize,
    to: usize,
    path: Vec<usize>,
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
                0 => drop(self.add(vec![index], NodeKind::Isolated)),
                1 => drop(self.add(vec![index], NodeKind::End)),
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
        if members.len() < 3 {
            return; // too few cells for an inner cycle
        }
        // Breadth-first spanning tree over the group's own links (members are sorted).
        let local = |i: usize| members.binary_search(&i).ok();
        let mut parent = vec![usize::MAX; members.len()];
        parent[0] = 0;
        let mut queue = VecDeque::from([0]);
        while let Some(k) = queue.pop_front() {
            for j in adjacency.linked(members[k]).filter_map(local) {
                if parent[j] == usize::MAX {
                    parent[j] = k;
                    queue.push_back(j);
                }
            }
        }
        for (k, &cell) in members.iter().enumerate() {
            for j in adjacency.linked(cell).filter_map(local) {
                if k < j && parent[j] != k && parent[k] != j {
                    traced.push(Traced {
                        from: group,
                        to: group,
                        path: vec![cell, members[j]],
                    });
                }
            }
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

fn assemble(
    adjacency: &Adjacency,
    groups: &Groups,
    traced: Vec<Traced>,
    frame: &RasterFrame,
    clearance: &ClearanceMap,
) -> Graph {
    let centre = |i: usize| {
        let c = adjacency.cells[i];
        frame.cell_center_in_world(c.col(), c.row())
    };
    let clearance_of = |i: usize| {
        let c = adjacency.cells[i];
        clearance.clearance_m(c.col(), c.row())
    };
    // Ids in the order of the groups' first cells.
    let mut order: Vec<usize> = (0..groups.members.len()).collect();
    order.sort_unstable_by_key(|&g| groups.members[g][0]);
    let mut id_of = vec![0u32; order.len()];
    let mut nodes = Vec::with_capacity(order.len());
    for (id, &g) in order.iter().enumerate() {
        id_of[g] = id as u32;
        let members = &groups.members[g];
        let n = members.len() as f64;
        let sum = members
            .iter()
            .map(|&i| centre(i))
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        let position_m = [sum[0] / n, sum[1] / n];
        let nearest = members.iter().copied().min_by(|&a, &b| {
            let (pa, pb) = (centre(a), centre(b));
            let da = (pa[0] - position_m[0]).hypot(pa[1] - position_m[1]);
            let db = (pb[0] - position_m[0]).hypot(pb[1] - position_m[1]);
            da.total_cmp(&db)
        });
        nodes.push(Node {
            id: NodeId(id as u32),
            kind: groups.kinds[g],
            position_m,
            clearance_m: nearest.map_or(f64::NAN, clearance_of),
            cells: members.iter().map(|&i| adjacency.cells[i]).collect(),
        });
    }
    let mut oriented: Vec<(u32, u32, Vec<usize>)> = traced
        .into_iter()
        .map(|t| {
            let (from, to, mut path) = (id_of[t.from], id_of[t.to], t.path);
            let reversed = || path.iter().rev().copied().collect::<Vec<_>>();
            if from > to || (from == to && reversed() < path) {
                path = reversed();
                (to, from, path)
            } else {
                (from, to, path)
            }
        })
        .collect();
    oriented.sort_unstable();
    let tolerance_m = POLYLINE_TOLERANCE_CELLS * frame.resolution_m;
    let edges = oriented
        .into_iter()
        .enumerate()
        .map(|(id, (from, to, path))| {
            let (start, end) = (&nodes[from as usize], &nodes[to as usize]);
            let inner = &path[1..path.len() - 1];
            let mut points = vec![start.position_m];
            points.extend(path.iter().map(|&i| centre(i)));
            points.push(end.position_m);
            points.dedup();
            let length_m = points
                .windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum();
            let samples: Vec<f64> = std::iter::once(start.clearance_m)
                .chain(inner.iter().map(|&i| clearance_of(i)))
                .chain(std::iter::once(end.clearance_m))
                .collect();
            Edge {
                id: EdgeId(id as u32),
                from: NodeId(from),
                to: NodeId(to),
                cells: inner.iter().map(|&i| adjacency.cells[i]).collect(),
                length_m,
                polyline_m: douglas_peucker(&points, tolerance_m),
                min_clearance_m: samples.iter().copied().fold(f64::INFINITY, f64::min),
                mean_clearance_m: samples.iter().sum::<f64>() / samples.len() as f64,
            }
        })
        .collect();
    Graph {
        frame: *frame,
        nodes,
        edges,
    }
}
