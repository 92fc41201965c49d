//! Doors: on each edge of a graph, the points where its clearance is least within a door's
//! width either way, when that is a doorway's width and narrower than the spaces the edge
//! joins on both sides (Thrun & Bücken's critical points).

use serde::Serialize;

use super::RoomSettings;
use crate::geom::RasterFrame;
use crate::thinning::BitGrid;
use crate::topology::{ClearanceMap, Graph};

/// A door: the segment across free space through its point, between the two nearest occupied
/// cells on either side.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Door {
    /// Centres of the two occupied cells it runs between (m).
    pub ends_m: [[f64; 2]; 2],
    /// The free gap between them (m): their distance less one cell.
    pub width_m: f64,
    /// The skeleton point the door is at (m).
    pub at_m: [f64; 2],
    /// The graph's edge it cuts.
    pub edge: u32,
}

pub fn find_doors(
    graph: &Graph,
    clearance: &ClearanceMap,
    occupied: &BitGrid,
    frame: &RasterFrame,
    settings: &RoomSettings,
) -> Vec<Door> {
    let degrees = graph.degrees();
    let clearances: Vec<Vec<f64>> = (graph.edges.iter())
        .map(|edge| {
            (edge.cells.iter())
                .map(|c| clearance.clearance_m(c.col(), c.row()))
                .collect()
        })
        .collect();
    let widest: Vec<f64> = (clearances.iter())
        .map(|along| along.iter().copied().fold(0.0, f64::max))
        .collect();
    let mut met_by = vec![Vec::new(); graph.nodes.len()];
    for (e, edge) in graph.edges.iter().enumerate() {
        met_by[edge.from.0 as usize].push(e);
        met_by[edge.to.0 as usize].push(e);
    }
    let mut doors = Vec::new();
    for (e, edge) in graph.edges.iter().enumerate() {
        let along = &clearances[e];
        let node = |id: crate::topology::NodeId| &graph.nodes[id.0 as usize];
        // An end point is no space: a branch into a corner narrows to nothing. Past a
        // junction the space goes on along the other edges that meet there: a door right at
        // a junction (a doorway onto a wall end, or a narrow hall) opens onto their rooms.
        let space_at = |id: crate::topology::NodeId| match degrees[id.0 as usize] {
            1 => 0.0,
            _ => (met_by[id.0 as usize].iter())
                .filter(|&&other| other != e)
                .map(|&other| widest[other])
                .fold(node(id).clearance_m, f64::max),
        };
        let reach = (settings.door_max_m / frame.resolution_m).ceil() as usize;
        // Minima within a door's width of each other are one narrowing (a doorway through a
        // thick wall reads alike at both faces): the first is its door.
        let mut last_door: Option<usize> = None;
        for i in narrowest_points(along, reach) {
            if last_door.is_some_and(|at| i - at <= reach) {
                continue;
            }
            let before = along[..i]
                .iter()
                .copied()
                .fold(space_at(edge.from), f64::max);
            let after = along[i + 1..]
                .iter()
                .copied()
                .fold(space_at(edge.to), f64::max);
            if along[i] > settings.narrower_ratio * before.min(after) {
                continue;
            }
            let cell = edge.cells[i];
            let at = (cell.col(), cell.row());
            let Some(ends) = door_ends(occupied, at, along[i], frame) else {
                continue;
            };
            let ends_m = ends.map(|(c, r)| frame.cell_center_in_world(c, r));
            let width_m = distance(ends_m[0], ends_m[1]) - frame.resolution_m;
            if (settings.door_min_m..=settings.door_max_m).contains(&width_m) {
                last_door = Some(i);
                doors.push(Door {
                    ends_m,
                    width_m,
                    at_m: frame.cell_center_in_world(cell.col(), cell.row()),
                    edge: edge.id.0,
                });
            }
        }
    }
    doors
}

/// The local minima of `values`: the middle of each run of equal values that no value within
/// `reach` of it on either side undercuts, runs at the ends of `values` included.
fn narrowest_points(values: &[f64], reach: usize) -> Vec<usize> {
    let mut points = Vec::new();
    let mut start = 0;
    while start < values.len() {
        let run = values[start..]
            .iter()
            .take_while(|&&v| v == values[start])
            .count();
        let (lo, hi) = (
            start.saturating_sub(reach),
            (start + run + reach).min(values.len()),
        );
        if values[lo..hi].iter().all(|&v| v >= values[start]) {
            points.push(start + run / 2);
        }
        start += run;
    }
    points
}

/// The nearest occupied cell to `at`, and the nearest one on the other side of `at` (its
/// direction more than 90° from the first's).
fn door_ends(
    occupied: &BitGrid,
    at: (usize, usize),
    clearance_m: f64,
    frame: &RasterFrame,
) -> Option<[(usize, usize); 2]> {
    let reach = (clearance_m / frame.resolution_m).ceil() as isize * 2 + 2;
    let (c0, r0) = (at.0 as isize, at.1 as isize);
    let mut cells: Vec<(isize, isize, isize)> = Vec::new();
    for dr in -reach..=reach {
        for dc in -reach..=reach {
            let (c, r) = (c0 + dc, r0 + dr);
            let inside =
                c >= 0 && r >= 0 && (c as usize) < frame.width && (r as usize) < frame.height;
            if inside && occupied.get(c as usize, r as usize) {
                cells.push((dc * dc + dr * dr, dc, dr));
            }
        }
    }
    cells.sort_unstable();
    let &(_, ac, ar) = cells.first()?;
    let &(_, bc, br) = cells.iter().find(|&&(_, c, r)| c * ac + r * ar < 0)?;
    let cell = |dc: isize, dr: isize| ((c0 + dc) as usize, (r0 + dr) as usize);
    Some([cell(ac, ar), cell(bc, br)])
}

pub(super) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
