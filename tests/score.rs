//! `thinmap score`: a graph made elsewhere scored against a scenario's truth with a run's own
//! metrics; our own graph must score as its run reported, and a wrong graph must move every one.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{json, Value};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn thinmap(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn score(graph: &Path, out: &Path) -> Value {
    let scenario = repo("scenarios/office.ron");
    thinmap(&[
        "score",
        graph.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    read(&out.join("report.json"))
}

/// Whether edge `i`'s ends stay joined by the other edges: it lies on a cycle.
fn joined_without(edges: &[Value], i: usize) -> bool {
    let end = |e: &Value, k: &str| e[k].as_u64().unwrap();
    let (from, to) = (end(&edges[i], "from"), end(&edges[i], "to"));
    let mut reached = std::collections::BTreeSet::from([from]);
    let mut stack = vec![from];
    while let Some(n) = stack.pop() {
        for (_, e) in edges.iter().enumerate().filter(|&(j, _)| j != i) {
            let (a, b) = (end(e, "from"), end(e, "to"));
            for (x, y) in [(a, b), (b, a)] {
                if x == n && reached.insert(y) {
                    stack.push(y);
                }
            }
        }
    }
    reached.contains(&to)
}

#[test]
fn our_graph_scores_as_its_run_reported_and_a_wrong_one_moves_every_metric() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    thinmap(&[
        "run",
        repo("scenarios/office.ron").to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
        "--no-mcap",
    ]);
    let report = read(&run.join("report.json"));
    for file in ["graph.json", "graph.geojson"] {
        let scored = score(&run.join(file), &dir.path().join(format!("score_{file}")));
        assert_eq!(scored["claims"], report["claims"]["thinning"], "{file}");
        assert_eq!(
            scored["graph_measures"], report["graph_measures"]["thinning"],
            "{file}"
        );
        assert_eq!(scored["frontier_measured"], true, "map.yaml beside it");
    }

    // Wrong: every point 1 m east; a cycle's edge gone; a junction grown in an edge's middle
    // with two branches into the wall beside it.
    let mut graph = read(&run.join("graph.json"));
    let shift = |v: &mut Value| *v = json!(v.as_f64().unwrap() + 1.0);
    for node in graph["nodes"].as_array_mut().unwrap() {
        shift(&mut node["x"]);
    }
    for edge in graph["edges"].as_array_mut().unwrap() {
        for p in edge["polyline"].as_array_mut().unwrap() {
            shift(&mut p[0]);
        }
    }
    let ids: Vec<u64> = graph["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_u64().unwrap())
        .collect();
    let next = ids.iter().max().unwrap() + 1;
    let edges = graph["edges"].as_array_mut().unwrap();
    let on_a_cycle = (0..edges.len())
        .find(|&i| joined_without(edges, i))
        .expect("the office's graph has a cycle");
    edges.remove(on_a_cycle);
    let cut = edges.remove(0);
    let (a, b) = (cut["from"].as_u64().unwrap(), cut["to"].as_u64().unwrap());
    let middle = cut["polyline"][cut["polyline"].as_array().unwrap().len() / 2].clone();
    let (x, y) = (middle[0].as_f64().unwrap(), middle[1].as_f64().unwrap());
    let edge = |id: u64, from: u64, to: u64, to_xy: [f64; 2], clearance: f64| {
        json!({"id": id, "from": from, "to": to, "length_m": 0.5, "min_clearance_m": clearance,
               "mean_clearance_m": clearance, "polyline": [[x, y], to_xy]})
    };
    let nodes = graph["nodes"].as_array_mut().unwrap();
    let at = |id: u64| {
        nodes
            .iter()
            .find(|n| n["id"] == id)
            .map(|n| [n["x"].as_f64().unwrap(), n["y"].as_f64().unwrap()])
            .unwrap()
    };
    let (pa, pb) = (at(a), at(b));
    nodes.push(json!({"id": next, "kind": "junction", "x": x, "y": y, "clearance_m": 0.5}));
    nodes.push(json!({"id": next + 1, "kind": "end", "x": x + 0.4, "y": y, "clearance_m": 0.05}));
    nodes.push(json!({"id": next + 2, "kind": "end", "x": x - 0.4, "y": y, "clearance_m": 0.05}));
    let edges = graph["edges"].as_array_mut().unwrap();
    edges.push(edge(9000, next, a, pa, 0.3));
    edges.push(edge(9001, next, b, pb, 0.3));
    edges.push(edge(9002, next, next + 1, [x + 0.4, y], 0.05));
    edges.push(edge(9003, next, next + 2, [x - 0.4, y], 0.05));
    let wrong_path = dir.path().join("wrong").join("graph.json");
    std::fs::create_dir_all(wrong_path.parent().unwrap()).unwrap();
    std::fs::write(&wrong_path, serde_json::to_string(&graph).unwrap()).unwrap();
    let wrong = score(&wrong_path, &dir.path().join("score_wrong"));
    let (good, bad) = (&report["claims"]["thinning"], &wrong["claims"]);
    let n = |v: &Value, k: &str| v[k].as_u64().unwrap();
    assert_eq!(n(bad, "boundary_edges"), n(good, "boundary_edges") + 2);
    assert_eq!(n(bad, "weak_meet_points"), n(good, "weak_meet_points") + 1);
    // One junction grown, and the loop's node, left with one branch, no longer one.
    assert_ne!(n(bad, "junctions"), n(good, "junctions"));
    assert_eq!(n(bad, "cycles"), n(good, "cycles") - 1);
    let versus = |r: &Value, k: &str| r["graph_measures"]["versus_gvg"][k].as_f64().unwrap();
    let run_versus = |k: &str| {
        report["graph_measures"]["thinning"]["versus_gvg"][k]
            .as_f64()
            .unwrap()
    };
    assert!(versus(&wrong, "junction_precision") < run_versus("junction_precision"));
    // The symmetric distance is the GVG's farthest point from the graph, up or down with a
    // shift: it must move.
    assert!((versus(&wrong, "hausdorff_m") - run_versus("hausdorff_m")).abs() > 0.05);
    let least = |r: &Value| r["min_clearance_m"].as_f64().unwrap();
    assert!(least(&wrong["graph_measures"]) < least(&report["graph_measures"]["thinning"]));
    assert_eq!(wrong["frontier_measured"], false, "no map.yaml beside it");
}
