//! Poses, angles and raster frames: the units and frames every other module speaks.

mod angle;
mod pose;
mod raster;

pub use angle::wrap_angle;
pub use pose::Pose2;
pub use raster::{CellState, RasterFrame};
