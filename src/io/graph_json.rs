//! `graph.json`: a topological graph in world metres, the format `thinmap graph` and
//! `thinmap run` write.
//!
//! ```json
//! {"resolution_m": 0.05, "origin": [x, y],
//!  "nodes": [{"id", "kind", "x", "y", "clearance_m"}],
//!  "edges": [{"id", "from", "to", "length_m", "min_clearance_m", "mean_clearance_m",
//!             "polyline": [[x, y], ...]}]}
//! ```
//! `kind` is `"end"`, `"junction"`, `"isolated"` or `"ring"` (the node on a junction-free loop);
//! see [`NodeKind`]. Nodes and edges in id order, one to a line; every length and coordinate rounded to 0.1 mm
//! ([`crate::geom::ROUNDING_M`]) so the bytes are the same on every machine. A clearance is `null` where it is
//! infinite (a map with no obstacle).
//!
//! A hybrid map (see [`crate::hybrid`]) adds feature nodes, optional for readers:
//! `{"id", "kind": "feature", "x", "y", "clearance_m": null, "corner": {"x", "y", "alpha",
//! "kind", "observations"}}`, placed on a topological edge; `x`, `y` is the node on the edge and
//! `corner` the landmark it stands for, `alpha` in degrees, `kind` `"concave"` or `"convex"`. The
//! edge it splits is replaced by its pieces, each an edge to or from the feature node with its part
//! of the original polyline. A feature node's clearance is not measured (`null`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::features::CornerKind;
use crate::geom::round_m;
use crate::hybrid::{HybridKind, HybridMap};
use crate::topology::{component_count, Graph, NodeId, NodeKind};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraphJson {
    pub resolution_m: f64,
    /// World position of the raster's lower-left corner (m).
    pub origin: [f64; 2],
    pub nodes: Vec<NodeJson>,
    pub edges: Vec<EdgeJson>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NodeJson {
    pub id: u32,
    pub kind: NodeJsonKind,
    pub x: f64,
    pub y: f64,
    pub clearance_m: Option<f64>,
    /// The corner a feature node stands for; absent on topology nodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner: Option<CornerJson>,
}

/// A node's kind in the file: a topology node's [`NodeKind`], or a feature node. Kept apart from
/// [`NodeKind`] so the topology never has to handle feature nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeJsonKind {
    End,
    Junction,
    Isolated,
    Ring,
    /// A node of the hybrid map standing for a corner landmark.
    Feature,
    /// A room of the room graph (`mapping.rooms`), at its centroid.
    Room,
    /// A door of the room graph, at its middle, joined to the rooms on its two sides.
    Door,
}

impl From<NodeKind> for NodeJsonKind {
    fn from(kind: NodeKind) -> Self {
        match kind {
            NodeKind::End => Self::End,
            NodeKind::Junction => Self::Junction,
            NodeKind::Isolated => Self::Isolated,
            NodeKind::Ring => Self::Ring,
        }
    }
}

impl PartialEq<NodeKind> for NodeJsonKind {
    fn eq(&self, other: &NodeKind) -> bool {
        *self == Self::from(*other)
    }
}

/// A corner landmark as a feature node holds it: world metres, `alpha` in degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CornerJson {
    pub x: f64,
    pub y: f64,
    pub alpha: f64,
    pub kind: CornerKind,
    pub observations: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdgeJson {
    pub id: u32,
    pub from: u32,
    pub to: u32,
    pub length_m: f64,
    pub min_clearance_m: Option<f64>,
    pub mean_clearance_m: Option<f64>,
    pub polyline: Vec<[f64; 2]>,
}

#[derive(Debug, thiserror::Error)]
pub enum GraphJsonError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}:{column}: not a graph file: {source}", path.display())]
    Parse {
        path: PathBuf,
        line: usize,
        column: usize,
        source: serde_json::Error,
    },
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

fn finite_m(value: f64) -> Option<f64> {
    value.is_finite().then(|| round_m(value))
}

impl GraphJson {
    pub fn from_graph(graph: &Graph) -> Self {
        Self::from_hybrid(&HybridMap::topology(graph, &[]))
    }

