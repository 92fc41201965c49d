//! How well a run's poses localize its scans: `poses.txt`, the pose every scan was inserted at
//! with its stamp as the log wrote it, and the score of such poses against the ground-truth
//! relations of Kümmerle et al. (2009) that come with the Intel and Freiburg 079 logs.

mod poses_txt;
mod relations;
mod table;

pub use poses_txt::{parse_poses_txt, read_poses_txt, write_poses_txt, PosesTxtError, Stamp};
pub use relations::{Relation, Relations, RelationsError, RelationsScore};
pub use table::TableError;
