//! A topological graph made ready for routes: every edge sampled along its polyline once a
//! cell, each sample marked drivable or not, and the drivable samples bucketed by place so
//! that a start or goal finds the nearest one it can see.

use std::collections::BTreeMap;

use super::NavSpace;
use crate::io::graph_json::GraphJson;
use crate::topology::{EdgeId, Graph};

/// Side of the buckets the samples are found by (m).
const BUCKET_M: f64 = 1.0;
/// Where a start or goal looks for the skeleton no further (m): a robot that sees none of it
/// within this distance stands outside the graph's reach.
pub const ATTACH_LIMIT_M: f64 = 25.0;

/// An edge as a route graph takes it: ends, length along the graph, drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeLine {
    pub from: u32,
    pub to: u32,
    /// Length along the skeleton (m): what a route pays for the edge.
    pub length_m: f64,
    /// From `from`'s position to `to`'s (m).
    pub polyline_m: Vec<[f64; 2]>,
    /// A boundary edge in the GUIDE's sense (it runs into a wall).
    pub boundary: bool,
}

#[derive(Clone, Debug)]
pub(super) struct RouteEdge {
    pub line: EdgeLine,
    /// Every sample of the edge is drivable: a route may pass it from end to end.
    pub drivable: bool,
    pub first_sample: usize,
    pub sample_count: usize,
}

/// A point of an edge's polyline.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sample {
    pub point_m: [f64; 2],
    pub edge: usize,
    /// Along the edge from `from`, scaled to its `length_m` (m).
    pub along_m: f64,
    /// The polyline segment the sample lies on (vertex `segment` to `segment + 1`).
    pub segment: usize,
    /// Every sample from the edge's `from` to this one is drivable.
    pub open_to_from: bool,
    /// Every sample from this one to the edge's `to` is drivable.
    pub open_to_to: bool,
}

/// The graph a route is planned on, tied to the space it was sampled in.
#[derive(Clone, Debug)]
pub struct RouteGraph {
    pub(super) nodes_m: Vec<[f64; 2]>,
    pub(super) edges: Vec<RouteEdge>,
    /// Per node: the edges at it and whether it is their `from` end.
    pub(super) adjacency: Vec<Vec<(usize, bool)>>,
    pub(super) samples: Vec<Sample>,
    buckets: Vec<Vec<u32>>,
    bucket_dims: [usize; 2],
    origin_m: [f64; 2],
}

impl RouteGraph {
    /// A topology graph, its boundary edges flagged (`truth::boundary_edges`). With
    /// `through_cells`, an edge is followed through its cells' centres (a skeleton's chain: its
    /// simplified polyline may cut a doorway's corner by a cell); else along its polyline (the
    /// exact GVG's curves, whose cells are only where they pass).
    pub fn of_graph(
        graph: &Graph,
        boundary: &[EdgeId],
        space: &NavSpace,
        through_cells: bool,
    ) -> Self {
        let nodes_m: Vec<[f64; 2]> = graph.nodes.iter().map(|n| n.position_m).collect();
        let frame = space.frame();
        let edges = graph
            .edges
            .iter()
            .map(|e| {
                let polyline_m = match through_cells && !e.cells.is_empty() {
                    true => std::iter::once(nodes_m[e.from.0 as usize])
                        .chain(
                            e.cells
                                .iter()
                                .map(|c| frame.cell_center_in_world(c.col(), c.row())),
                        )
                        .chain(std::iter::once(nodes_m[e.to.0 as usize]))
                        .collect(),
                    false => e.polyline_m.clone(),
                };
                EdgeLine {
                    from: e.from.0,
                    to: e.to.0,
                    length_m: e.length_m,
                    polyline_m,
                    boundary: boundary.contains(&e.id),
                }
            })
            .collect();
        Self::new(nodes_m, edges, space)
    }

