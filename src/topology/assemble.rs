//! From traced cell groups and paths to the graph in world metres: positions, ids, lengths,
//! simplified polylines and clearance.

use super::adjacency::Adjacency;
use super::extract::{Groups, Traced};
use super::simplify::douglas_peucker;
use super::{ClearanceMap, Edge, EdgeId, Graph, Node, NodeId};
use crate::geom::RasterFrame;

/// Douglas-Peucker tolerance of edge polylines, in cells. A Zhang-Suen skeleton runs a slanted
/// line as a staircase that strays up to about 0.7 cells from the straight line; one cell drops
/// that noise and keeps every bend wider than a cell.
pub const POLYLINE_TOLERANCE_CELLS: f64 = 1.0;

/// Numbers the nodes by their first cells, orients and sorts the edges, and measures both.
pub(super) fn assemble(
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
