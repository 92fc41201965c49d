//! Every metric on a graph built to violate it and on one that does not.

use thinmap::thinning::BitGrid;
use thinmap::topology::{extract_graph, ClearanceMap, Graph, NodeKind};
use thinmap::truth::{
    boundary_edges, frontier_end_points, hausdorff_m, indent_meet_points, junctions, loop_around,
    match_junctions, min_clearance_m, prune_indent_branches, stability, weak_meet_points,
    ClaimCounts, ClaimSettings, ClaimSpec, StabilityStep, TruthError,
};

use super::{frame_of, CELL_M};

/// An ASCII picture: `#` obstacle, `.` free, `?` unknown, `o` skeleton (free).
struct Art {
    unknown: BitGrid,
    graph: Graph,
}

fn art(picture: &str) -> Art {
    let skeleton = BitGrid::from_ascii(picture, "o");
    let obstacles = BitGrid::from_ascii(picture, "#");
    let frame = frame_of(&skeleton);
    let graph = extract_graph(
        &skeleton,
        &frame,
        &ClearanceMap::from_obstacles(&obstacles, CELL_M),
    );
    Art {
        unknown: BitGrid::from_ascii(picture, "?"),
        graph,
    }
}

/// A walled box of `width` × `height` free cells with `skeleton(col, row)` cells drawn in,
/// coordinates counted inside the walls.
fn walled(width: usize, height: usize, skeleton: impl Fn(usize, usize) -> bool) -> Art {
    let mut picture = String::new();
    for row in 0..height + 2 {
        for col in 0..width + 2 {
            let wall = row == 0 || col == 0 || row == height + 1 || col == width + 1;
            picture.push(if wall {
                '#'
            } else if skeleton(col - 1, row - 1) {
                'o'
            } else {
                '.'
            });
        }
        picture.push('\n');
    }
    art(&picture)
}

fn defaults() -> ClaimSettings {
    ClaimSettings::default()
}

