//! Rooms and doors of a finished map, from its skeleton (Voronoi segmentation in the manner of
//! Thrun & Bücken 1996): [`find_doors`] puts a door where an edge is narrowest, a doorway's
//! width and narrower than the spaces it joins; [`label_rooms`] cuts the free space along the
//! doors and labels what is left; [`score_segmentation`] is the room segmentation benchmark's
//! recall and precision. Nothing here writes back to the map.

mod doors;
mod output;
mod score;
mod segment;

pub use doors::{find_doors, Door};
pub use output::{label_png, overlay_png, RoomsJson};
pub use score::{score_segmentation, truth_rooms, SegmentationScore, SMALLEST_COUNTED_PX};
pub use segment::label_rooms;
// Defined beside the mapping settings that switch this stage on, which sit layers below.
pub use crate::mapping::RoomSettings;

use serde::Serialize;

use crate::geom::RasterFrame;
use crate::thinning::BitGrid;
use crate::topology::{graph_of_free_space, ClearanceMap};
use crate::truth::{grid_gvd, TruthError};

/// Which graph the doors are found on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RoomGraph {
    Thinning,
    GridGvd,
}

impl RoomGraph {
    pub fn name(self) -> &'static str {
        match self {
            Self::Thinning => "thinning",
            Self::GridGvd => "grid_gvd",
        }
    }
}

/// A map's rooms: a label a cell (image order, 0 for none) and the doors between them.
#[derive(Clone, Debug, PartialEq)]
pub struct Rooms {
    pub frame: RasterFrame,
    pub labels: Vec<u32>,
    pub count: usize,
    pub doors: Vec<Door>,
}

/// Rooms of the free space, clearance measured to the occupied cells.
pub fn segment_rooms(
    free: &BitGrid,
    occupied: &BitGrid,
    frame: &RasterFrame,
    graph: RoomGraph,
    settings: &RoomSettings,
) -> Result<Rooms, TruthError> {
    let clearance = ClearanceMap::from_obstacles(occupied, frame.resolution_m);
    let graph = match graph {
        RoomGraph::Thinning => graph_of_free_space(free, occupied, frame).graph,
        RoomGraph::GridGvd => {
            let mut obstacles = free.clone();
            obstacles.invert();
            grid_gvd(&obstacles, frame)?.graph
        }
    };
    let doors = find_doors(&graph, &clearance, occupied, frame, settings);
    let cell_m2 = frame.resolution_m * frame.resolution_m;
    let min_cells = (settings.min_room_m2 / cell_m2).ceil() as usize;
    let (labels, count) = label_rooms(free, &doors, frame, min_cells);
    // A cut that the free space goes round (between two chairs, or a desk and a wall), or whose
    // side was too small to be a room, joins no two rooms: it is no door.
    let mut doors = doors;
    doors.retain(|door| {
        let [a, b] = segment::door_sides(&labels, frame, door);
        a != 0 && b != 0 && a != b
    });
    Ok(Rooms {
        frame: *frame,
        labels,
        count,
        doors,
    })
}
