//! From traced cell groups and paths to the graph in world metres: positions, ids, lengths,
//! simplified polylines and clearance. [`chain_edge`] and [`listed_backwards`] are the edge
//! builder the incremental map's export uses too, so both draw edges alike.

use super::adjacency::Adjacency;
use super::simplify::douglas_peucker;
use super::{Cell, ClearanceMap, Edge, EdgeId, Graph, Node, NodeId, NodeKind};
use crate::geom::{polyline_length_m, RasterFrame};

/// Douglas-Peucker tolerance of edge polylines, in cells. A Zhang-Suen skeleton runs a slanted
/// line as a staircase that strays up to about 0.7 cells from the straight line; one cell drops
/// that noise and keeps every bend wider than a cell.
pub const POLYLINE_TOLERANCE_CELLS: f64 = 1.0;

/// One edge as found: its two groups and the cells from one node cell to the other, inclusive.
pub(super) struct Traced {
    pub from: usize,
    pub to: usize,
    pub path: Vec<usize>,
}

/// Whether a chain traced from node `from` to node `to`, whose cells have the row-major `keys`
/// in the order traced, is listed the other way round: an edge runs from the lower id, and a
/// self-loop in the direction whose keys are lexicographically smaller.
pub(crate) fn listed_backwards<K: Ord>(from: u32, to: u32, keys: &[K]) -> bool {
    from > to || (from == to && keys.iter().rev().lt(keys.iter()))
}

/// The edge along a chain of skeleton cells from `start` to `end`: the polyline from the start
/// node's position through `centres` (every cell of the chain, node cells at both ends
/// included) to the end node's, its length, its Douglas-Peucker simplification within
/// `tolerance_m`, and clearance over the nodes and the `inner_clearance_m` of the `cells`
/// strictly between them.
pub(crate) fn chain_edge(
    id: usize,
    (start, end): (&Node, &Node),
    centres: impl Iterator<Item = [f64; 2]>,
    inner_clearance_m: impl Iterator<Item = f64>,
    cells: Vec<Cell>,
    tolerance_m: f64,
) -> Edge {
    let mut points = vec![start.position_m];
    points.extend(centres);
    points.push(end.position_m);
    points.dedup();
    let samples: Vec<f64> = std::iter::once(start.clearance_m)
        .chain(inner_clearance_m)
        .chain(std::iter::once(end.clearance_m))
        .collect();
    Edge::measured(
        EdgeId(id as u32),
        (start.id, end.id),
        cells,
        polyline_length_m(&points),
        douglas_peucker(&points, tolerance_m),
        &samples,
    )
}

/// Numbers the nodes (cell groups `members` of `kinds`) by their first cells, orients and sorts
/// the edges, and measures both.
pub(super) fn assemble(
    adjacency: &Adjacency,
    (members, kinds): (&[Vec<usize>], &[NodeKind]),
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
    let mut order: Vec<usize> = (0..members.len()).collect();
    order.sort_unstable_by_key(|&g| members[g][0]);
    let mut id_of = vec![0u32; order.len()];
    let mut nodes = Vec::with_capacity(order.len());
    for (id, &g) in order.iter().enumerate() {
        id_of[g] = id as u32;
        let members = &members[g];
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
            kind: kinds[g],
            position_m,
            clearance_m: nearest.map_or(f64::NAN, clearance_of),
            cells: members.iter().map(|&i| adjacency.cells[i]).collect(),
        });
    }
    // Adjacency indices are in row-major order, so they are the cells' keys.
    let mut oriented: Vec<(u32, u32, Vec<usize>)> = traced
        .into_iter()
        .map(|t| {
            let (from, to, mut path) = (id_of[t.from], id_of[t.to], t.path);
            if listed_backwards(from, to, &path) {
                path.reverse();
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
            let inner = &path[1..path.len() - 1];
            chain_edge(
                id,
                (&nodes[from as usize], &nodes[to as usize]),
                path.iter().map(|&i| centre(i)),
                inner.iter().map(|&i| clearance_of(i)),
                inner.iter().map(|&i| adjacency.cells[i]).collect(),
                tolerance_m,
            )
        })
        .collect();
    Graph {
        frame: *frame,
        nodes,
        edges,
    }
}
