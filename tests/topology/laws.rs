//! The laws every skeleton graph obeys, checked on every golden skeleton and on random grids.

use std::path::PathBuf;

use proptest::prelude::*;
use thinmap::geom::RasterFrame;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::{thin_reference, BitGrid};
use thinmap::topology::{extract_graph, ClearanceMap, Graph, NodeKind};

/// A file of the golden thinning cases, `../shared/golden/thinning/NAME` (the folder for "").
pub fn golden(name: &str) -> PathBuf {
    crate::shared_path(&format!("golden/thinning/{name}"))
}

pub fn frame_of(grid: &BitGrid, resolution_m: f64) -> RasterFrame {
    RasterFrame {
        width: grid.width(),
        height: grid.height(),
        resolution_m,
        origin_m: [0.0, 0.0],
    }
}

pub use super::graph_laws::{check_laws, components_8, holes};

/// The graph of `skeleton`, clearance to the cells that are not `free`.
pub fn graph_of(skeleton: &BitGrid, free: &BitGrid) -> Graph {
    let obstacles = BitGrid::from_fn(free.width(), free.height(), |c, r| !free.get(c, r));
    let frame = frame_of(skeleton, 0.05);
    extract_graph(
        skeleton,
        &frame,
        &ClearanceMap::from_obstacles(&obstacles, 0.05),
    )
}

fn golden_cases() -> Vec<(String, BitGrid, BitGrid)> {
    let mut names: Vec<_> = std::fs::read_dir(golden(""))
        .expect("the golden folder ../shared/golden/thinning")
        .filter_map(|e| {
            let name = e.ok()?.file_name().to_string_lossy().into_owned();
            name.strip_suffix(".zs.pgm").map(str::to_owned)
        })
        .collect();
    names.sort();
    assert!(
        names.len() >= 20,
        "expected the golden cases, found {names:?}"
    );
    names
        .into_iter()
        .map(|name| {
            let read = |ext: &str| {
                read_pgm(&golden(&format!("{name}.{ext}.pgm")))
                    .unwrap()
                    .threshold(128)
            };
            let (free, skeleton) = (read("in"), read("zs"));
            (name, free, skeleton)
        })
        .collect()
}

#[test]
fn every_golden_skeleton_obeys_the_laws() {
    for (name, free, skeleton) in golden_cases() {
        let graph = graph_of(&skeleton, &free);
        check_laws(&skeleton, &graph).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn graphs_are_deterministic_and_ids_follow_the_raster() {
    let (_, free, skeleton) = golden_cases()
        .into_iter()
        .find(|(name, ..)| name == "office_200")
        .unwrap();
    let graph = graph_of(&skeleton, &free);
    assert_eq!(graph, graph_of(&skeleton, &free));
    assert!(graph
        .nodes
        .windows(2)
        .all(|w| w[0].cells[0] < w[1].cells[0]));
    assert!(graph.edges.iter().all(|e| e.from <= e.to));
    assert!(
        graph.count_kind(NodeKind::Junction) > 5,
        "office_200 has junctions"
    );
}

fn random_grid() -> impl Strategy<Value = BitGrid> {
    (1usize..24, 1usize..24, 0.2f64..0.8).prop_flat_map(|(w, h, density)| {
        proptest::collection::vec(proptest::bool::weighted(density), w * h)
            .prop_map(move |bits| BitGrid::from_fn(w, h, |c, r| bits[r * w + c]))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn skeletons_of_random_grids_obey_the_laws(free in random_grid()) {
        let skeleton = thin_reference(&free);
        let graph = graph_of(&skeleton, &free);
        prop_assert_eq!(check_laws(&skeleton, &graph), Ok(()));
    }

    /// The construction does not rely on thinning: any raster obeys the laws, clumps and all.
    #[test]
    fn any_raster_obeys_the_laws(grid in random_grid()) {
        let graph = graph_of(&grid, &grid);
        prop_assert_eq!(check_laws(&grid, &graph), Ok(()));
    }
}
