//! The occupancy grid: log-odds cells in hashed windows, ray traversal and scan insertion.
//!
//! Split as cartographer splits `mapping/2d/`: cell and window geometry ([`index`]), cell values
//! ([`log_odds`]), the hash of windows ([`OccupancyGrid`]), exact ray traversal ([`CellRay`]) and
//! scan insertion ([`OccupancyGrid::insert_scan`]); [`OccupancyGrid::region`] hands a rectangle to
//! thinning.

mod error;
mod holes;
pub mod index;
mod insert;
mod level_code;
pub mod log_odds;
mod occupancy_grid;
mod opening;
mod ray;
mod region;
mod settings;
mod window;

pub use error::{GridError, GridSettingsError};
pub use holes::{close_holes, holes, prepare_for_thinning, HoleLimits, Holes};
pub use index::{CellIndex, CellRect, WindowGeometry, WindowKey};
pub use insert::InsertStats;
pub use log_odds::{LogOddsModel, UNOBSERVED};
pub use occupancy_grid::{GridMemory, OccupancyGrid};
pub use opening::open;
pub use ray::CellRay;
pub use region::{known_on, unknown_on, LocalRaster};
pub use settings::{EvictedCells, GridConfig, GridSettings};
pub use window::WindowInfo;
