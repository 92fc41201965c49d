//! `graph.geojson`: a graph as the ROS 2 nav2 Route Server loads it (its
//! `GeoJsonGraphFileLoader`, checked against `nav2_route/graphs/sample_graph.geojson`): a
//! FeatureCollection of `Point` nodes (`properties.id`, `frame`) and `LineString` edges, one per
//! direction (`properties.id`, `startid`, `endid`, `cost`), every id unique across both. What
//! is ours (kinds, clearance, graph.json's ids) sits under `properties.metadata`, which the
//! loader keeps as it finds it. Coordinates are the map frame's metres, as in graph.json and
//! map.yaml.

use serde_json::{json, Map, Value};

use super::graph_json::{EdgeJson, GraphJson, NodeJson, NodeJsonKind};

/// The frame nav2 expects the coordinates in.
pub const FRAME: &str = "map";

/// The file's text. Edges get ids above every node id: forward `base + 2k`, backward
/// `base + 2k + 1` for the file's k-th edge.
pub fn graph_geojson(graph: &GraphJson) -> String {
    let base = graph.nodes.iter().map(|n| n.id + 1).max().unwrap_or(0);
    let mut features: Vec<Value> = graph
        .nodes
        .iter()
        .map(|node| {
            let mut metadata = Map::new();
            metadata.insert("kind".into(), json!(kind_name(node.kind)));
            if let Some(clearance_m) = node.clearance_m {
                metadata.insert("clearance_m".into(), json!(clearance_m));
            }
            json!({
                "type": "Feature",
                "properties": { "id": node.id, "frame": FRAME, "metadata": metadata },
                "geometry": { "type": "Point", "coordinates": [node.x, node.y] },
            })
        })
        .collect();
    for (k, edge) in graph.edges.iter().enumerate() {
        let mut metadata = Map::new();
        metadata.insert("kind".into(), json!("skeleton"));
        metadata.insert("graph_json_id".into(), json!(edge.id));
        // JSON has no infinity: an edge far from every obstacle leaves its clearance out.
        if let Some(min) = edge.min_clearance_m {
            metadata.insert("min_clearance_m".into(), json!(min));
        }
        if let Some(mean) = edge.mean_clearance_m {
            metadata.insert("mean_clearance_m".into(), json!(mean));
        }
        let forward = edge.polyline.clone();
        let backward: Vec<[f64; 2]> = edge.polyline.iter().rev().copied().collect();
        let directions = [
            (edge.from, edge.to, forward),
            (edge.to, edge.from, backward),
        ];
        for (d, (start, end, line)) in directions.into_iter().enumerate() {
            features.push(json!({
                "type": "Feature",
                "properties": {
                    "id": base + 2 * k as u32 + d as u32,
                    "startid": start,
                    "endid": end,
                    "cost": edge.length_m,
                    "overridable": false,
                    "metadata": metadata,
                },
                "geometry": { "type": "LineString", "coordinates": line },
            }));
        }
    }
    let collection = json!({
        "type": "FeatureCollection",
        "name": "graph",
        "crs": { "type": "name", "properties": { "name": "urn:ogc:def:crs:EPSG::3857" } },
        "features": features,
    });
    let mut text = serde_json::to_string_pretty(&collection).unwrap_or_default();
    text.push('\n');
    text
}

fn kind_name(kind: NodeJsonKind) -> &'static str {
    match kind {
        NodeJsonKind::End => "end",
        NodeJsonKind::Junction => "junction",
        NodeJsonKind::Isolated => "isolated",
        NodeJsonKind::Ring => "ring",
        NodeJsonKind::Feature => "feature",
        NodeJsonKind::Room => "room",
        NodeJsonKind::Door => "door",
    }
}

/// Why a GeoJSON graph cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum GeoJsonGraphError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}:{column}: not JSON: {source}", path.display())]
    Json {
        path: std::path::PathBuf,
        line: usize,
        column: usize,
        source: serde_json::Error,
    },
    #[error("{}: features[{index}].{field}: {expected}", path.display())]
    Field {
        path: std::path::PathBuf,
        index: usize,
        field: &'static str,
        expected: &'static str,
    },
}

/// Reads a nav2 Route Server graph (ours or anyone's) as a graph file: a Point feature a node,
/// a LineString (or MultiLineString) feature an edge, one direction of each pair kept. A node's
/// kind is `metadata.kind` where it has one; else it is counted from its degree, and a node of
/// degree 2 is a point on an edge (as a feature node is).
pub fn read_graph_geojson(path: &std::path::Path) -> Result<GraphJson, GeoJsonGraphError> {
    let text = std::fs::read_to_string(path).map_err(|source| GeoJsonGraphError::Io {
        path: path.to_owned(),
        source,
    })?;
    let value: Value = serde_json::from_str(&text).map_err(|source| GeoJsonGraphError::Json {
        path: path.to_owned(),
        line: source.line(),
        column: source.column(),
        source,
    })?;
    let bad =
        |index: usize, field: &'static str, expected: &'static str| GeoJsonGraphError::Field {
            path: path.to_owned(),
            index,
            field,
            expected,
        };
    let features = value["features"]
        .as_array()
        .ok_or_else(|| bad(0, "features", "a list of features"))?;
    let mut read = Features::default();
    for (index, feature) in features.iter().enumerate() {
        read.add(feature, |field, expected| bad(index, field, expected))?;
    }
    read.kinds_from_degrees();
    Ok(GraphJson {
        resolution_m: 0.0,
        origin: [0.0, 0.0],
        nodes: read.nodes,
        edges: read.edges,
    })
}

