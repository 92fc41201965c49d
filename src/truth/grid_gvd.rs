//! The GVD of an occupancy grid: brushfire from the obstacle cells with nearest-obstacle labels,
//! as dynamicvoronoi (Lau, Sprunk and Burgard) does, and no pruning. For real data, where no true
//! geometry exists.
//!
//! Brushfire: every free cell gets the obstacle cell nearest to it, propagated from the obstacles
//! outwards in order of squared distance (dynamicvoronoi's propagation: a cell takes the obstacle
//! of the neighbour it was reached from when that is nearer than what it has). A cell is on the
//! GVD where it and an 8-neighbour have nearest obstacle cells that are not themselves neighbours
//! (dynamicvoronoi's test: two different stretches of wall), and of the two it is the one nearer
//! the bisector: its distance to the other's obstacle exceeds its own by less ("stability"), ties
//! going to the first cell in row-major order so that a bisector between two rows of cells takes
//! one row, not two. A diagonal bisector is still a staircase two cells thick, which is then
//! thinned as dynamicvoronoi thins its diagram: cells are deleted one at a time, in row-major
//! order and until nothing changes, where that keeps 8-connectivity (Yokoi's connectivity number
//! is 1) and the cell is no end (an end has one neighbour, or two that touch: a staircase's tip). So no branch is removed; a
//! parallel thinning (Zhang-Suen) would erase two-cell-thick diagonals altogether.
//!
//! Obstacles are told apart by their nearest cells, not by connected components of occupied
//! cells: a room's walls are one component, and labels by component would give it no GVD at all,
//! where the medial axis (and dynamicvoronoi) has the room's diagonals and spine. Unlike
//! dynamicvoronoi, cells right next to a wall may be on the GVD (no `sqdist > 1` or `> 2` rules),
//! so its branches run into corners as the GVG's do, ending at clearance one cell: boundary edges.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::TruthError;
use crate::geom::{raster_step, RasterFrame};
use crate::thinning::BitGrid;
use crate::topology::{extract_graph, ClearanceMap, Graph};

/// The GVD cells, the clearance they were measured with, and their graph.
#[derive(Clone, Debug)]
pub struct GridGvd {
    pub gvd: BitGrid,
    pub clearance: ClearanceMap,
    pub graph: Graph,
}

const NONE: u32 = u32::MAX;

/// The GVD of the free cells of `frame` (those not in `obstacles`) and its graph, clearance to
/// the obstacle cells (see the module doc).
pub fn grid_gvd(obstacles: &BitGrid, frame: &RasterFrame) -> Result<GridGvd, TruthError> {
    let (width, height) = (obstacles.width(), obstacles.height());
    if (width, height) != (frame.width, frame.height) {
        return Err(TruthError::RasterSize {
            what: "obstacle",
            width,
            height,
            expected_width: frame.width,
            expected_height: frame.height,
        });
    }
    let nearest = brushfire(obstacles);
    let mut gvd = BitGrid::new(width, height);
    let at = |col: usize, row: usize| nearest[row * width + col];
    let sq = |c: (usize, usize), o: u32| {
        let (oc, or) = ((o as usize) % width, (o as usize) / width);
        let (dc, dr) = (c.0.abs_diff(oc) as u64, c.1.abs_diff(or) as u64);
        dc * dc + dr * dr
    };
    for row in 0..height {
        for col in 0..width {
            let own = at(col, row);
            if own == NONE || obstacles.get(col, row) {
                continue;
            }
            // Each unordered pair once: the neighbours after this cell in row-major order.
            for (dc, dr) in [(1isize, 0isize), (-1, 1), (0, 1), (1, 1)] {
                let (Some(nc), Some(nr)) = (col.checked_add_signed(dc), row.checked_add_signed(dr))
                else {
                    continue;
                };
                if nc >= width || nr >= height || obstacles.get(nc, nr) {
                    continue;
                }
                let other = at(nc, nr);
                if other == NONE || adjacent(own, other, width) {
                    continue;
                }
                let (d_own, d_other) = (sq((col, row), own), sq((nc, nr), other));
                // How much farther each cell is from the other's obstacle than from its own.
                let stability_own = sq((col, row), other) as i64 - d_own as i64;
                let stability_other = sq((nc, nr), own) as i64 - d_other as i64;
                if stability_own < 0 || stability_other < 0 {
                    continue;
                }
                if stability_own <= stability_other {
                    gvd.set(col, row, true);
                } else {
                    gvd.set(nc, nr, true);
                }
            }
        }
    }
    thin_sequentially(&mut gvd);
    let clearance = ClearanceMap::from_obstacles(obstacles, frame.resolution_m);
    let graph = extract_graph(&gvd, frame, &clearance);
    Ok(GridGvd {
        gvd,
        clearance,
        graph,
    })
}

