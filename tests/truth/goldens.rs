//! The golden thinning cases: what OpenCV's Zhang-Suen skeleton does, beside the grid GVD.

use thinmap::truth::{
    grid_gvd, indent_meet_points, junctions, prune_indent_branches, ClaimCounts, ClaimSettings,
};

use super::{complement, golden, golden_frame, skeleton_graph};

fn claims(name: &str) -> (ClaimCounts, ClaimCounts) {
    let free = golden(&format!("{name}.in.pgm"));
    let thinning = skeleton_graph(&golden(&format!("{name}.zs.pgm")), &free);
    let gvd = grid_gvd(&complement(&free), &golden_frame(&free)).unwrap();
    let s = ClaimSettings::default();
    (
        ClaimCounts::of(&thinning, &s, None).unwrap(),
        ClaimCounts::of(&gvd.graph, &s, None).unwrap(),
    )
}

#[test]
fn rect_room_thinning_has_no_boundary_edges_and_the_grid_gvd_four() {
    let (thinning, gvd) = claims("rect_room");
    assert_eq!(thinning.boundary_edges, 0);
    assert_eq!(thinning.weak_meet_points, 0);
    assert!(gvd.boundary_edges >= 4, "{gvd:?}");
    assert!(gvd.weak_meet_points >= 2, "{gvd:?}");
}

#[test]
fn the_t_thins_to_exactly_one_junction() {
    let (thinning, gvd) = claims("t_shape");
    assert_eq!((thinning.junctions, thinning.boundary_edges), (1, 0));
    assert!(gvd.boundary_edges >= 6, "{gvd:?}");
}

#[test]
fn corridor_indents_grow_thinning_branches_that_pruning_removes() {
    // Three indents, 10 cells wide and 4 to 8 cells deep: plain Zhang-Suen grows a branch and
    // a meet point into each (the golden README says so), and they are indent meet points.
    let free = golden("corridor_indents.in.pgm");
    let thinning = skeleton_graph(&golden("corridor_indents.zs.pgm"), &free);
    let s = ClaimSettings::default();
    let raw = ClaimCounts::of(&thinning, &s, None).unwrap();
    assert_eq!((raw.junctions, raw.indent_meet_points), (3, 3), "{raw:?}");
    assert_eq!(
        (raw.boundary_edges, raw.weak_meet_points),
        (0, 0),
        "{raw:?}"
    );
    assert_eq!(indent_meet_points(&thinning, &s), junctions(&thinning));
    let pruned = prune_indent_branches(&thinning, &s, None).unwrap();
    let after = ClaimCounts::of(&pruned, &s, None).unwrap();
    assert_eq!(
        (after.junctions, after.indent_meet_points),
        (0, 0),
        "{after:?}"
    );
    assert_eq!(pruned.edges.len(), 1, "the corridor's spine is left");
    // The grid GVD has the indents' corners besides: boundary edges and weak meet points.
    let gvd = grid_gvd(&complement(&free), &golden_frame(&free)).unwrap();
    let gvd = ClaimCounts::of(&gvd.graph, &s, None).unwrap();
    assert!(
        gvd.boundary_edges > 4 && gvd.weak_meet_points >= 1,
        "{gvd:?}"
    );
}