    /// The file form of a hybrid map: every length and coordinate rounded to 0.1 mm, infinite
    /// clearances `null`, a feature node's corner in degrees.
    pub fn from_hybrid(map: &HybridMap) -> Self {
        let point = |p: [f64; 2]| [round_m(p[0]), round_m(p[1])];
        let node = |n: &crate::hybrid::HybridNode| {
            let (kind, corner) = match n.kind {
                HybridKind::Topology(kind) => (kind.into(), None),
                HybridKind::Feature(landmark) => (
                    NodeJsonKind::Feature,
                    Some(CornerJson {
                        x: round_m(landmark.x_m),
                        y: round_m(landmark.y_m),
                        alpha: round_deg(landmark.alpha_rad.to_degrees()),
                        kind: landmark.kind,
                        observations: landmark.observations,
                    }),
                ),
            };
            NodeJson {
                id: n.id,
                kind,
                x: round_m(n.position_m[0]),
                y: round_m(n.position_m[1]),
                clearance_m: n.clearance_m.and_then(finite_m),
                corner,
            }
        };
        Self {
            resolution_m: map.frame.resolution_m,
            origin: map.frame.origin_m,
            nodes: map.nodes.iter().map(node).collect(),
            edges: (map.edges.iter())
                .map(|e| EdgeJson {
                    id: e.id,
                    from: e.from,
                    to: e.to,
                    length_m: round_m(e.length_m),
                    min_clearance_m: finite_m(e.min_clearance_m),
                    mean_clearance_m: finite_m(e.mean_clearance_m),
                    polyline: e.polyline_m.iter().copied().map(point).collect(),
                })
                .collect(),
        }
    }

    pub fn feature_node_count(&self) -> usize {
        self.nodes
            .iter()
            .filter(|n| n.kind == NodeJsonKind::Feature)
            .count()
    }

    /// The file's text: a header line, then one node or edge a line.
    pub fn to_json_string(&self) -> String {
        let list = |items: Vec<String>| {
            if items.is_empty() {
                "[]".to_owned()
            } else {
                format!("[\n    {}\n  ]", items.join(",\n    "))
            }
        };
        format!(
            "{{\n  \"resolution_m\": {},\n  \"origin\": {},\n  \"nodes\": {},\n  \"edges\": {}\n}}\n",
            compact(&self.resolution_m),
            compact(&self.origin),
            list(self.nodes.iter().map(compact).collect()),
            list(self.edges.iter().map(compact).collect()),
        )
    }

    /// Connected components, counting an isolated node as one. Ids need not be dense (stable
    /// ids, feature nodes): they are looked up, and an edge to an unknown id is ignored.
    pub fn component_count(&self) -> usize {
        let index: BTreeMap<u32, u32> = (self.nodes.iter().enumerate())
            .map(|(i, n)| (n.id, i as u32))
            .collect();
        let ends = self.edges.iter().filter_map(|e| {
            let (from, to) = (index.get(&e.from)?, index.get(&e.to)?);
            Some((NodeId(*from), NodeId(*to)))
        });
        component_count(self.nodes.len(), ends)
    }

    /// E − V + C.
    pub fn cycle_rank(&self) -> usize {
        (self.edges.len() + self.component_count()).saturating_sub(self.nodes.len())
    }
}

/// Compact JSON of one value; serializing these plain structs (no maps, no non-string keys)
/// cannot fail.
fn compact<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_default()
}

/// Reads a graph file.
pub fn read_graph_json(path: &Path) -> Result<GraphJson, GraphJsonError> {
    let text = std::fs::read_to_string(path).map_err(|source| GraphJsonError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_graph_json(&text, path)
}

/// Parses a graph file's text; `path` only names it in errors.
pub fn parse_graph_json(text: &str, path: &Path) -> Result<GraphJson, GraphJsonError> {
    serde_json::from_str(text).map_err(|source| GraphJsonError::Parse {
        path: path.to_owned(),
        line: source.line(),
        column: source.column(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_clearances_are_null() {
        assert_eq!(finite_m(f64::INFINITY), None);
        assert_eq!(finite_m(0.123_456), Some(0.1235));
    }

    #[test]
    fn round_trips_and_names_bad_files() {
        let graph = GraphJson {
            resolution_m: 0.05,
            origin: [-10.0, -10.0],
            nodes: vec![NodeJson {
                id: 0,
                kind: NodeKind::Isolated.into(),
                x: 1.0,
                y: 2.0,
                clearance_m: None,
                corner: None,
            }],
            edges: vec![],
        };
        let text = graph.to_json_string();
        assert!(text.contains(r#"{"id":0,"kind":"isolated","x":1.0,"y":2.0,"clearance_m":null}"#));
        assert_eq!(parse_graph_json(&text, Path::new("g.json")).unwrap(), graph);
        let err = parse_graph_json("{\"nodes\": 3}", Path::new("g.json")).unwrap_err();
        assert!(err.to_string().starts_with("g.json:1:"), "{err}");
    }
}