/// Whether two cell indices are the same cell or 8-neighbours.
fn adjacent(a: u32, b: u32, width: usize) -> bool {
    let (a, b) = (a as usize, b as usize);
    (a % width).abs_diff(b % width) <= 1 && (a / width).abs_diff(b / width) <= 1
}

/// Every cell's nearest obstacle cell as a row-major index (`NONE` without obstacles).
fn brushfire(obstacles: &BitGrid) -> Vec<u32> {
    let (width, height) = (obstacles.width(), obstacles.height());
    let mut nearest = vec![NONE; width * height];
    let mut distance_sq = vec![u64::MAX; width * height];
    let mut queue = BinaryHeap::new();
    for (col, row) in obstacles.iter_ones() {
        let i = row * width + col;
        nearest[i] = i as u32;
        distance_sq[i] = 0;
        queue.push(Reverse((0u64, i as u32)));
    }
    while let Some(Reverse((d, i))) = queue.pop() {
        let i = i as usize;
        if d > distance_sq[i] {
            continue;
        }
        let (col, row) = (i % width, i / width);
        let obstacle = nearest[i] as usize;
        let (oc, or) = (obstacle % width, obstacle / width);
        for dr in -1isize..=1 {
            for dc in -1isize..=1 {
                let (Some(nc), Some(nr)) = (col.checked_add_signed(dc), row.checked_add_signed(dr))
                else {
                    continue;
                };
                if nc >= width || nr >= height {
                    continue;
                }
                let j = nr * width + nc;
                let (ddc, ddr) = (nc.abs_diff(oc) as u64, nr.abs_diff(or) as u64);
                let candidate = ddc * ddc + ddr * ddr;
                if candidate < distance_sq[j] {
                    distance_sq[j] = candidate;
                    nearest[j] = obstacle as u32;
                    queue.push(Reverse((candidate, j as u32)));
                }
            }
        }
    }
    nearest
}

/// Sequential thinning of a thin set to one cell's width (see the module doc).
fn thin_sequentially(grid: &mut BitGrid) {
    // Neighbours counter-clockwise from east (E, NE, N, NW, W, SW, S, SE), as Yokoi's
    // connectivity number counts them: the table's north-first clockwise order run backwards.
    let ring: [(isize, isize); 8] = std::array::from_fn(|k| raster_step((10 - k) % 8));
    loop {
        let mut changed = false;
        let cells: Vec<(usize, usize)> = grid.iter_ones().collect();
        for (col, row) in cells {
            let x = ring.map(|(dc, dr)| grid.get_signed(col as isize + dc, row as isize + dr));
            let neighbours: Vec<usize> = (0..8).filter(|&k| x[k]).collect();
            // An end: one neighbour, or two that touch each other (the tip of a staircase).
            let tip = match neighbours[..] {
                [_] => true,
                [a, b] => {
                    let (pa, pb) = (ring[a], ring[b]);
                    (pa.0 - pb.0).abs() <= 1 && (pa.1 - pb.1).abs() <= 1
                }
                _ => false,
            };
            if neighbours.is_empty() || tip {
                continue;
            }
            let empty = |k: usize| !x[k % 8];
            let yokoi: usize = [0, 2, 4, 6]
                .iter()
                .map(|&k| {
                    usize::from(empty(k)) - usize::from(empty(k) && empty(k + 1) && empty(k + 2))
                })
                .sum();
            if yokoi == 1 {
                grid.set(col, row, false);
                changed = true;
            }
        }
        if !changed {
            return;
        }
    }
}
