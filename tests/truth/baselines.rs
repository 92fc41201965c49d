//! The two baselines: the exact GVG of true segments and the grid GVD.

use thinmap::truth::{
    boundary_edges, gvg_of_segments, junctions, loop_around, loop_around_object,
    prune_indent_branches, weak_meet_points, ClaimCounts, ClaimSettings, GvgSettings, GvgSpec,
    TruthError,
};
use thinmap::world::{Solid, SolidKind};

use super::{frame_over, room};

#[test]
fn gvg_of_a_rectangular_room_runs_into_its_four_corners() {
    let world = room(4.0, 3.0);
    let frame = frame_over(-0.2, -0.2, 4.2, 3.2);
    let g = world.gvg(&frame, &GvgSettings::default()).unwrap();
    let settings = ClaimSettings::default();
    assert_eq!(boundary_edges(&g, &settings).len(), 4);
    assert_eq!(junctions(&g).len(), 2);
    assert_eq!(weak_meet_points(&g, &settings).len(), 2);
    let mut corners: Vec<[f64; 2]> = boundary_edges(&g, &settings)
        .iter()
        .map(|&e| {
            let edge = &g.edges[e.0 as usize];
            let (a, b) = (&g.nodes[edge.from.0 as usize], &g.nodes[edge.to.0 as usize]);
            if a.clearance_m < b.clearance_m {
                a.position_m
            } else {
                b.position_m
            }
        })
        .collect();
    corners.sort_by(|p, q| p.partial_cmp(q).unwrap());
    assert_eq!(corners, [[0.0, 0.0], [0.0, 3.0], [4.0, 0.0], [4.0, 3.0]]);
    // The meet points lie on the room's spine, 1.5 m from three walls.
    for j in junctions(&g) {
        let n = &g.nodes[j.0 as usize];
        assert!((n.clearance_m - 1.5).abs() < 1e-9 && (n.position_m[1] - 1.5).abs() < 1e-9);
    }
}

/// A corridor of free space [0, 10] × [0, 2] with an indent 1 m wide and `depth_m` deep in its
/// top wall at x ∈ [4, 5].
fn corridor_with_indent(depth_m: f64) -> thinmap::world::World {
    super::boxes(&[
        [-0.2, -0.2, 10.2, 0.0],
        [-0.2, 0.0, 0.0, 2.0],
        [10.0, 0.0, 10.2, 2.0],
        [-0.2, 2.0, 4.0, 2.6],
        [5.0, 2.0, 10.2, 2.6],
        [4.0, 2.0 + depth_m, 5.0, 2.6],
    ])
}

#[test]
fn gvg_grows_weak_and_indent_meet_points_at_a_shallow_indent_and_pruning_removes_them() {
    let frame = frame_over(-0.2, -0.2, 10.2, 2.6);
    let settings = ClaimSettings::default();
    let plain = corridor_with_indent(0.0)
        .gvg(&frame, &GvgSettings::default())
        .unwrap();
    let indented = corridor_with_indent(0.2)
        .gvg(&frame, &GvgSettings::default())
        .unwrap();
    let counts = |g| ClaimCounts::of(g, &settings, None).unwrap();
    let (a, b) = (counts(&plain), counts(&indented));
    // Without the indent: the corridor's two ends, each two corners and a weak meet point.
    assert_eq!(
        (a.boundary_edges, a.weak_meet_points, a.indent_meet_points),
        (4, 2, 0)
    );
    // The indent adds two corners whose edges meet in a weak meet point in the indent's mouth,
    // hung off a new junction on the spine: both are indent meet points.
    assert_eq!(
        (b.boundary_edges, b.weak_meet_points, b.indent_meet_points),
        (6, 3, 2)
    );
    assert_eq!(b.junctions, 4);
    let pruned = prune_indent_branches(&indented, &settings, None).unwrap();
    let c = counts(&pruned);
    assert_eq!(
        (c.boundary_edges, c.weak_meet_points, c.indent_meet_points),
        (4, 2, 0)
    );
    assert_eq!(c.junctions, 2);
}

