//! Poses, angles, raster frames and segment distance: the units and frames every other module speaks.

mod angle;
mod pose;
mod raster;
mod segment;

pub use angle::wrap_angle;
pub use pose::Pose2;
pub use raster::{CellState, RasterFrame};
pub use segment::point_segment_distance;