#[test]
fn boundary_edges_are_edges_into_the_wall() {
    let into_walls = art("
        ###########
        #.........#
        #.........#
        #ooooooooo#
        #.........#
        #.........#
        ###########
    ");
    // One edge, both of its ends next to a wall: counted once.
    assert_eq!(boundary_edges(&into_walls.graph, &defaults()).len(), 1);
    let clear = art("
        ###########
        #.........#
        #.........#
        #...ooo...#
        #.........#
        #.........#
        ###########
    ");
    assert!(boundary_edges(&clear.graph, &defaults()).is_empty());
    // δ is in cells: at 3 cells the clear line's ends (clearance 3) touch too.
    let wide: ClaimSettings = ClaimSpec {
        boundary_clearance_cells: 3.0,
        ..ClaimSpec::default()
    }
    .try_into()
    .unwrap();
    assert_eq!(boundary_edges(&clear.graph, &wide).len(), 1);
}

#[test]
fn a_weak_meet_point_is_made_by_boundary_edges() {
    let weak = art("
        #########
        #o.....o#
        #.o...o.#
        #..o.o..#
        #...o...#
        #...o...#
        #...o...#
        #.......#
        #.......#
        #########
    ");
    assert_eq!(junctions(&weak.graph).len(), 1);
    assert_eq!(weak_meet_points(&weak.graph, &defaults()).len(), 1);
    let strong = art("
        ###########
        #.........#
        #.........#
        #..ooooo..#
        #....o....#
        #....o....#
        #.........#
        #.........#
        ###########
    ");
    assert_eq!(junctions(&strong.graph).len(), 1);
    assert!(weak_meet_points(&strong.graph, &defaults()).is_empty());
}

/// A corridor 41 cells long with its spine on row 2 and a stub of `stub` cells down from the
/// middle, in a box `height` cells high.
fn corridor_with_stub(stub: usize, height: usize) -> Art {
    walled(41, height, |c, r| {
        (r == 2 && c > 0 && c < 40) || (c == 20 && r > 2 && r <= 2 + stub)
    })
}

#[test]
fn an_indent_meet_point_has_a_short_dead_end() {
    // Junction clearance 3 cells (0.15 m), reach 0.45 m = 9 cells: the 2-cell stub is an indent's.
    let short = corridor_with_stub(2, 20);
    assert_eq!(junctions(&short.graph).len(), 1);
    assert_eq!(indent_meet_points(&short.graph, &defaults()).len(), 1);
    let long = corridor_with_stub(14, 20);
    assert_eq!(junctions(&long.graph).len(), 1);
    assert!(indent_meet_points(&long.graph, &defaults()).is_empty());
}

#[test]
fn frontier_end_points_touch_unknown_space() {
    let a = art("
        #########
        #.......#
        #.ooooo?#
        #.......#
        #########
    ");
    assert_eq!(
        frontier_end_points(&a.graph, Some(&a.unknown))
            .unwrap()
            .len(),
        1
    );
    assert!(frontier_end_points(&a.graph, None).unwrap().is_empty());
    let b = art("
        #########
        #.......#
        #.ooooo.#
        #.......#
        #########
    ");
    assert!(frontier_end_points(&b.graph, Some(&b.unknown))
        .unwrap()
        .is_empty());
    let wrong = BitGrid::new(3, 3);
    assert!(matches!(
        frontier_end_points(&b.graph, Some(&wrong)),
        Err(TruthError::RasterSize { width: 3, .. })
    ));
}

const RING: &str = "
    #########
    #.......#
    #.ooooo.#
    #.o###o.#
    #.o###o.#
    #.ooooo.#
    #.......#
    #########
";

#[test]
fn cycles_count_holes() {
    let ring = art(RING);
    let counts = ClaimCounts::of(&ring.graph, &defaults(), None).unwrap();
    assert_eq!(
        (counts.cycles, counts.junctions, counts.boundary_edges),
        (1, 0, 0)
    );
    let line = art("
        #######
        #.....#
        #.ooo.#
        #.....#
        #######
    ");
    assert_eq!(
        ClaimCounts::of(&line.graph, &defaults(), None)
            .unwrap()
            .cycles,
        0
    );
}

#[test]
fn a_ring_around_a_block_winds_around_it_and_nothing_else() {
    let ring = art(RING);
    let g = &ring.graph;
    let centre = |col, row| g.frame.cell_center_in_world(col, row);
    let inside = loop_around(g, centre(4, 3)).expect("the ring encloses the block");
    assert_eq!(inside.winding.abs(), 1);
    assert_eq!(loop_around(g, centre(1, 1)), None);
    assert_eq!(loop_around(g, centre(7, 6)), None);
    // A cycle elsewhere does not count: two rings, the point in the first one only.
    let two = art("
        ##############
        #............#
        #.ooo...ooo..#
        #.o#o...o.o..#
        #.ooo...ooo..#
        #............#
        ##############
    ");
    assert_eq!(two.graph.cycle_rank(), 2);
    let point = two.graph.frame.cell_center_in_world(3, 3);
    assert!(loop_around(&two.graph, point).is_some());
    let between = two.graph.frame.cell_center_in_world(6, 3);
    assert_eq!(loop_around(&two.graph, between), None);
}

const T: &str = "
    ###############
    #.............#
    #..ooooooooo..#
    #......o......#
    #......o......#
    #......o......#
    #.............#
    ###############
";

const T_SHIFTED: &str = "
    ###############
    #.............#
    #.............#
    #.............#
    #..ooooooooo..#
    #......o......#
    #......o......#
    ###############
";

#[test]
fn junction_matching_finds_junctions_within_the_tolerance() {
    let (t, shifted) = (art(T), art(T_SHIFTED));
    let same = match_junctions(&t.graph, &t.graph, 0.01).unwrap();
    assert_eq!(
        (same.precision, same.recall, same.pairs.len()),
        (1.0, 1.0, 1)
    );
    // Two cells (0.1 m) away: missed at 0.05 m, found at 0.15 m.
    let near = match_junctions(&shifted.graph, &t.graph, 0.05).unwrap();
    assert_eq!((near.precision, near.recall), (0.0, 0.0));
    let far = match_junctions(&shifted.graph, &t.graph, 0.15).unwrap();
    assert_eq!((far.precision, far.recall), (1.0, 1.0));
    assert!((far.pairs[0].2 - 0.1).abs() < 1e-9);
    assert!(match_junctions(&t.graph, &t.graph, 0.0).is_err());
}

#[test]
fn hausdorff_is_zero_on_itself_and_the_shift_on_a_shifted_copy() {
    let (t, shifted) = (art(T), art(T_SHIFTED));
    let itself = hausdorff_m(&t.graph, &t.graph, 0.01).unwrap();
    assert!(itself.symmetric_m() < 1e-12);
    let moved = hausdorff_m(&t.graph, &shifted.graph, 0.01).unwrap();
    // The stems' ends differ by two cells, the bars by two cells: 0.1 m each way.
    assert!((moved.symmetric_m() - 0.1).abs() < 1e-9, "{moved:?}");
    let empty = art("
        ###
        #.#
        ###
    ");
    assert_eq!(
        hausdorff_m(&t.graph, &empty.graph, 0.01).unwrap().a_to_b_m,
        f64::INFINITY
    );
}

#[test]
fn stability_counts_flicker_in_known_space_only() {
    let t = art(T);
    let bar = art("
        ###############
        #.............#
        #..ooooooooo..#
        #.............#
        #.............#
        #.............#
        #.............#
        ###############
    ");
    let steady = [t.graph.clone(), t.graph.clone(), t.graph.clone()];
    let steps: Vec<StabilityStep> = steady
        .iter()
        .map(|graph| StabilityStep { graph, known: None })
        .collect();
    assert_eq!(stability(&steps, 0.05).unwrap().flicker(), 0);
    // T → bar → T: the junction and the stem's end vanish (the bar's ends stay), then return.
    let flicker = [t.graph.clone(), bar.graph.clone(), t.graph.clone()];
    let steps: Vec<StabilityStep> = flicker
        .iter()
        .map(|graph| StabilityStep { graph, known: None })
        .collect();
    let s = stability(&steps, 0.05).unwrap();
    assert_eq!(s.per_step, vec![(0, 0), (0, 2), (2, 0)]);
    // The stem's area not yet known at the bar's step: its nodes appearing is not flicker.
    let unseen = BitGrid::from_fn(15, 8, |_, r| r < 3);
    let steps = [
        StabilityStep {
            graph: &bar.graph,
            known: Some(&unseen),
        },
        StabilityStep {
            graph: &t.graph,
            known: None,
        },
    ];
    let s = stability(&steps, 0.05).unwrap();
    assert_eq!(
        s.per_step,
        vec![(0, 0), (1, 0)],
        "only the junction on the known bar"
    );
}

#[test]
fn pruning_removes_indent_branches_and_nothing_else() {
    let short = corridor_with_stub(2, 20);
    let pruned = prune_indent_branches(&short.graph, &defaults(), None).unwrap();
    assert!(junctions(&pruned).is_empty());
    assert!(indent_meet_points(&pruned, &defaults()).is_empty());
    assert_eq!((pruned.nodes.len(), pruned.edges.len()), (2, 1));
    // Every cell of the spine is still there, in the one edge and its two ends.
    let cells: usize = pruned.edges[0].cells.len() + 2;
    assert_eq!(cells, 39);
    assert!((pruned.edges[0].length_m - 38.0 * CELL_M).abs() < 1e-9);
    // A long branch stays.
    let long = corridor_with_stub(14, 20);
    assert_eq!(
        prune_indent_branches(&long.graph, &defaults(), None).unwrap(),
        long.graph
    );
    // A frontier end is an exit, not an indent: it stays.
    let mut picture = String::new();
    for row in 0..22 {
        for col in 0..43 {
            picture.push(match (row, col) {
                (0 | 21, _) | (_, 0 | 42) => '#',
                (6, 21) => '?',
                (3, 2..=40) | (4 | 5, 21) => 'o',
                _ => '.',
            });
        }
        picture.push('\n');
    }
    let exit = art(&picture);
    assert_eq!(indent_meet_points(&exit.graph, &defaults()).len(), 1);
    let kept = prune_indent_branches(&exit.graph, &defaults(), Some(&exit.unknown)).unwrap();
    assert_eq!(junctions(&kept).len(), 1);
    assert_eq!(kept.count_kind(NodeKind::End), 3);
}

#[test]
fn clearance_is_the_smallest_on_the_graph() {
    let a = art("
        #######
        #.....#
        #.ooo.#
        #.....#
        #######
    ");
    assert!((min_clearance_m(&a.graph) - 2.0 * CELL_M).abs() < 1e-9);
    let b = art("
        #######
        #ooooo#
        #.....#
        #######
    ");
    assert!((min_clearance_m(&b.graph) - CELL_M).abs() < 1e-9);
}

#[test]
fn settings_name_the_field_out_of_bounds() {
    let spec = ClaimSpec {
        indent_tolerance_m: -0.1,
        ..ClaimSpec::default()
    };
    let err = ClaimSettings::try_from(spec).unwrap_err();
    assert!(err.to_string().contains("indent_tolerance_m"), "{err}");
    let parsed: Result<ClaimSpec, _> = ron::from_str("(delta: 1.0)");
    assert!(parsed.is_err(), "unknown fields are refused");
    let counts = ClaimCounts::default();
    let json = serde_json::to_value(counts).unwrap();
    let keys: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "boundary_edges",
            "cycles",
            "frontier_end_points",
            "indent_meet_points",
            "junctions",
            "weak_meet_points"
        ]
    );
}
