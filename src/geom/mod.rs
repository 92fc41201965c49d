//! Poses, angles, the one cell space (world, grid cells, raster cells) and segment distance: the
//! units and frames every other module speaks.

mod angle;
mod cells;
mod pose;
mod rounding;
mod segment;

pub use angle::wrap_angle;
pub use cells::{
    link_mask, raster_step, row_major_key, Cell, CellIndex, CellRect, CellState, RasterFrame,
    MAX_RASTER_CELLS, NEIGHBOURS,
};
pub use pose::Pose2;
pub use rounding::{round_m, ROUNDING_M};
pub use segment::{point_distance, point_segment_distance, polyline_length_m, resample};
