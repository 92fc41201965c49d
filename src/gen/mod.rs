//! Procedural office floors with their truth: rooms along corridors joined into rings, doors,
//! indents of known depth in the corridor walls (the paper's Fig. 7), furniture and pillars,
//! and a tour through every room for a scenario to drive.
//!
//! [`FloorPlan::generate`] makes a [`FloorPlan`] from validated [`GenSettings`] and a seed;
//! [`FloorPlan::world_ron`] and [`FloorPlan::scenario_ron`] write it as files that load through
//! [`crate::world`] and [`crate::scenario`].

mod error;
mod furnish;
mod generate;
mod indent;
mod layout;
mod plan;
mod ron_text;
mod rooms;
mod settings;
mod tour;
mod walls;

pub use error::GenError;
pub use plan::{
    Axis, Corridor, Door, FloorPlan, Furniture, Indent, Junction, JunctionKind, Pillar, Room, Wall,
};
pub use settings::{
    GenSettings, GenSpec, MAX_INDENT_DEPTH_M, MAX_SIDE_M, MIN_INDENT_DEPTH_M, MIN_ROOM_DEPTH_M,
    MIN_ROOM_WIDTH_M, MIN_SIDE_M,
};

/// Thickness of interior walls (metres), the world format's default.
pub const WALL_THICKNESS_M: f64 = 0.1;
/// Thickness of the outer wall (metres).
pub const OUTER_WALL_THICKNESS_M: f64 = 0.2;
