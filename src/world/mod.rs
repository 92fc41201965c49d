//! World files: static geometry, named and movable objects, map_server maps; the ground truth.
//!
//! Plain geometry in `f64` metres (world frame: x right, y up). The simulator builds its
//! colliders from [`Solid::parts`]; later checks read [`World::wall_segments`],
//! [`World::corners`] and the named objects' outlines.

mod error;
mod load;
mod movable;
mod occupancy;
mod polygon;
mod solid;
mod spec;
mod truth;
mod world;

pub use error::WorldError;
pub use movable::{Motion, Movable};
pub use occupancy::{merge_rectangles, CellRect};
pub use solid::{Part, Segment, Solid, SolidKind};
pub use spec::{
    BoxSpec, CircleSpec, MotionSpec, MovableSpec, PolygonSpec, ShapeSpec, WallSpec, WorldSpec,
};
pub use truth::Corner;
pub use world::{World, MAX_COORDINATE_M};