#[test]
fn gvg_loops_around_a_box_in_a_room() {
    let mut world = room(6.0, 4.0);
    world.solids.push(Solid::rectangle(
        "O".to_string(),
        SolidKind::Box,
        [3.0, 2.0],
        [1.0, 1.0],
        0.3,
    ));
    let world = thinmap::world::World::new(world.source.clone(), world.solids, Vec::new());
    let frame = frame_over(-0.2, -0.2, 6.2, 4.2);
    let g = world.gvg(&frame, &GvgSettings::default()).unwrap();
    assert_eq!(g.cycle_rank(), 1);
    let around = loop_around_object(&g, &world, "O")
        .unwrap()
        .expect("a loop around O");
    assert_eq!(around.winding.abs(), 1);
    assert_eq!(loop_around(&g, [0.3, 0.3]), None);
    assert!(matches!(
        loop_around_object(&g, &world, "P"),
        Err(TruthError::NoObject { .. })
    ));
    // Everything kept is free space inside the room.
    for n in &g.nodes {
        let p = n.position_m;
        assert!((-1e-9..=6.0 + 1e-9).contains(&p[0]) && (-1e-9..=4.0 + 1e-9).contains(&p[1]));
    }
    for e in &g.edges {
        let (a, b) = (e.polyline_m[0], e.polyline_m[1]);
        let p = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        assert!(!world.is_inside_solid(p), "{p:?}");
    }
}

#[test]
fn gvg_refuses_coordinates_it_cannot_represent() {
    let frame = frame_over(0.0, 0.0, 1.0, 1.0);
    let err = gvg_of_segments(
        &[[[0.0, 0.0], [f64::NAN, 1.0]]],
        |_| true,
        &frame,
        &GvgSettings::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, TruthError::Coordinate { segment: 0, .. }),
        "{err}"
    );
}

#[test]
fn gvg_refuses_walls_that_touch_other_than_at_their_ends() {
    // boostvoronoi's answer on such input varies from call to call; the GVG says so instead.
    let frame = frame_over(-1.0, -1.0, 5.0, 3.0);
    let gvg = |segments: &[[[f64; 2]; 2]]| {
        gvg_of_segments(segments, |_| true, &frame, &GvgSettings::default())
    };
    let room = [
        [[0.0, 0.0], [4.0, 0.0]],
        [[4.0, 0.0], [4.0, 2.0]],
        [[4.0, 2.0], [0.0, 2.0]],
        [[0.0, 2.0], [0.0, 0.0]],
    ];
    assert!(gvg(&room).is_ok(), "walls meeting at their ends");
    for (bad, what) in [
        ([[1.0, 0.0], [2.0, 0.0]], "a piece lying on a wall"),
        ([[2.0, -0.5], [2.0, 0.5]], "a wall crossing a wall"),
        (
            [[2.0, 0.0], [2.0, 1.0]],
            "a wall ending on another's middle",
        ),
        ([[3.0, 0.0], [5.0, 0.0]], "a collinear overlap from an end"),
    ] {
        let mut segments = room.to_vec();
        segments.push(bad);
        let err = gvg(&segments).unwrap_err();
        assert!(matches!(err, TruthError::Overlap { .. }), "{what}: {err}");
        assert!(err
            .to_string()
            .contains("touch other than at a shared end point"));
    }
}

#[test]
fn gvg_of_an_open_world_needs_the_unbounded_face() {
    // Two parallel walls, open at both ends: their bisector lies in the unbounded face.
    let segments = [[[0.0, 0.0], [4.0, 0.0]], [[0.0, 2.0], [4.0, 2.0]]];
    let frame = frame_over(-1.0, -1.0, 5.0, 3.0);
    let closed = gvg_of_segments(&segments, |_| true, &frame, &GvgSettings::default()).unwrap();
    assert!(closed.edges.is_empty());
    let open: GvgSettings = GvgSpec {
        drop_unbounded_face: false,
        ..GvgSpec::default()
    }
    .try_into()
    .unwrap();
    let inside = |p: [f64; 2]| (0.0..=4.0).contains(&p[0]);
    let g = gvg_of_segments(&segments, inside, &frame, &open).unwrap();
    assert_eq!(g.edges.len(), 1);
    assert!((g.edges[0].min_clearance_m - 1.0).abs() < 1e-9);
}
