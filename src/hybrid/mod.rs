//! The hybrid map (the paper's Section IV): a feature node for every confirmed corner landmark,
//! on the topological edge nearest to it, at the edge's point closest to the corner.
//!
//! Feature nodes are derived, never stored in the topology: [`attach_feature_nodes`] is a pure
//! function of a topological graph and the landmarks. When the global merge replaces a stretch of
//! graph, attaching again to the new graph places every landmark exactly once: none is lost with
//! the old edges, none is doubled. `graph.json` is one way to write a [`HybridMap`]
//! (`io::graph_json`), not where it is made.

use std::collections::BTreeMap;

use crate::features::Landmark;
use crate::geom::{polyline_length_m, round_m, RasterFrame};
use crate::topology::{Graph, NodeKind};

/// A topological graph with stable node ids and, once landmarks are attached, feature nodes
/// cutting its edges.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridMap {
    pub frame: RasterFrame,
    pub nodes: Vec<HybridNode>,
    pub edges: Vec<HybridEdge>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct HybridNode {
    pub id: u32,
    pub kind: HybridKind,
    pub position_m: [f64; 2],
    /// Clearance at the node (m); `None` where not measured (a feature node).
    pub clearance_m: Option<f64>,
}

/// What a node of the hybrid map stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HybridKind {
    /// A node of the topological graph.
    Topology(NodeKind),
    /// A point of an edge standing for a corner landmark.
    Feature(Landmark),
}

#[derive(Clone, Debug, PartialEq)]
pub struct HybridEdge {
    pub id: u32,
    pub from: u32,
    pub to: u32,
    pub length_m: f64,
    pub min_clearance_m: f64,
    pub mean_clearance_m: f64,
    /// From `from`'s position to `to`'s, world metres.
    pub polyline_m: Vec<[f64; 2]>,
}

impl HybridMap {
    /// `graph` with node `i` of `graph.nodes` numbered `node_ids[i]` (the mapper's stable ids,
    /// so that runs compare node by node; a node without one keeps its graph id), and no
    /// feature node yet. Lengths and polylines are taken at `graph.json`'s 0.1 mm
    /// ([`crate::geom::ROUNDING_M`]), so that the cuts are those a reader of the file would make
    /// and the bytes are the same on every machine.
    pub fn topology(graph: &Graph, node_ids: &[u32]) -> Self {
        let stable: BTreeMap<u32, u32> = (graph.nodes.iter())
            .zip(node_ids)
            .map(|(node, &id)| (node.id.0, id))
            .collect();
        let renumber = |id: u32| stable.get(&id).copied().unwrap_or(id);
        let point = |p: [f64; 2]| [round_m(p[0]), round_m(p[1])];
        Self {
            frame: graph.frame,
            nodes: (graph.nodes.iter())
                .map(|n| HybridNode {
                    id: renumber(n.id.0),
                    kind: HybridKind::Topology(n.kind),
                    position_m: point(n.position_m),
                    clearance_m: Some(n.clearance_m),
                })
                .collect(),
            edges: (graph.edges.iter())
                .map(|e| HybridEdge {
                    id: e.id.0,
                    from: renumber(e.from.0),
                    to: renumber(e.to.0),
                    length_m: round_m(e.length_m),
                    min_clearance_m: e.min_clearance_m,
                    mean_clearance_m: e.mean_clearance_m,
                    polyline_m: e.polyline_m.iter().copied().map(point).collect(),
                })
                .collect(),
        }
    }

    pub fn feature_node_count(&self) -> usize {
        (self.nodes.iter())
            .filter(|n| matches!(n.kind, HybridKind::Feature(_)))
            .count()
    }
}

/// Where a landmark attaches: an edge (index into `HybridMap::edges`), the polyline segment and
/// the point on it, and that point's distance along the polyline.
#[derive(Clone, Copy, Debug)]
struct Attachment {
    edge: usize,
    segment: usize,
    point_m: [f64; 2],
    along_m: f64,
}

/// `graph` (numbered by `node_ids`, see [`HybridMap::topology`]) with a feature node for each
/// of `landmarks`.
pub fn hybrid_map(graph: &Graph, node_ids: &[u32], landmarks: &[Landmark]) -> HybridMap {
    attach_feature_nodes(&HybridMap::topology(graph, node_ids), landmarks)
}

