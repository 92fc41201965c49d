//! `thinmap graph` end to end: the binary on a map_server map and a golden PGM.

use std::path::Path;
use std::process::{Command, Output};

use thinmap::geom::CellState;
use thinmap::io::graph_json::{read_graph_json, GraphJson};
use thinmap::io::map_server::load_map_server;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::{thin_reference, BitGrid};
use thinmap::topology::NodeKind;

use super::laws::{components_8, golden, holes};
use super::map_server::tb3;

fn thinmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .expect("the thinmap binary runs")
}

fn graph(map: &Path, out: &Path, extra: &[&str]) -> (GraphJson, String) {
    let (json, svg, png) = (
        out.join("graph.json"),
        out.join("graph.svg"),
        out.join("graph.png"),
    );
    let mut args = vec![
        "graph",
        map.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let output = thinmap(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (width, height, _) = crate::render::decode_png(&std::fs::read(png).unwrap());
    assert!(
        width >= 200 && height >= 200,
        "graph.png is {width}×{height}"
    );
    (
        read_graph_json(&json).unwrap(),
        std::fs::read_to_string(svg).unwrap(),
    )
}

/// The graph file obeys the laws against the skeleton of `free`.
fn check_against(graph: &GraphJson, free: &BitGrid) {
    let skeleton = thin_reference(free);
    assert_eq!(graph.component_count(), components_8(&skeleton));
    assert_eq!(graph.cycle_rank(), holes(&skeleton));
    for (i, node) in graph.nodes.iter().enumerate() {
        assert_eq!(node.id as usize, i);
    }
    for edge in &graph.edges {
        let (from, to) = (
            &graph.nodes[edge.from as usize],
            &graph.nodes[edge.to as usize],
        );
        assert_eq!(edge.polyline.first(), Some(&[from.x, from.y]));
        assert_eq!(edge.polyline.last(), Some(&[to.x, to.y]));
        assert!(edge.length_m >= 0.0 && edge.min_clearance_m.is_some());
    }
}

/// Well-formed XML, as far as an SVG of ours can break it: every tag closed, in order.
fn assert_well_formed(svg: &str) {
    let mut open: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("a tag ends") + start;
        let tag = &rest[start + 1..end];
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in <{tag}>"
        );
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop(), Some(name), "closing </{name}>");
        } else if !tag.starts_with('?') && !tag.starts_with('!') && !tag.ends_with('/') {
            open.push(tag.split_whitespace().next().unwrap());
        }
        rest = &rest[end + 1..];
    }
    assert!(open.is_empty(), "unclosed {open:?}");
    assert!(svg.contains("<svg ") && svg.trim_end().ends_with("</svg>"));
}

#[test]
fn graphs_a_map_server_map() {
    let dir = tempfile::tempdir().unwrap();
    let (graph, svg) = graph(&tb3(), dir.path(), &[]);
    assert_eq!((graph.resolution_m, graph.origin), (0.05, [-10.0, -10.0]));
    let map = load_map_server(&tb3()).unwrap();
    check_against(&graph, &map.grid_of(CellState::Free));
    // The sandbox's free space is a hexagon round a 3 × 3 grid of pillars: 9 loops.
    assert_eq!(graph.cycle_rank(), 9);
    assert!(graph
        .nodes
        .iter()
        .all(|n| n.x > -10.0 && n.x < 9.2 && n.y > -10.0 && n.y < 9.2));
    assert_well_formed(&svg);
    assert!(svg.contains("<circle") && svg.contains("<polyline"));
}

#[test]
fn graphs_a_golden_pgm_byte_stably() {
    let dir = tempfile::tempdir().unwrap();
    let map = golden("office_200.in.pgm");
    let (graph, svg) = graph(&map, dir.path(), &["--resolution", "0.1"]);
    assert_eq!((graph.resolution_m, graph.origin), (0.1, [0.0, 0.0]));
    check_against(&graph, &read_pgm(&map).unwrap().threshold(128));
    assert!(graph.nodes.iter().any(|n| n.kind == NodeKind::Junction));
    assert!(graph
        .nodes
        .iter()
        .all(|n| (0.0..=20.0).contains(&n.x) && (0.0..=20.0).contains(&n.y)));
    assert_well_formed(&svg);
    let first = std::fs::read(dir.path().join("graph.json")).unwrap();
    let again = tempfile::tempdir().unwrap();
    self::graph(&map, again.path(), &["--resolution", "0.1"]);
    assert_eq!(
        std::fs::read(again.path().join("graph.json")).unwrap(),
        first
    );
}

#[test]
fn bad_input_exits_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.pgm"), b"P2 1 1 255\n255\n").unwrap();
    let out = dir.path().join("g.json");
    let run = |name: &str, yaml: Option<&str>| {
        let map = dir.path().join(name);
        if let Some(text) = yaml {
            std::fs::write(&map, text).unwrap();
        }
        let output = thinmap(&[
            "graph",
            map.to_str().unwrap(),
            "--json",
            out.to_str().unwrap(),
        ]);
        assert_eq!(output.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(stderr.contains(name), "{name}: {stderr}");
        stderr
    };
    let no_image = run("no_image.yaml", Some("resolution: 1\norigin: [0, 0, 0]\n"));
    assert!(no_image.contains("`image`"));
    let no_res = run("no_res.yaml", Some("image: m.pgm\norigin: [0, 0, 0]\n"));
    assert!(no_res.contains("`resolution`"));
    run("absent.yaml", None);
    run("absent.pgm", None);
    let lost = run(
        "lost.yaml",
        Some("image: lost.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
    );
    assert!(lost.contains("lost.pgm"));
    std::fs::write(dir.path().join("p6.pgm"), b"P6 1 1 255\n\x00\x00\x00").unwrap();
    assert!(run("p6.pgm", None).contains("magic number"));
    assert!(!out.exists(), "no output on bad input");
}

#[test]
fn map_server_rows_flip_into_world_y() {
    let dir = tempfile::tempdir().unwrap();
    // One free pixel, in the image's top-left corner: the world's top-left cell.
    std::fs::write(
        dir.path().join("m.pgm"),
        b"P2 4 3 255\n254 0 0 0\n0 0 0 0\n0 0 0 0\n",
    )
    .unwrap();
    let yaml = dir.path().join("m.yaml");
    std::fs::write(
        &yaml,
        "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n",
    )
    .unwrap();
    let (graph, _) = graph(&yaml, dir.path(), &[]);
    assert_eq!(graph.nodes.len(), 1);
    let node = &graph.nodes[0];
    assert_eq!(
        (node.kind, node.x, node.y),
        (NodeKind::Isolated.into(), 1.25, 3.25)
    );
    assert_eq!(node.clearance_m, Some(0.5));
}
