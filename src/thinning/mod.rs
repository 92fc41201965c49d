//! Zhang-Suen thinning of free space.

mod bitgrid;

pub use bitgrid::BitGrid;
