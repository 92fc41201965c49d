//! Zhang-Suen thinning of free space.

mod bitgrid;
mod reference;

pub use bitgrid::BitGrid;
pub use reference::thin_reference;
