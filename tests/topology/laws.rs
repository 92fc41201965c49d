//! The laws every skeleton graph obeys, checked on every golden skeleton and on random grids.

use std::collections::VecDeque;
use std::path::Path;

use proptest::prelude::*;
use thinmap::geom::RasterFrame;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::{thin_reference, BitGrid};
use thinmap::topology::{extract_graph, ClearanceMap, Graph, NodeKind, POLYLINE_TOLERANCE_CELLS};

pub const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/golden/thinning");

pub fn frame_of(grid: &BitGrid, resolution_m: f64) -> RasterFrame {
    RasterFrame {
        width: grid.width(),
        height: grid.height(),
        resolution_m,
        origin_m: [0.0, 0.0],
    }
}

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

/// 8-connected components of the set cells.
pub fn components_8(grid: &BitGrid) -> usize {
    flood_count(grid.width(), grid.height(), |c, r| grid.get(c, r), true).0
}

/// 4-connected components of the unset cells that do not touch the border.
pub fn holes(grid: &BitGrid) -> usize {
    let (all, touching) = flood_count(grid.width(), grid.height(), |c, r| !grid.get(c, r), false);
    all - touching
}

/// (components, components touching the border) of the cells where `inside`.
fn flood_count(
    width: usize,
    height: usize,
    inside: impl Fn(usize, usize) -> bool,
    eight: bool,
) -> (usize, usize) {
    let mut seen = vec![false; width * height];
    let (mut count, mut touching) = (0, 0);
    for start in 0..width * height {
        if seen[start] || !inside(start % width, start / width) {
            continue;
        }
        count += 1;
        let mut border = false;
        seen[start] = true;
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            let (c, r) = ((i % width) as isize, (i / width) as isize);
            border |= c == 0 || r == 0 || c + 1 == width as isize || r + 1 == height as isize;
            for dr in -1..=1isize {
                for dc in -1..=1isize {
                    if (dc == 0 && dr == 0) || (!eight && dc != 0 && dr != 0) {
                        continue;
                    }
                    let (nc, nr) = (c + dc, r + dr);
                    if nc < 0 || nr < 0 || nc >= width as isize || nr >= height as isize {
                        continue;
                    }
                    let j = nr as usize * width + nc as usize;
                    if !seen[j] && inside(nc as usize, nr as usize) {
                        seen[j] = true;
                        queue.push_back(j);
                    }
                }
            }
        }
        touching += border as usize;
    }
    (count, touching)
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length_sq = dx * dx + dy * dy;
    let t = if length_sq > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Checks every law; the error says which failed.
pub fn check_laws(skeleton: &BitGrid, graph: &Graph) -> Result<(), String> {
    let mut owners = vec![0u32; skeleton.width() * skeleton.height()];
    let cells = graph
        .nodes
        .iter()
        .flat_map(|n| &n.cells)
        .chain(graph.edges.iter().flat_map(|e| &e.cells));
    for cell in cells {
        if !skeleton.get(cell.col(), cell.row()) {
            return Err(format!("{cell:?} is in the graph but not the skeleton"));
        }
        owners[cell.row() * skeleton.width() + cell.col()] += 1;
    }
    for (col, row) in skeleton.iter_ones() {
        let n = owners[row * skeleton.width() + col];
        if n != 1 {
            return Err(format!("cell ({col}, {row}) belongs to {n} nodes or edges"));
        }
    }
    let (c8, h) = (components_8(skeleton), holes(skeleton));
    if graph.component_count() != c8 {
        return Err(format!(
            "{} graph components, {c8} skeleton components",
            graph.component_count()
        ));
    }
    if graph.cycle_rank() != h {
        return Err(format!("cycle rank {}, {h} holes", graph.cycle_rank()));
    }
    for (node, degree) in graph.nodes.iter().zip(graph.degrees()) {
        let fits = match node.kind {
            NodeKind::Isolated => degree == 0,
            NodeKind::End => degree == 1,
            NodeKind::Ring => degree == 2,
            NodeKind::Junction => degree >= 3,
        };
        if !fits {
            return Err(format!(
                "{:?} node {} has degree {degree}",
                node.kind, node.id.0
            ));
        }
    }
    for edge in &graph.edges {
        let (from, to) = (
            &graph.nodes[edge.from.0 as usize],
            &graph.nodes[edge.to.0 as usize],
        );
        let line = &edge.polyline_m;
        if line.first() != Some(&from.position_m) || line.last() != Some(&to.position_m) {
            return Err(format!(
                "edge {} polyline does not end at its nodes",
                edge.id.0
            ));
        }
        if edge.min_clearance_m > edge.mean_clearance_m + 1e-12 || edge.length_m < 0.0 {
            return Err(format!("edge {} has inconsistent measures", edge.id.0));
        }
        // Douglas-Peucker keeps every cell within its tolerance of the simplified line.
        let tolerance_m = POLYLINE_TOLERANCE_CELLS * graph.frame.resolution_m + 1e-9;
        for cell in &edge.cells {
            let p = graph.frame.cell_center_in_world(cell.col(), cell.row());
            let near = line
                .windows(2)
                .any(|w| distance_to_segment(p, w[0], w[1]) <= tolerance_m);
            if !near && line.len() > 1 {
                return Err(format!(
                    "edge {}: {cell:?} strays from its polyline",
                    edge.id.0
                ));
            }
        }
    }
    Ok(())
}

fn golden_cases() -> Vec<(String, BitGrid, BitGrid)> {
    let mut names: Vec<_> = std::fs::read_dir(GOLDEN)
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
                read_pgm(&Path::new(GOLDEN).join(format!("{name}.{ext}.pgm")))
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
