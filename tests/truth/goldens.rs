//! The golden thinning cases: what OpenCV's Zhang-Suen skeleton does, beside the grid GVD.

use thinmap::truth::{
    boundary_edges, grid_gvd, indent_meet_points, junctions, prune_indent_branches,
    weak_meet_points, ClaimCounts, ClaimSettings,
};

use super::{complement, golden, golden_frame, skeleton_graph};

fn claims(name: &str) -> (ClaimCounts, ClaimCounts) {
    let free = golden(&format!("{name}.in.pgm"));
    let thinning = skeleton_graph(&golden(&format!("{name}.zs.pgm")), &free);
    let gvd = grid_gvd(&complement(&free), &golden_frame(&free)).unwrap();
    eprintln!("{name} grid GVD:\n{}", gvd.gvd.to_ascii('o', '.'));
    let s = ClaimSettings::default();
    (
        ClaimCounts::of(&thinning, &s, None).unwrap(),
        ClaimCounts::of(&gvd.graph, &s, None).unwrap(),
    )
}

#[test]
fn rect_room_thinning_has_no_boundary_edges_and_the_grid_gvd_four() {
    let (thinning, gvd) = claims("rect_room");
    eprintln!("{thinning:?}\n{gvd:?}");
    assert_eq!(thinning.boundary_edges, 0);
    assert_eq!(thinning.weak_meet_points, 0);
    assert!(gvd.boundary_edges >= 4, "{gvd:?}");
    assert!(gvd.weak_meet_points >= 2, "{gvd:?}");
}

#[test]
fn the_t_thins_to_exactly_one_junction() {
    let (thinning, gvd) = claims("t_shape");
    eprintln!("{thinning:?}\n{gvd:?}");
    assert_eq!((thinning.junctions, thinning.boundary_edges), (1, 0));
    assert!(gvd.boundary_edges >= 6, "{gvd:?}");
}

#[test]
fn corridor_indents_grow_thinning_branches_that_pruning_removes() {
    let free = golden("corridor_indents.in.pgm");
    let skeleton = golden("corridor_indents.zs.pgm");
    eprintln!("{}", skeleton.to_ascii('o', '.'));
    let thinning = skeleton_graph(&skeleton, &free);
    let s = ClaimSettings::default();
    let indent = indent_meet_points(&thinning, &s);
    eprintln!(
        "junctions {:?} indent {:?} weak {:?} boundary {:?}",
        junctions(&thinning),
        indent,
        weak_meet_points(&thinning, &s),
        boundary_edges(&thinning, &s)
    );
    for j in &indent {
        eprintln!("{:?}", thinning.nodes[j.0 as usize]);
    }
    let pruned = prune_indent_branches(&thinning, &s, None).unwrap();
    assert!(indent_meet_points(&pruned, &s).is_empty());
    assert_eq!(pruned.cycle_rank(), thinning.cycle_rank());
}
