//! Any bytes as a nav2 GeoJSON graph: an error naming the feature, or a graph file whose every
//! node and edge came from a feature, never a panic.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use thinmap::io::graph_geojson::read_graph_geojson;

fn dir() -> &'static tempfile::TempDir {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary folder"))
}

fuzz_target!(|data: &[u8]| {
    let path = dir().path().join("g.geojson");
    std::fs::write(&path, data).unwrap();
    if let Ok(graph) = read_graph_geojson(&path) {
        let _ = graph.cycle_rank();
        assert!(graph.nodes.len() + graph.edges.len() <= data.len());
    }
});
