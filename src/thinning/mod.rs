//! Zhang-Suen thinning of free space: a bit-packed grid, the fast word-parallel thinning, and
//! the paper's conditions transcribed cell by cell as its oracle.

mod bitgrid;
mod reference;
mod strip_kernel;
mod strip_spans;
mod thinner;
mod word_rule;

pub use bitgrid::BitGrid;
pub use reference::thin_reference;
pub use thinner::{thin, Thinner};
