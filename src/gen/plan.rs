//! The generator's truth: what a generated floor is made of, in world metres.
//!
//! Rectangles are `[min x, min y, max x, max y]` between wall centre lines; free space is
//! smaller by half a wall's thickness on each walled side.

use serde::Serialize;

/// Which way a corridor runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Axis {
    /// Along x.
    Horizontal,
    /// Along y.
    Vertical,
}

/// A corridor: a straight stretch of free space with its centre line.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Corridor {
    pub axis: Axis,
    pub rect_m: [f64; 4],
    /// The centre line's two ends.
    pub centre_line_m: [[f64; 2]; 2],
}

/// A room: a rectangle off one corridor, entered by its doors.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Room {
    pub rect_m: [f64; 4],
    /// The corridor its doors open onto (index into [`FloorPlan::corridors`]).
    pub corridor: usize,
    /// Its doors (indices into [`FloorPlan::doors`]), one or two.
    pub doors: Vec<usize>,
}

/// A door: a gap in the wall between a room and its corridor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Door {
    pub room: usize,
    pub corridor: usize,
    /// The gap's middle, on the wall's centre line.
    pub center_m: [f64; 2],
    /// Free width of the gap, metres.
    pub width_m: f64,
    /// Unit vector from the corridor into the room.
    pub into_room: [f64; 2],
}

/// An indent (the paper's Fig. 7): a rectangular recess in a corridor wall.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Indent {
    pub corridor: usize,
    /// The middle of its mouth, on the corridor-side face of the wall.
    pub mouth_center_m: [f64; 2],
    /// How far the free space reaches past the wall's face, metres.
    pub depth_m: f64,
    /// Free width between its side walls' faces, metres.
    pub width_m: f64,
    /// Unit vector from the corridor into the recess.
    pub into_wall: [f64; 2],
}

/// What makes a node of the corridor graph a junction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum JunctionKind {
    /// Corridors meet (a T or a crossing).
    Corridors,
    /// A door's branch leaves a corridor's centre line.
    Door,
}

/// A node of degree ≥ 3 that a skeleton of the free space should have: on corridor centre lines
/// where corridors meet or a door opens. Indents make none (that is the point of Fig. 7); rooms'
/// furniture and pillars make their own, which are not listed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Junction {
    pub point_m: [f64; 2],
    pub kind: JunctionKind,
    /// Edges meeting there in the corridor graph.
    pub degree: usize,
}

/// A piece of furniture: an axis-aligned box.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Furniture {
    pub name: String,
    pub room: usize,
    pub center_m: [f64; 2],
    pub size_m: [f64; 2],
}

/// A pillar: a disc.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pillar {
    pub name: String,
    pub room: usize,
    pub center_m: [f64; 2],
    pub radius_m: f64,
}

/// A wall: a polyline of axis-aligned pieces with mitred right-angle joints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Wall {
    pub name: String,
    pub points_m: Vec<[f64; 2]>,
    pub thickness_m: f64,
    pub closed: bool,
}

/// A generated office floor and its truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloorPlan {
    pub seed: u64,
    /// Width and height, metres; the outer wall's centre line is the rectangle [0, w] × [0, h].
    pub size_m: [f64; 2],
    pub walls: Vec<Wall>,
    pub corridors: Vec<Corridor>,
    pub rooms: Vec<Room>,
    pub doors: Vec<Door>,
    pub indents: Vec<Indent>,
    pub junctions: Vec<Junction>,
    pub furniture: Vec<Furniture>,
    pub pillars: Vec<Pillar>,
    /// The robot's start: x, y (metres) and heading (radians), on a corridor's centre line.
    pub start: [f64; 3],
    /// Waypoints through every room, from the start, along corridor centre lines and through
    /// doors; consecutive waypoints are joined by straight segments in free space.
    pub tour_m: Vec<[f64; 2]>,
    /// For each room, the index of the first tour waypoint inside it.
    pub room_visits: Vec<usize>,
}

impl FloorPlan {
    /// Length of the tour from the start, metres.
    pub fn tour_length_m(&self) -> f64 {
        let mut at = [self.start[0], self.start[1]];
        let mut total = 0.0;
        for p in &self.tour_m {
            total += (p[0] - at[0]).hypot(p[1] - at[1]);
            at = *p;
        }
        total
    }
}
