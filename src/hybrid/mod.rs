//! The hybrid map (the paper's Section IV): a feature node for every confirmed corner landmark,
//! on the topological edge nearest to it, at the edge's point closest to the corner.
//!
//! Feature nodes are derived, never stored in the topology: [`attach_feature_nodes`] is a pure
//! function of a topological graph and the landmarks. When the global merge replaces a stretch of
//! graph, attaching again to the new graph places every landmark exactly once: none is lost with
//! the old edges, none is doubled.

use crate::features::Landmark;
use crate::io::graph_json::{round_m, CornerJson, EdgeJson, GraphJson, NodeJson, NodeJsonKind};

/// Where a landmark attaches: an edge (index into `GraphJson::edges`), the polyline segment and
/// the point on it, and that point's distance along the polyline.
#[derive(Clone, Copy, Debug)]
struct Attachment {
    edge: usize,
    segment: usize,
    point_m: [f64; 2],
    along_m: f64,
}

/// `base` (a topology-only graph) with a feature node for each of `landmarks`, in their order.
///
/// Feature node ids follow the largest node id of `base`, new edge ids its largest edge id. An
/// edge with feature nodes is cut at them, in order along it: its first piece keeps its id, the
/// others are appended. Each piece gets its share of the edge's `length_m` by polyline length and
/// keeps the edge's clearances (the file has none per point). Landmarks find no edge in a graph
/// without edges with a polyline, and are then left out.
pub fn attach_feature_nodes(base: &GraphJson, landmarks: &[Landmark]) -> GraphJson {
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
        out.nodes.push(NodeJson {
            id,
            kind: NodeJsonKind::Feature,
            x: round_m(at.point_m[0]),
            y: round_m(at.point_m[1]),
            clearance_m: None,
            corner: Some(CornerJson {
                x: round_m(landmark.x_m),
                y: round_m(landmark.y_m),
                alpha: round_deg(landmark.alpha_rad.to_degrees()),
                kind: landmark.kind,
                observations: landmark.observations,
            }),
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
fn split_edge(edge: &EdgeJson, cuts: &[(Attachment, u32)]) -> Vec<EdgeJson> {
    let total_m = polyline_length_m(&edge.polyline);
    let mut pieces = Vec::with_capacity(cuts.len() + 1);
    let mut from = edge.from;
    // The piece being built, and the first polyline vertex not yet in a piece.
    let mut polyline: Vec<[f64; 2]> = edge.polyline.first().copied().into_iter().collect();
    let mut next_vertex = 1;
    for (at, node) in cuts {
        // Segment k runs from vertex k to k + 1: vertices up to k come before the cut.
        if let Some(vertices) = edge.polyline.get(next_vertex..=at.segment) {
            polyline.extend_from_slice(vertices);
        }
        next_vertex = next_vertex.max(at.segment + 1);
        polyline.push(at.point_m);
        let done = std::mem::replace(&mut polyline, vec![at.point_m]);
        pieces.push(piece_of(edge, from, *node, done, total_m));
        from = *node;
    }
    polyline.extend(edge.polyline.iter().skip(next_vertex));
    pieces.push(piece_of(edge, from, edge.to, polyline, total_m));
    pieces
}

fn piece_of(
    edge: &EdgeJson,
    from: u32,
    to: u32,
    polyline: Vec<[f64; 2]>,
    total_m: f64,
) -> EdgeJson {
    let share = if total_m > 0.0 {
        polyline_length_m(&polyline) / total_m
    } else {
        0.0
    };
    EdgeJson {
        id: edge.id,
        from,
        to,
        length_m: round_m(edge.length_m * share),
        min_clearance_m: edge.min_clearance_m,
        mean_clearance_m: edge.mean_clearance_m,
        polyline: polyline
            .into_iter()
            .map(|p| [round_m(p[0]), round_m(p[1])])
            .collect(),
    }
}

/// The point of any edge's polyline closest to `p` (ties to the lower edge, then segment).
fn nearest_attachment(graph: &GraphJson, p: [f64; 2]) -> Option<Attachment> {
    let mut best: Option<(f64, Attachment)> = None;
    for (edge, e) in graph.edges.iter().enumerate() {
        let mut along_m = 0.0;
        for (segment, w) in e.polyline.windows(2).enumerate() {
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

fn polyline_length_m(polyline: &[[f64; 2]]) -> f64 {
    polyline
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// Degrees to 0.01°, the angular counterpart of the file's 0.1 mm.
fn round_deg(value: f64) -> f64 {
    let rounded = (value * 100.0).round() / 100.0;
    let rounded: f64 = format!("{rounded:.2}").parse().unwrap_or(rounded);
    if rounded == 0.0 {
        0.0
    } else {
        rounded
    }
}
