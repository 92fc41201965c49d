//! How well a run's poses localize its scans: the score of poses against the ground-truth
//! relations of Kümmerle et al. (2009) that come with the Intel and Freiburg 079 logs.

mod relations;
mod table;

pub use relations::{Relation, Relations, RelationsError, RelationsScore};
pub use table::TableError;
