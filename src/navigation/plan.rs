//! A route on the graph: start and goal attached to the nearest skeleton point each sees, A*
//! by edge length between them, the polyline through the edges, then shortened where the robot
//! sees ahead with its radius clear.

use std::collections::BinaryHeap;

use super::route_graph::{distance, RouteGraph, Sample};
use super::{NavSpace, Queued};

/// A route to drive.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// From the start to the goal (m), shortened.
    pub polyline_m: Vec<[f64; 2]>,
    /// The polyline's length (m).
    pub length_m: f64,
    /// The length along the edges between the two attachment points (m).
    pub graph_length_m: f64,
    /// The smallest clearance over the cells the polyline crosses (m).
    pub min_clearance_m: f64,
    /// Nodes A* took off its queue.
    pub nodes_visited: usize,
    /// The edges the route runs along, in order, a part of one included.
    pub edges: Vec<usize>,
    /// The route runs along a boundary edge, in whole or in part.
    pub uses_boundary_edge: bool,
}

/// Why no route: the end named, `"start"` or `"goal"`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RouteError {
    #[error("the {end} ({x}, {y}) lies outside the map")]
    OutsideMap { end: &'static str, x: f64, y: f64 },
    #[error(
        "the robot (radius {radius_m} m) cannot stand at the {end} ({x}, {y}): the cell is not \
         free, or an occupied cell is {clearance_m:.2} m from it"
    )]
    NotDrivable {
        end: &'static str,
        x: f64,
        y: f64,
        radius_m: f64,
        clearance_m: f64,
    },
    #[error("the {end} ({x}, {y}) sees no drivable point of the graph within {limit_m} m")]
    Unattached {
        end: &'static str,
        x: f64,
        y: f64,
        limit_m: f64,
    },
    #[error("no route on the graph joins the start to the goal")]
    NoPath,
}

impl RouteError {
    /// The end at fault, `"start"` or `"goal"`; `None` when neither is.
    pub fn end(&self) -> Option<&'static str> {
        match self {
            Self::OutsideMap { end, .. }
            | Self::NotDrivable { end, .. }
            | Self::Unattached { end, .. } => Some(end),
            Self::NoPath => None,
        }
    }
}

/// How A* reached a vertex.
#[derive(Clone, Copy, Debug)]
enum Step {
    /// From the start's sample to an end of its edge (`true`: the `to` end).
    StartLeg { to_end: bool },
    /// Along a whole edge; `forward` from its `from` to its `to`.
    Edge { edge: usize, forward: bool },
    /// From an end of the goal's edge to the goal's sample.
    GoalLeg { from_to_end: bool },
    /// From the start's sample to the goal's, both on one edge.
    Direct,
}

impl RouteGraph {
    /// Plans from `from_m` to `to_m` in `space` (the one the graph was sampled in).
    pub fn plan(
        &self,
        space: &NavSpace,
        from_m: [f64; 2],
        to_m: [f64; 2],
    ) -> Result<Route, RouteError> {
        standing("start", from_m, space)?;
        standing("goal", to_m, space)?;
        let start = self.attached("start", from_m, space)?;
        let goal = self.attached("goal", to_m, space)?;
        let (a, b) = (self.samples[start], self.samples[goal]);
        let search = self.search(a, b).ok_or(RouteError::NoPath)?;
        let mut raw = vec![from_m, a.point_m];
        let mut edges = Vec::new();
        for &step in &search.steps {
            self.draw_step(step, a, b, &mut raw);
            edges.push(match step {
                Step::StartLeg { .. } | Step::Direct => a.edge,
                Step::Edge { edge, .. } => edge,
                Step::GoalLeg { .. } => b.edge,
            });
        }
        raw.push(b.point_m);
        raw.push(to_m);
        raw.dedup();
        edges.dedup();
        let polyline_m = shortcut(
            &densified(&raw, DENSE_CELLS * space.frame().resolution_m),
            space,
        );
        Ok(Route {
            length_m: polyline_m.windows(2).map(|p| distance(p[0], p[1])).sum(),
            min_clearance_m: space.min_clearance_along(&polyline_m),
            polyline_m,
            graph_length_m: search.cost_m,
            nodes_visited: search.visited,
            uses_boundary_edge: edges.iter().any(|&e| self.edges[e].line.boundary),
            edges,
        })
    }

