//! The laws every skeleton graph obeys: every skeleton cell in exactly one node or edge, graph
//! components equal to the skeleton's 8-components, cycle rank equal to its holes. Shared by the
//! tests (`laws.rs`) and the fuzz target `thin_graph`, which includes this file by path: it may
//! use only `std` and `thinmap`.

use std::collections::VecDeque;

use thinmap::geom::point_segment_distance;
use thinmap::thinning::BitGrid;
use thinmap::topology::{Graph, NodeKind, POLYLINE_TOLERANCE_CELLS};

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
                .any(|w| point_segment_distance(p, w[0], w[1]) <= tolerance_m);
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
