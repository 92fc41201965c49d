//! Any text as a graph.json: a graph or an error naming the file, never a panic; a graph read
//! writes back to JSON that reads again.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::io::graph_json::parse_graph_json;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.json");
    match parse_graph_json(text, path) {
        Ok(graph) => {
            let again = serde_json::to_string(&graph).expect("a graph writes as JSON");
            parse_graph_json(&again, path).expect("a graph written reads again");
        }
        Err(e) => assert!(e.to_string().contains("fuzz.json"), "{e}"),
    }
});
