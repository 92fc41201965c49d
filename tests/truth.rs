//! Integration tests: truth (the GVG of true segments, the grid GVD, the claim metrics, pruning).

mod baselines;
mod goldens;
mod metrics;

use std::path::PathBuf;

use thinmap::geom::RasterFrame;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::BitGrid;
use thinmap::topology::{extract_graph, ClearanceMap, Graph};
use thinmap::world::{Solid, SolidKind, World};

pub const CELL_M: f64 = 0.05;
/// The goldens have no scale of their own: 0.1 m cells make corridor_indents a corridor 2 m wide.
pub const GOLDEN_CELL_M: f64 = 0.1;

pub fn frame_of(grid: &BitGrid) -> RasterFrame {
    RasterFrame {
        width: grid.width(),
        height: grid.height(),
        resolution_m: CELL_M,
        origin_m: [0.0, 0.0],
    }
}

pub fn complement(grid: &BitGrid) -> BitGrid {
    BitGrid::from_fn(grid.width(), grid.height(), |c, r| !grid.get(c, r))
}

/// A golden image's set cells (`NAME.in.pgm`: free space; `NAME.zs.pgm`: OpenCV's skeleton).
pub fn golden(name: &str) -> BitGrid {
    read_pgm(&crate::shared_path(&format!("golden/thinning/{name}")))
        .unwrap()
        .threshold(128)
}

/// The graph of `skeleton`, clearance to the cells that are not `free`.
pub fn skeleton_graph(skeleton: &BitGrid, free: &BitGrid) -> Graph {
    let frame = golden_frame(skeleton);
    extract_graph(
        skeleton,
        &frame,
        &ClearanceMap::from_obstacles(&complement(free), GOLDEN_CELL_M),
    )
}

pub fn golden_frame(grid: &BitGrid) -> RasterFrame {
    RasterFrame {
        resolution_m: GOLDEN_CELL_M,
        ..frame_of(grid)
    }
}

/// A world of axis-aligned boxes given as (x0, y0, x1, y1).
pub fn boxes(rects: &[[f64; 4]]) -> World {
    let solids = rects
        .iter()
        .map(|r| {
            let ring = vec![[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]];
            Solid::polygon(String::new(), SolidKind::Box, ring)
        })
        .collect();
    World::new(PathBuf::from("test"), solids, Vec::new())
}

/// A room of free space [0, w] × [0, h] inside walls 0.2 m thick.
pub fn room(w: f64, h: f64) -> World {
    boxes(&[
        [-0.2, -0.2, w + 0.2, 0.0],
        [-0.2, h, w + 0.2, h + 0.2],
        [-0.2, 0.0, 0.0, h],
        [w, 0.0, w + 0.2, h],
    ])
}

/// A frame of `CELL_M` cells covering [x0, x1] × [y0, y1].
pub fn frame_over(x0: f64, y0: f64, x1: f64, y1: f64) -> RasterFrame {
    RasterFrame {
        width: ((x1 - x0) / CELL_M).round() as usize,
        height: ((y1 - y0) / CELL_M).round() as usize,
        resolution_m: CELL_M,
        origin_m: [x0, y0],
    }
}