    fn attached(
        &self,
        end: &'static str,
        point_m: [f64; 2],
        space: &NavSpace,
    ) -> Result<usize, RouteError> {
        let [x, y] = point_m;
        self.attach(point_m, space).ok_or(RouteError::Unattached {
            end,
            x,
            y,
            limit_m: super::route_graph::ATTACH_LIMIT_M,
        })
    }

    /// A* over the nodes, the start's sample and the goal's sample (vertices `n` and `n + 1`).
    fn search(&self, a: Sample, b: Sample) -> Option<Search> {
        let n = self.nodes_m.len();
        let (start, goal) = (n, n + 1);
        let position = |v: usize| match v {
            v if v == start => a.point_m,
            v if v == goal => b.point_m,
            v => self.nodes_m[v],
        };
        let heuristic = |v: usize| distance(position(v), b.point_m);
        let mut cost = vec![f64::INFINITY; n + 2];
        let mut came: Vec<Option<(usize, Step)>> = vec![None; n + 2];
        let mut queue = BinaryHeap::new();
        cost[start] = 0.0;
        queue.push(Queued(heuristic(start), start));
        let mut visited = 0;
        let mut around = Vec::new();
        while let Some(Queued(_, v)) = queue.pop() {
            if v == goal {
                return Some(self.unwind(&came, cost[goal], visited, start, goal));
            }
            visited += 1;
            around.clear();
            self.neighbours(v, a, b, &mut around);
            for &(next, step_m, step) in &around {
                let reached = cost[v] + step_m;
                if reached < cost[next] {
                    cost[next] = reached;
                    came[next] = Some((v, step));
                    queue.push(Queued(reached + heuristic(next), next));
                }
            }
        }
        None
    }

    /// Where A* can go from vertex `v` (see [`Self::search`]) and at what cost.
    fn neighbours(&self, v: usize, a: Sample, b: Sample, out: &mut Vec<(usize, f64, Step)>) {
        let n = self.nodes_m.len();
        if v == n {
            let edge = &self.edges[a.edge].line;
            if a.open_to_from {
                out.push((
                    edge.from as usize,
                    a.along_m,
                    Step::StartLeg { to_end: false },
                ));
            }
            if a.open_to_to {
                let rest_m = edge.length_m - a.along_m;
                out.push((edge.to as usize, rest_m, Step::StartLeg { to_end: true }));
            }
            if a.edge == b.edge && self.open_between(a, b) {
                out.push((n + 1, (a.along_m - b.along_m).abs(), Step::Direct));
            }
            return;
        }
        for &(edge, at_from) in &self.adjacency[v] {
            let route_edge = &self.edges[edge];
            if route_edge.drivable {
                let line = &route_edge.line;
                let other = if at_from { line.to } else { line.from };
                let step = Step::Edge {
                    edge,
                    forward: at_from,
                };
                out.push((other as usize, line.length_m, step));
            }
        }
        let goal_edge = &self.edges[b.edge].line;
        if v == goal_edge.from as usize && b.open_to_from {
            out.push((n + 1, b.along_m, Step::GoalLeg { from_to_end: false }));
        }
        if v == goal_edge.to as usize && b.open_to_to {
            let rest_m = goal_edge.length_m - b.along_m;
            out.push((n + 1, rest_m, Step::GoalLeg { from_to_end: true }));
        }
    }

    /// Every sample between two samples of one edge is drivable.
    fn open_between(&self, a: Sample, b: Sample) -> bool {
        let edge = &self.edges[a.edge];
        let samples = &self.samples[edge.first_sample..edge.first_sample + edge.sample_count];
        let (lo, hi) = (a.along_m.min(b.along_m), a.along_m.max(b.along_m));
        samples
            .iter()
            .filter(|s| (lo..=hi).contains(&s.along_m))
            .all(|s| s.open_to_from || s.open_to_to)
    }

    fn unwind(
        &self,
        came: &[Option<(usize, Step)>],
        cost_m: f64,
        visited: usize,
        start: usize,
        goal: usize,
    ) -> Search {
        let mut steps = Vec::new();
        let mut v = goal;
        while v != start {
            let Some((previous, step)) = came[v] else {
                break;
            };
            steps.push(step);
            v = previous;
        }
        steps.reverse();
        Search {
            steps,
            cost_m,
            visited,
        }
    }

