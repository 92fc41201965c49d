//! An arbitrary small grid (first two bytes: width and height, 1 to 40; then one bit per cell,
//! row-major): the word-parallel Thinner equals the cell-by-cell reference, thinning a skeleton
//! changes nothing, and the extracted graph obeys the laws.
#![no_main]

// The same laws the tests check, from the one file that states them.
#[path = "../../tests/topology/graph_laws.rs"]
mod laws;

use libfuzzer_sys::fuzz_target;
use thinmap::geom::RasterFrame;
use thinmap::thinning::{thin_reference, BitGrid, Thinner};
use thinmap::topology::{extract_graph, ClearanceMap};

fuzz_target!(|data: &[u8]| {
    let [w, h, bits @ ..] = data else {
        return;
    };
    let (width, height) = (usize::from(w % 40) + 1, usize::from(h % 40) + 1);
    let bit = |i: usize| bits.get(i / 8).is_some_and(|b| b >> (i % 8) & 1 == 1);
    let free = BitGrid::from_fn(width, height, |c, r| bit(r * width + c));

    let mut skeleton = free.clone();
    let mut thinner = Thinner::new();
    thinner.thin_in_place(&mut skeleton);
    let reference = thin_reference(&free);
    assert_eq!(
        skeleton.to_ascii('#', '.'),
        reference.to_ascii('#', '.'),
        "Thinner and thin_reference differ on\n{}",
        free.to_ascii('#', '.')
    );
    let mut again = skeleton.clone();
    thinner.thin_in_place(&mut again);
    assert_eq!(
        again.to_ascii('#', '.'),
        skeleton.to_ascii('#', '.'),
        "thinning is not idempotent on\n{}",
        free.to_ascii('#', '.')
    );

    let obstacles = BitGrid::from_fn(width, height, |c, r| !free.get(c, r));
    let frame = RasterFrame {
        width,
        height,
        resolution_m: 0.05,
        origin_m: [0.0, 0.0],
    };
    let graph = extract_graph(
        &skeleton,
        &frame,
        &ClearanceMap::from_obstacles(&obstacles, 0.05),
    );
    if let Err(law) = laws::check_laws(&skeleton, &graph) {
        panic!("{law} on the skeleton\n{}", skeleton.to_ascii('#', '.'));
    }
});
