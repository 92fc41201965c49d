//! `graph.geojson`: a graph as the ROS 2 nav2 Route Server loads it (its
//! `GeoJsonGraphFileLoader`, checked against `nav2_route/graphs/sample_graph.geojson`): a
//! FeatureCollection of `Point` nodes (`properties.id`, `frame`) and `LineString` edges, one per
//! direction (`properties.id`, `startid`, `endid`, `cost`), every id unique across both. What
//! is ours (kinds, clearance, graph.json's ids) sits under `properties.metadata`, which the
//! loader keeps as it finds it. Coordinates are the map frame's metres, as in graph.json and
//! map.yaml.

use serde_json::{json, Map, Value};

use super::graph_json::{GraphJson, NodeJsonKind};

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
