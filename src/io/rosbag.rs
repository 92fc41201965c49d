//! Reading ROS 2 bags (rosbag2) into [`SensorFrame`](crate::frame::SensorFrame)s, as the CARMEN
//! reader does logs: `sensor_msgs/msg/LaserScan` scans placed by `nav_msgs/msg/Odometry` or by
//! `/tf`'s `odom → base_link`, the laser mounted where `/tf_static` (or `/tf`) puts it.
//!
//! - Storage: a rosbag2 folder (its `metadata.yaml` names the files, split bags included), or one
//!   `.mcap` (chunks zstd, lz4 or none) or `.db3` (sqlite3, Humble's default) file. Messages are
//!   read in recording order.
//! - Topics: the one of each type, else the one named (`BagTopics`, `--scan-topic`,
//!   `--odom-topic`). Without an odometry topic the pose is `/tf`'s `odom → base_link` (REP 105),
//!   or `odom → ` its one child.
//! - A scan is placed at its header's stamp: the odometry there, interpolated between the two
//!   poses around it; a scan outside the poses' span is skipped and counted.
//! - Readings as REP 117 says: +∞ is no return within `range_max` (it clears free space), NaN,
//!   −∞ and readings outside `[range_min, range_max]` are invalid and ignored.
//! - A laser mounted upside down (its z axis down) sweeps clockwise on the robot: its angles
//!   are negated.
//! - Errors name the bag and, for a message, its topic and its index among that topic's
//!   messages (from 0); a storage error after a message names the last one read.

mod frames;
pub mod messages;
mod storage;
mod tf;

use std::path::PathBuf;

pub use frames::{BagReader, BagSummary, BagTopics, MountFacts};
pub use storage::{Compression, StorageKind, Topic};

/// Whether `path` is a bag rather than a CARMEN log: a folder or its `metadata.yaml`, or an
/// `.mcap` or `.db3` file, maybe compressed whole (`.db3.zstd`).
pub fn is_bag(path: &std::path::Path) -> bool {
    path.is_dir()
        || path.file_name().is_some_and(|n| n == "metadata.yaml")
        || storage::file_storage(path).is_some()
}

/// Everything that can go wrong reading a bag.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}{}: {message}", path.display(), line.map_or(String::new(), |l| format!(":{l}")))]
    Metadata {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },
    /// The storage itself is broken (a truncated chunk, an unknown compression, a corrupt
    /// database): after which message, where any was read.
    #[error("{}: {message} ({})", path.display(), after.as_ref().map_or("before the first message".to_owned(), |(t, i)| format!("after topic {t}, message index {i}")))]
    Storage {
        path: PathBuf,
        after: Option<(String, u64)>,
        message: String,
    },
    #[error("{}: topic {topic}, message index {index}: {message}", path.display())]
    Message {
        path: PathBuf,
        topic: String,
        index: u64,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    Topic { path: PathBuf, message: String },
}
