//! Loops around objects: a cycle of the graph whose winding number around a point is not zero.
//!
//! The winding number of a closed walk around p is the angle its polylines sweep around p over
//! 2π, and it is additive: a linear function on the graph's cycle space. So some cycle winds
//! around p exactly when some cycle of a basis does. The basis used is the fundamental cycles of
//! a breadth-first spanning forest: each node gets the angle swept along its tree path from the
//! root, and the cycle closed by a non-tree edge u→v sweeps φ(u) + θ(u→v) − φ(v). That is exact
//! for any drawing, planar or not, as long as p lies on no edge.

use std::collections::VecDeque;
use std::f64::consts::TAU;

use super::branches::incidence;
use super::TruthError;
use crate::topology::{EdgeId, Graph};
use crate::world::World;

/// A cycle winding around a point: the non-tree edge that closes it (the cycle is that edge with
/// the spanning-forest paths between its ends) and its winding number (counter-clockwise > 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoopAround {
    pub closing_edge: EdgeId,
    pub winding: i64,
}

/// The first fundamental cycle (by closing edge id) with a non-zero winding number around
/// `point_m`, if the graph has any cycle around it.
pub fn loop_around(graph: &Graph, point_m: [f64; 2]) -> Option<LoopAround> {
    let swept: Vec<f64> = graph
        .edges
        .iter()
        .map(|e| swept_angle(&e.polyline_m, point_m))
        .collect();
    let incident = incidence(graph);
    let mut angle = vec![f64::NAN; graph.nodes.len()];
    let mut tree_edge = vec![false; graph.edges.len()];
    for root in 0..graph.nodes.len() {
        if !angle[root].is_nan() {
            continue;
        }
        angle[root] = 0.0;
        let mut queue = VecDeque::from([root]);
        while let Some(u) = queue.pop_front() {
            for &(e, v) in &incident[u] {
                let v = v.0 as usize;
                if !angle[v].is_nan() {
                    continue;
                }
                let edge = &graph.edges[e.0 as usize];
                let theta = if edge.from.0 as usize == u {
                    swept[e.0 as usize]
                } else {
                    -swept[e.0 as usize]
                };
                angle[v] = angle[u] + theta;
                tree_edge[e.0 as usize] = true;
                queue.push_back(v);
            }
        }
    }
    graph.edges.iter().find_map(|e| {
        if tree_edge[e.id.0 as usize] {
            return None;
        }
        let (u, v) = (e.from.0 as usize, e.to.0 as usize);
        let total = angle.get(u)? + swept[e.id.0 as usize] - angle.get(v)?;
        let winding = (total / TAU).round() as i64;
        (winding != 0).then_some(LoopAround {
            closing_edge: e.id,
            winding,
        })
    })
}

/// [`loop_around`] a point strictly inside the named object of `world` (a static solid or a
/// movable one at time 0). Edges lie in free space, so every point of the object gives the same
/// answer.
pub fn loop_around_object(
    graph: &Graph,
    world: &World,
    name: &str,
) -> Result<Option<LoopAround>, TruthError> {
    let outline = world
        .object_outline(name)
        .ok_or_else(|| TruthError::NoObject {
            name: name.to_string(),
        })?;
    // Solid lies on the left of each outline segment: probe just left of a segment's middle.
    let inside = outline
        .iter()
        .flat_map(|s| {
            let (d, length) = ([s.b[0] - s.a[0], s.b[1] - s.a[1]], s.length_m());
            let m = s.point_at(0.5);
            [1e-4, 1e-3, 1e-2].map(move |k| {
                let offset = k * length.max(1e-3);
                [m[0] - d[1] / length * offset, m[1] + d[0] / length * offset]
            })
        })
        .find(|&p| world.is_inside_solid(p))
        .ok_or_else(|| TruthError::NoInterior {
            name: name.to_string(),
        })?;
    Ok(loop_around(graph, inside))
}

/// The signed angle `points` sweep around `p` (rad).
fn swept_angle(points: &[[f64; 2]], p: [f64; 2]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (
                [w[0][0] - p[0], w[0][1] - p[1]],
                [w[1][0] - p[0], w[1][1] - p[1]],
            );
            (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1])
        })
        .sum()
}
