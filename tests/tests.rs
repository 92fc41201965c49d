//! One integration test binary, a module per capability (as ripgrep does): one link, one run.

mod architecture;
mod bad_input;
mod carmen;
mod features;
mod gen;
mod grid;
mod localization;
mod loops;
mod mapping;
mod navigation;
mod relations;
mod render;
mod replay;
mod rooms;
mod rosbag;
mod run;
mod score;
mod sim;
mod study;
mod suite;
mod sweep;
mod thinning;
mod topology;
mod truth;

use std::path::{Path, PathBuf};

/// A file or folder of the shared data and goldens kept beside the repository, `../shared`
/// (`THINMAP_SHARED_DIR` names another `shared` folder: a git worktree may not sit beside it).
/// Missing, it fails the test at once with its path, rather than deep inside a parser.
pub fn shared_path(relative: &str) -> PathBuf {
    let (root, shown) = match std::env::var_os("THINMAP_SHARED_DIR") {
        Some(dir) => (PathBuf::from(&dir), PathBuf::from(dir).join(relative)),
        None => (
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
            Path::new("../shared").join(relative),
        ),
    };
    let path = root.join(relative);
    if !path.exists() {
        panic!(
            "missing {}: tests need the shared data beside the repo",
            shown.display()
        );
    }
    path
}

/// A world from RON text, for tests that build their own.
pub fn world_of(ron: &str) -> thinmap::world::World {
    let path = Path::new("test world");
    let spec: thinmap::world::WorldSpec = thinmap::ron_file::RonFile::from_text(path, ron)
        .parse(&ron::Options::default())
        .expect("the test world parses");
    thinmap::world::World::from_spec(&spec, path).expect("the test world is valid")
}

/// Checks a graph file against the published schema (docs/graph.schema.json) with `boon`, a
/// validator that is not ours; the error names what the file breaks.
pub fn check_graph_schema(graph: &serde_json::Value) -> Result<(), String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/graph.schema.json");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut compiler = boon::Compiler::new();
    let mut schemas = boon::Schemas::new();
    let location = "file:///graph.schema.json";
    compiler.add_resource(location, schema).unwrap();
    let index = compiler.compile(location, &mut schemas).unwrap();
    schemas.validate(graph, index).map_err(|e| format!("{e:#}"))
}

#[test]
fn the_graph_schema_refuses_what_graph_json_never_holds() {
    let good = serde_json::json!({
        "resolution_m": 0.1, "origin": [0.0, 0.0],
        "nodes": [{"id": 0, "kind": "end", "x": 1.0, "y": 1.0, "clearance_m": 0.5},
                  {"id": 3, "kind": "junction", "x": 2.0, "y": 1.0, "clearance_m": null}],
        "edges": [{"id": 0, "from": 0, "to": 3, "length_m": 1.0, "min_clearance_m": 0.5,
                   "mean_clearance_m": 0.6, "polyline": [[1.0, 1.0], [2.0, 1.0]]}]
    });
    check_graph_schema(&good).unwrap();
    let broken = |pointer: &str, value: serde_json::Value| {
        let mut graph = good.clone();
        *graph.pointer_mut(pointer).unwrap() = value;
        check_graph_schema(&graph).is_err()
    };
    assert!(broken("/nodes/0/kind", "hub".into()), "an unknown kind");
    assert!(broken("/nodes/0/id", (-1).into()), "a negative id");
    assert!(
        broken("/edges/0/length_m", "long".into()),
        "a length that is no number"
    );
    assert!(
        broken("/edges/0/polyline/0", serde_json::json!([1.0])),
        "a point of one number"
    );
    assert!(broken("/resolution_m", 0.into()), "a cell of no size");
}

#[test]
#[should_panic(expected = "no-such-log.gz: tests need the shared data beside the repo")]
fn a_missing_shared_file_fails_at_once_naming_it() {
    shared_path("data/no-such-log.gz");
}
