//! The two baselines: the exact GVG of true segments and the grid GVD.

use thinmap::truth::{boundary_edges, junctions, weak_meet_points, ClaimSettings, GvgSettings};

use super::{frame_over, room};

#[test]
fn gvg_of_a_rectangular_room_runs_into_its_four_corners() {
    let world = room(4.0, 3.0);
    let frame = frame_over(-0.2, -0.2, 4.2, 3.2);
    let g = world.gvg(&frame, &GvgSettings::default()).unwrap();
    for n in &g.nodes {
        eprintln!("{:?} {:?} {:.3}", n.kind, n.position_m, n.clearance_m);
    }
    for e in &g.edges {
        eprintln!("{:?}-{:?} {:?}", e.from, e.to, e.polyline_m);
    }
    let settings = ClaimSettings::default();
    assert_eq!(boundary_edges(&g, &settings).len(), 4);
    assert_eq!(junctions(&g).len(), 2);
    assert_eq!(weak_meet_points(&g, &settings).len(), 2);
}