    /// Appends the polyline vertices of one step (its first point is already drawn).
    fn draw_step(&self, step: Step, a: Sample, b: Sample, out: &mut Vec<[f64; 2]>) {
        let vertices = |edge: usize| &self.edges[edge].line.polyline_m;
        match step {
            Step::StartLeg { to_end: true } => out.extend(&vertices(a.edge)[a.segment + 1..]),
            Step::StartLeg { to_end: false } => {
                out.extend(vertices(a.edge)[..=a.segment].iter().rev());
            }
            Step::Edge {
                edge,
                forward: true,
            } => out.extend(vertices(edge)),
            Step::Edge {
                edge,
                forward: false,
            } => out.extend(vertices(edge).iter().rev()),
            Step::GoalLeg { from_to_end: false } => out.extend(&vertices(b.edge)[..=b.segment]),
            Step::GoalLeg { from_to_end: true } => {
                out.extend(vertices(b.edge)[b.segment + 1..].iter().rev());
            }
            Step::Direct => {
                let line = vertices(a.edge);
                if a.along_m <= b.along_m {
                    out.extend(&line[a.segment + 1..=b.segment.max(a.segment)]);
                } else {
                    out.extend(line[b.segment + 1..=a.segment.max(b.segment)].iter().rev());
                }
            }
        }
    }
}

/// The robot can stand at the end: inside the map, on a drivable cell.
fn standing(end: &'static str, point_m: [f64; 2], space: &NavSpace) -> Result<(), RouteError> {
    let [x, y] = point_m;
    if space.frame().cell_of_world(point_m).is_none() {
        return Err(RouteError::OutsideMap { end, x, y });
    }
    if !space.is_drivable(point_m) {
        return Err(RouteError::NotDrivable {
            end,
            x,
            y,
            radius_m: space.radius_m(),
            clearance_m: space.clearance_at(point_m),
        });
    }
    Ok(())
}

struct Search {
    steps: Vec<Step>,
    cost_m: f64,
    visited: usize,
}

/// The raw route is cut every this many cells before it is pulled taut, so that a shortcut
/// can leave the skeleton where the corner it turns round is, not only at its vertices.
const DENSE_CELLS: f64 = 3.0;

/// `points` with points added so that none is more than `step_m` from the next.
fn densified(points: &[[f64; 2]], step_m: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(points.len());
    for pair in points.windows(2) {
        let steps = (distance(pair[0], pair[1]) / step_m).ceil().max(1.0) as usize;
        for j in 0..steps {
            let t = j as f64 / steps as f64;
            out.push([
                pair[0][0] + (pair[1][0] - pair[0][0]) * t,
                pair[0][1] + (pair[1][1] - pair[0][1]) * t,
            ]);
        }
    }
    out.extend(points.last());
    out
}

/// String pulling: from each kept point on to the farthest point ahead the robot sees, found
/// by galloping then bisecting (a corridor seen straight down costs a few sight lines, not one
/// a point).
fn shortcut(points: &[[f64; 2]], space: &NavSpace) -> Vec<[f64; 2]> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let mut kept = vec![first];
    let mut i = 0;
    while i + 1 < points.len() {
        i = farthest_seen(points, i, space);
        kept.push(points[i]);
    }
    kept
}

/// The last point after `i` that `i` sees, taking the next point as seen (the route's own
/// step) and sight as holding up to where it first fails.
fn farthest_seen(points: &[[f64; 2]], i: usize, space: &NavSpace) -> usize {
    let last = points.len() - 1;
    let mut seen = i + 1;
    let mut step = 1;
    while seen < last {
        let probe = (seen + step).min(last);
        if !space.sees(points[i], points[probe]) {
            let mut blocked = probe;
            while blocked - seen > 1 {
                let middle = (seen + blocked) / 2;
                if space.sees(points[i], points[middle]) {
                    seen = middle;
                } else {
                    blocked = middle;
                }
            }
            break;
        }
        seen = probe;
        step *= 2;
    }
    seen
}