    /// Edges whose ends are not among `nodes_m` are left out.
    pub fn new(nodes_m: Vec<[f64; 2]>, edges: Vec<EdgeLine>, space: &NavSpace) -> Self {
        let step_m = space.frame().resolution_m;
        let mut adjacency = vec![Vec::new(); nodes_m.len()];
        let mut route_edges = Vec::new();
        let mut samples = Vec::new();
        let known = |id: u32| (id as usize) < nodes_m.len();
        let mut edges: Vec<EdgeLine> = edges
            .into_iter()
            .filter(|e| known(e.from) && known(e.to))
            .collect();
        // A node without an edge (a skeleton that is one point, a small room's) is a place a
        // route can still pass: an edge of no length from it to itself.
        let mut has_edge = vec![false; nodes_m.len()];
        for e in &edges {
            has_edge[e.from as usize] = true;
            has_edge[e.to as usize] = true;
        }
        for (node, _) in has_edge.iter().enumerate().filter(|(_, has)| !**has) {
            edges.push(EdgeLine {
                from: node as u32,
                to: node as u32,
                length_m: 0.0,
                polyline_m: vec![nodes_m[node]],
                boundary: false,
            });
        }
        for line in edges {
            let index = route_edges.len();
            let first_sample = samples.len();
            samples.extend(sample_edge(&line, index, step_m, space));
            let edge_samples = &samples[first_sample..];
            let drivable = edge_samples.first().is_some_and(|s| s.open_to_to);
            adjacency[line.from as usize].push((index, true));
            adjacency[line.to as usize].push((index, false));
            route_edges.push(RouteEdge {
                drivable,
                first_sample,
                sample_count: edge_samples.len(),
                line,
            });
        }
        let frame = space.frame();
        let extent_m = [
            frame.width as f64 * frame.resolution_m,
            frame.height as f64 * frame.resolution_m,
        ];
        let bucket_dims = extent_m.map(|e| (e / BUCKET_M).ceil().max(1.0) as usize);
        let mut graph = Self {
            nodes_m,
            edges: route_edges,
            adjacency,
            samples,
            buckets: vec![Vec::new(); bucket_dims[0] * bucket_dims[1]],
            bucket_dims,
            origin_m: frame.origin_m,
        };
        for (i, sample) in graph.samples.iter().enumerate() {
            if sample.open_to_from || sample.open_to_to {
                let b = graph.bucket_of(sample.point_m);
                graph.buckets[b[1] * bucket_dims[0] + b[0]].push(i as u32);
            }
        }
        graph
    }

    pub fn node_count(&self) -> usize {
        self.nodes_m.len()
    }

    /// The drivable sample nearest to `point_m` that the robot sees from there, within
    /// [`ATTACH_LIMIT_M`].
    pub(super) fn attach(&self, point_m: [f64; 2], space: &NavSpace) -> Option<usize> {
        let centre = self.bucket_of(point_m);
        let mut pending: Vec<(f64, u32)> = Vec::new();
        let rings = (ATTACH_LIMIT_M / BUCKET_M).ceil() as usize + 1;
        for ring in 0..=rings {
            for b in self.ring(centre, ring) {
                pending.extend(self.buckets[b].iter().map(|&s| {
                    let p = self.samples[s as usize].point_m;
                    (distance(p, point_m), s)
                }));
            }
            // Nearest last; ties by sample index, so the pick never depends on bucket order.
            pending.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.cmp(&a.1)));
            // Every sample not yet gathered lies farther than this.
            let settled_m = (ring as f64 * BUCKET_M).min(ATTACH_LIMIT_M);
            while let Some(&(d, s)) = pending.last() {
                if d > settled_m && ring < rings {
                    break;
                }
                pending.pop();
                if d <= ATTACH_LIMIT_M && space.sees(point_m, self.samples[s as usize].point_m) {
                    return Some(s as usize);
                }
            }
        }
        None
    }

    fn bucket_of(&self, point_m: [f64; 2]) -> [usize; 2] {
        [0, 1].map(|axis| {
            let b = ((point_m[axis] - self.origin_m[axis]) / BUCKET_M).floor();
            (b.max(0.0) as usize).min(self.bucket_dims[axis] - 1)
        })
    }

    /// The buckets at Chebyshev distance `ring` from `centre`, inside the map.
    fn ring(&self, centre: [usize; 2], ring: usize) -> impl Iterator<Item = usize> + '_ {
        let [w, h] = self.bucket_dims.map(|d| d as isize);
        let (cx, cy, r) = (centre[0] as isize, centre[1] as isize, ring as isize);
        (cy - r..=cy + r)
            .flat_map(move |y| (cx - r..=cx + r).map(move |x| (x, y)))
            .filter(move |&(x, y)| (x - cx).abs().max((y - cy).abs()) == r)
            .filter(move |&(x, y)| x >= 0 && y >= 0 && x < w && y < h)
            .map(move |(x, y)| (y * w + x) as usize)
    }
}

