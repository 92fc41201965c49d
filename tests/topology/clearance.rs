//! Clearance: the exact distance transform against brute force.

use proptest::prelude::*;
use thinmap::thinning::BitGrid;
use thinmap::topology::{ClearanceMap, ColumnClearance};

fn brute_force(obstacles: &BitGrid, col: usize, row: usize) -> Option<u64> {
    obstacles
        .iter_ones()
        .map(|(c, r)| {
            let (dc, dr) = (c.abs_diff(col) as u64, r.abs_diff(row) as u64);
            dc * dc + dr * dr
        })
        .min()
}

#[test]
fn distances_are_centre_to_centre_in_metres() {
    let obstacles = BitGrid::from_ascii(
        "
        #....
        .....
        .....
        ",
        "#",
    );
    let map = ClearanceMap::from_obstacles(&obstacles, 0.1);
    assert_eq!(map.clearance_m(0, 0), 0.0);
    assert!((map.clearance_m(1, 0) - 0.1).abs() < 1e-12);
    assert!((map.clearance_m(4, 2) - 0.1 * 20f64.sqrt()).abs() < 1e-12);
    assert!(map.clearance_m(5, 0).is_nan(), "outside the raster");
}

#[test]
fn no_obstacle_means_infinite_clearance() {
    let map = ClearanceMap::from_obstacles(&BitGrid::new(3, 2), 1.0);
    assert_eq!(map.clearance_m(2, 1), f64::INFINITY);
    assert_eq!(map.distance_sq_cells(2, 1), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn equals_brute_force(
        (w, h, bits) in (1usize..40, 1usize..40, 0.0f64..0.3).prop_flat_map(|(w, h, p)| {
            (Just(w), Just(h), proptest::collection::vec(proptest::bool::weighted(p), w * h))
        })
    ) {
        let obstacles = BitGrid::from_fn(w, h, |c, r| bits[r * w + c]);
        let map = ClearanceMap::from_obstacles(&obstacles, 0.05);
        for row in 0..h {
            for col in 0..w {
                prop_assert_eq!(map.distance_sq_cells(col, row), brute_force(&obstacles, col, row));
            }
        }
    }

    /// The per-cell second pass reads what the whole transform does, out of the raster too.
    #[test]
    fn column_clearance_equals_brute_force(
        (w, h, bits) in (1usize..40, 1usize..40, 0.0f64..0.3).prop_flat_map(|(w, h, p)| {
            (Just(w), Just(h), proptest::collection::vec(proptest::bool::weighted(p), w * h))
        })
    ) {
        let obstacles = BitGrid::from_fn(w, h, |c, r| bits[r * w + c]);
        let lazy = ColumnClearance::from_obstacles(&obstacles);
        for row in 0..h {
            for col in 0..w {
                prop_assert_eq!(lazy.distance_sq_cells(col, row), brute_force(&obstacles, col, row));
            }
        }
        prop_assert_eq!(lazy.distance_sq_cells(w, 0), None);
        prop_assert_eq!(lazy.distance_sq_cells(0, h), None);
    }
}
