//! World files: static geometry, named and movable objects, map_server maps; the ground truth.
//!
//! Plain geometry in `f64` metres (world frame: x right, y up). The simulator collides with
//! [`World::wall_segments`] (and discs for circles), the same truth later checks read with
//! [`World::corners`] and the named objects' outlines.

mod error;
mod geometry;
mod load;
mod movable;
mod occupancy;
mod polygon;
mod shift;
mod solid;
mod spec;
mod truth;

pub use error::WorldError;
pub use geometry::{World, MAX_COORDINATE_M};
pub use movable::{Motion, Movable};
pub use occupancy::{merge_rectangles, CellRect};
pub use solid::{Part, Segment, Solid, SolidKind};
pub use spec::{
    BoxSpec, CircleSpec, MotionSpec, MovableSpec, PolygonSpec, ShapeSpec, WallSpec, WorldSpec,
};
pub use truth::Corner;