/// The edge's samples, every `step_m` (a cell: finer buys nothing the drivable cells can tell) along each polyline segment and at its last vertex.
fn sample_edge(line: &EdgeLine, edge: usize, step_m: f64, space: &NavSpace) -> Vec<Sample> {
    let polyline = &line.polyline_m;
    let total_m: f64 = polyline.windows(2).map(|p| distance(p[0], p[1])).sum();
    let scale = if total_m > 0.0 {
        line.length_m / total_m
    } else {
        0.0
    };
    let mut points = Vec::new();
    let mut walked_m = 0.0;
    for (segment, pair) in polyline.windows(2).enumerate() {
        let length_m = distance(pair[0], pair[1]);
        let steps = (length_m / step_m).ceil().max(1.0) as usize;
        for j in 0..steps {
            let t = j as f64 / steps as f64;
            let point_m = lerp(pair[0], pair[1], t);
            points.push((point_m, (walked_m + t * length_m) * scale, segment));
        }
        walked_m += length_m;
    }
    if let Some(&last) = polyline.last() {
        points.push((last, line.length_m, polyline.len().saturating_sub(2)));
    }
    // A sample counts only if the robot drives straight on to it from the one before: samples
    // a cell apart on a diagonal could otherwise step across a blocked corner.
    let drivable: Vec<bool> = (0..points.len())
        .map(|i| match i {
            0 => space.is_drivable(points[0].0),
            _ => space.sees(points[i - 1].0, points[i].0),
        })
        .collect();
    let mut open_to_to = vec![true; points.len()];
    for i in (0..points.len()).rev() {
        open_to_to[i] = drivable[i] && open_to_to.get(i + 1).copied().unwrap_or(true);
    }
    let mut open = true;
    points
        .into_iter()
        .enumerate()
        .map(|(i, (point_m, along_m, segment))| {
            open &= drivable[i];
            Sample {
                point_m,
                edge,
                along_m,
                segment,
                open_to_from: open,
                open_to_to: open_to_to[i],
            }
        })
        .collect()
}

pub(super) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

impl RouteGraph {
    /// A graph file's graph (node ids looked up; an edge to an unknown id is left out). The
    /// file does not say which edges are boundary edges: none is marked.
    pub fn of_graph_json(graph: &GraphJson, space: &NavSpace) -> Self {
        let index: BTreeMap<u32, u32> = (graph.nodes.iter().enumerate())
            .map(|(i, n)| (n.id, i as u32))
            .collect();
        let nodes_m = graph.nodes.iter().map(|n| [n.x, n.y]).collect();
        let edges = graph
            .edges
            .iter()
            .filter_map(|e| {
                Some(EdgeLine {
                    from: *index.get(&e.from)?,
                    to: *index.get(&e.to)?,
                    length_m: e.length_m,
                    polyline_m: e.polyline.clone(),
                    boundary: false,
                })
            })
            .collect();
        Self::new(nodes_m, edges, space)
    }

    /// Every edge's polyline (m), for a figure.
    pub fn edge_polylines(&self) -> Vec<Vec<[f64; 2]>> {
        self.edges
            .iter()
            .map(|e| e.line.polyline_m.clone())
            .collect()
    }
}
