//! Skeletons drawn as ASCII art (`o` skeleton cell) and the graphs they must give.

use thinmap::thinning::BitGrid;
use thinmap::topology::{Graph, NodeKind};

use super::laws::{check_laws, golden, graph_of};

fn graph(art: &str) -> (BitGrid, Graph) {
    let skeleton = BitGrid::from_ascii(art, "o");
    let graph = graph_of(&skeleton, &skeleton);
    check_laws(&skeleton, &graph).unwrap();
    (skeleton, graph)
}

/// (junctions, ends, isolated, rings, edges, cycle rank)
fn census(g: &Graph) -> (usize, usize, usize, usize, usize, usize) {
    (
        g.count_kind(NodeKind::Junction),
        g.count_kind(NodeKind::End),
        g.count_kind(NodeKind::Isolated),
        g.count_kind(NodeKind::Ring),
        g.edges.len(),
        g.cycle_rank(),
    )
}

#[test]
fn the_t_of_the_paper() {
    let (_, g) = graph(
        "
        ooooooo
        ...o...
        ...o...
        ...o...
        ",
    );
    assert_eq!(census(&g), (1, 3, 0, 0, 3, 0));
    let junction = g
        .nodes
        .iter()
        .find(|n| n.kind == NodeKind::Junction)
        .unwrap();
    // Cell (3, 0) of a 4-row raster at 0.05 m: x = 3.5 cells, y = 3.5 cells.
    let [x, y] = junction.position_m;
    assert!(
        (x - 0.175).abs() < 1e-12 && (y - 0.175).abs() < 1e-12,
        "{x}, {y}"
    );
    assert_eq!(g.degrees()[junction.id.0 as usize], 3);
    let stem = g.edges.iter().find(|e| e.cells.len() == 2).unwrap();
    assert!((stem.length_m - 0.15).abs() < 1e-12);
    assert_eq!(
        stem.polyline_m.len(),
        2,
        "a straight stem simplifies to its two ends"
    );
}

#[test]
fn the_golden_t_shape_thins_to_one_junction_and_three_ends() {
    let read = |ext: &str| {
        thinmap::io::pgm::read_pgm(&golden(&format!("t_shape.{ext}.pgm")))
            .unwrap()
            .threshold(128)
    };
    let g = graph_of(&read("zs"), &read("in"));
    assert_eq!(census(&g), (1, 3, 0, 0, 3, 0));
}

#[test]
fn a_ring_is_one_cycle() {
    let (_, g) = graph(
        "
        ..ooo..
        .o...o.
        o.....o
        .o...o.
        ..ooo..
        ",
    );
    assert_eq!(census(&g), (0, 0, 0, 1, 1, 1));
    let ring = &g.edges[0];
    assert_eq!((ring.from, ring.to), (g.nodes[0].id, g.nodes[0].id));
    assert_eq!(
        g.nodes[0].cells[0].row, 0,
        "the ring node sits on its first cell"
    );
    assert!(
        ring.polyline_m.len() >= 4,
        "a loop keeps its shape: {:?}",
        ring.polyline_m
    );
}

#[test]
fn a_plus_is_one_junction_of_degree_four() {
    let (_, g) = graph(
        "
        ...o...
        ...o...
        ooooooo
        ...o...
        ...o...
        ",
    );
    assert_eq!(census(&g), (1, 4, 0, 0, 4, 0));
    assert_eq!(g.degrees().iter().max(), Some(&4));
}

#[test]
fn staircase_corners_are_not_junctions() {
    let (_, g) = graph(
        "
        o......
        oo.....
        .oo....
        ..ooo..
        ....o..
        ....ooo
        ",
    );
    assert_eq!(census(&g), (0, 2, 0, 0, 1, 0));
}

#[test]
fn a_diagonal_branch_meets_at_one_junction() {
    let (_, g) = graph(
        "
        o...o
        .o.o.
        ..o..
        ..o..
        ..o..
        ",
    );
    assert_eq!(census(&g), (1, 3, 0, 0, 3, 0));
}

#[test]
fn adjacent_junction_cells_are_one_node() {
    // An X with a two-cell waist: cells (2, 1) and (3, 1) both have three links.
    let (_, g) = graph(
        "
        o....o
        .o..o.
        ..oo..
        .o..o.
        o....o
        ",
    );
    let junctions: Vec<_> = g
        .nodes
        .iter()
        .filter(|n| n.kind == NodeKind::Junction)
        .collect();
    assert_eq!(junctions.len(), 1, "{g:#?}");
    assert_eq!(junctions[0].cells.len(), 2);
    assert_eq!(g.degrees()[junctions[0].id.0 as usize], 4);
    assert_eq!(g.count_kind(NodeKind::End), 4);
}

#[test]
fn clumps_are_not_cycles() {
    let (_, square) = graph("oo\noo");
    assert_eq!(square.cycle_rank(), 0);
    assert_eq!(square.component_count(), 1);
    let (_, block) = graph(
        "
        ......
        .oooo.
        .oooo.
        .oooo.
        ......
        ",
    );
    assert_eq!((block.cycle_rank(), block.component_count()), (0, 1));
}

#[test]
fn two_holes_through_one_junction() {
    // A figure eight: two loops meeting at a junction.
    let (_, g) = graph(
        "
        .ooo.ooo.
        o...o...o
        .ooo.ooo.
        ",
    );
    assert_eq!(g.cycle_rank(), 2);
    assert_eq!(g.count_kind(NodeKind::Ring), 0);
}

#[test]
fn single_cells_are_isolated_nodes() {
    let (_, g) = graph("o..\n...\n..o");
    assert_eq!(census(&g), (0, 0, 2, 0, 0, 0));
    assert_eq!(g.component_count(), 2);
}