/// `base` (a topology-only map) with a feature node for each of `landmarks`, in their order.
///
/// Feature node ids follow the largest node id of `base`, new edge ids its largest edge id. An
/// edge with feature nodes is cut at them, in order along it: its first piece keeps its id, the
/// others are appended. Each piece gets its share of the edge's `length_m` by polyline length and
/// keeps the edge's clearances (none is known per point). Landmarks find no edge in a graph
/// without edges with a polyline, and are then left out.
pub fn attach_feature_nodes(base: &HybridMap, landmarks: &[Landmark]) -> HybridMap {
    let mut out = base.clone();
    let mut next_node = base.nodes.iter().map(|n| n.id + 1).max().unwrap_or(0);
    let mut next_edge = base.edges.iter().map(|e| e.id + 1).max().unwrap_or(0);

    // Every landmark's attachment, grouped by edge, in order along it (ties by landmark order).
    let mut on_edge: Vec<Vec<(Attachment, u32)>> = vec![Vec::new(); base.edges.len()];
    for landmark in landmarks {
        let Some(at) = nearest_attachment(base, landmark.point_m()) else {
            continue;
        };
        let id = next_node;
        next_node += 1;
        out.nodes.push(HybridNode {
            id,
            kind: HybridKind::Feature(*landmark),
            // At the precision of the rest; the cuts themselves use the exact point.
            position_m: [round_m(at.point_m[0]), round_m(at.point_m[1])],
            clearance_m: None,
        });
        if let Some(list) = on_edge.get_mut(at.edge) {
            list.push((at, id));
        }
    }

    let mut appended = Vec::new();
    for (k, cuts) in on_edge.iter_mut().enumerate() {
        if cuts.is_empty() {
            continue;
        }
        cuts.sort_by(|a, b| {
            (a.0.segment.cmp(&b.0.segment)).then(a.0.along_m.total_cmp(&b.0.along_m))
        });
        let Some(edge) = base.edges.get(k) else {
            continue;
        };
        let pieces = split_edge(edge, cuts);
        let mut pieces = pieces.into_iter();
        if let (Some(first), Some(slot)) = (pieces.next(), out.edges.get_mut(k)) {
            *slot = first;
        }
        for mut piece in pieces {
            piece.id = next_edge;
            next_edge += 1;
            appended.push(piece);
        }
    }
    out.edges.extend(appended);
    out
}

/// The pieces of `edge` between its ends and the feature nodes `cuts` (sorted along it).
fn split_edge(edge: &HybridEdge, cuts: &[(Attachment, u32)]) -> Vec<HybridEdge> {
    let total_m = polyline_length_m(&edge.polyline_m);
    let mut pieces = Vec::with_capacity(cuts.len() + 1);
    let mut from = edge.from;
    // The piece being built, and the first polyline vertex not yet in a piece.
    let mut polyline: Vec<[f64; 2]> = edge.polyline_m.first().copied().into_iter().collect();
    let mut next_vertex = 1;
    for (at, node) in cuts {
        // Segment k runs from vertex k to k + 1: vertices up to k come before the cut.
        if let Some(vertices) = edge.polyline_m.get(next_vertex..=at.segment) {
            polyline.extend_from_slice(vertices);
        }
        next_vertex = next_vertex.max(at.segment + 1);
        polyline.push(at.point_m);
        let done = std::mem::replace(&mut polyline, vec![at.point_m]);
        pieces.push(piece_of(edge, from, *node, done, total_m));
        from = *node;
    }
    polyline.extend(edge.polyline_m.iter().skip(next_vertex));
    pieces.push(piece_of(edge, from, edge.to, polyline, total_m));
    pieces
}

fn piece_of(
    edge: &HybridEdge,
    from: u32,
    to: u32,
    polyline_m: Vec<[f64; 2]>,
    total_m: f64,
) -> HybridEdge {
    let share = if total_m > 0.0 {
        polyline_length_m(&polyline_m) / total_m
    } else {
        0.0
    };
    HybridEdge {
        id: edge.id,
        from,
        to,
        length_m: edge.length_m * share,
        polyline_m,
        ..*edge
    }
}

/// The point of any edge's polyline closest to `p` (ties to the lower edge, then segment).
fn nearest_attachment(graph: &HybridMap, p: [f64; 2]) -> Option<Attachment> {
    let mut best: Option<(f64, Attachment)> = None;
    for (edge, e) in graph.edges.iter().enumerate() {
        let mut along_m = 0.0;
        for (segment, w) in e.polyline_m.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            let t = if len2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = [a[0] + t * d[0], a[1] + t * d[1]];
            let dist = (p[0] - q[0]).hypot(p[1] - q[1]);
            if best.as_ref().is_none_or(|(bd, _)| dist < *bd) {
                best = Some((
                    dist,
                    Attachment {
                        edge,
                        segment,
                        point_m: q,
                        along_m: along_m + t * len2.sqrt(),
                    },
                ));
            }
            along_m += len2.sqrt();
        }
    }
    best.map(|(_, at)| at)
}