/// A GeoJSON graph's features as they are read.
#[derive(Default)]
struct Features {
    nodes: Vec<NodeJson>,
    /// Nodes whose kind the file does not give.
    untyped: Vec<usize>,
    edges: Vec<EdgeJson>,
    /// The edges kept: a direction of each pair (by graph.json's id where the file has it).
    pairs: std::collections::BTreeSet<(u32, u32, u64)>,
}

impl Features {
    fn add(
        &mut self,
        feature: &Value,
        bad: impl Fn(&'static str, &'static str) -> GeoJsonGraphError,
    ) -> Result<(), GeoJsonGraphError> {
        let properties = &feature["properties"];
        let id = |key: &str, field: &'static str| {
            (properties[key].as_u64())
                .and_then(|v| u32::try_from(v).ok())
                .ok_or_else(|| bad(field, "an unsigned 32-bit integer"))
        };
        let metadata = &properties["metadata"];
        let geometry = &feature["geometry"];
        let point =
            |v: &Value| -> Option<[f64; 2]> { Some([v.get(0)?.as_f64()?, v.get(1)?.as_f64()?]) };
        match geometry["type"].as_str() {
            Some("Point") => {
                let [x, y] = point(&geometry["coordinates"])
                    .ok_or_else(|| bad("geometry.coordinates", "[x, y]"))?;
                let kind = node_kind(metadata["kind"].as_str());
                if kind.is_none() {
                    self.untyped.push(self.nodes.len());
                }
                self.nodes.push(NodeJson {
                    id: id("id", "properties.id")?,
                    kind: kind.unwrap_or(NodeJsonKind::Isolated),
                    x,
                    y,
                    clearance_m: metadata["clearance_m"].as_f64(),
                    corner: None,
                });
            }
            Some(kind @ ("LineString" | "MultiLineString")) => {
                let (start, end) = (
                    id("startid", "properties.startid")?,
                    id("endid", "properties.endid")?,
                );
                let key = metadata["graph_json_id"]
                    .as_u64()
                    .map_or((start.min(end), start.max(end), u64::MAX), |g| (0, 0, g));
                if !self.pairs.insert(key) {
                    return Ok(());
                }
                let lines = match kind {
                    "LineString" => vec![geometry["coordinates"].clone()],
                    _ => (geometry["coordinates"].as_array().cloned()).unwrap_or_default(),
                };
                let polyline: Vec<[f64; 2]> = (lines.iter())
                    .flat_map(|l| l.as_array().cloned().unwrap_or_default())
                    .filter_map(|p| point(&p))
                    .collect();
                let cost = properties["cost"]
                    .as_f64()
                    .ok_or_else(|| bad("properties.cost", "a number of metres"))?;
                self.edges.push(EdgeJson {
                    id: self.edges.len() as u32,
                    from: start,
                    to: end,
                    length_m: cost,
                    min_clearance_m: metadata["min_clearance_m"].as_f64(),
                    mean_clearance_m: metadata["mean_clearance_m"].as_f64(),
                    polyline,
                });
            }
            _ => return Err(bad("geometry.type", "Point, LineString or MultiLineString")),
        }
        Ok(())
    }

    /// The kinds the file does not give, from the degrees.
    fn kinds_from_degrees(&mut self) {
        let mut degree = std::collections::BTreeMap::new();
        for e in &self.edges {
            *degree.entry(e.from).or_insert(0usize) += 1;
            *degree.entry(e.to).or_insert(0usize) += 1;
        }
        for &i in &self.untyped {
            let node = &mut self.nodes[i];
            node.kind = match degree.get(&node.id).copied().unwrap_or(0) {
                0 => NodeJsonKind::Isolated,
                1 => NodeJsonKind::End,
                2 => NodeJsonKind::Feature,
                _ => NodeJsonKind::Junction,
            };
        }
    }
}

fn node_kind(name: Option<&str>) -> Option<NodeJsonKind> {
    Some(match name? {
        "end" => NodeJsonKind::End,
        "junction" => NodeJsonKind::Junction,
        "isolated" => NodeJsonKind::Isolated,
        "ring" => NodeJsonKind::Ring,
        "feature" => NodeJsonKind::Feature,
        "room" => NodeJsonKind::Room,
        "door" => NodeJsonKind::Door,
        _ => return None,
    })
}
