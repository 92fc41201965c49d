//! Pose estimation before insertion, and how well poses localize the scans.
//!
//! A pose source that reads each frame and the map so far and gives the frame its pose
//! (`pose_source: slam`, `replay --poses slam`): odometry is the prior; the correctors, each
//! switchable, are scan-to-map matching against the recent keyframes (`matcher`, on likelihood
//! fields: `field`) and the paper's corners as landmarks (`corners`).
//!
//! What the poses are scored by: `poses.txt`, the pose every scan was inserted at with its stamp
//! as the log wrote it, and the ground-truth relations of Kümmerle et al. (2009) that come with
//! the Intel and Freiburg 079 logs (`relations`).

mod corners;
mod estimator;
mod fan;
mod field;
mod loops;
mod matcher;
mod pose_graph;
mod poses_txt;
mod relations;
mod relocalize;
mod report;
mod settings;
mod settle;
mod table;

pub use corners::{correct_with_corners, CornerUpdate};
pub use estimator::{PoseEstimator, ScanEstimate};
pub use field::LikelihoodField;
pub use loops::{LoopCloser, LoopTally, PoseGraphReport};
pub use matcher::{
    match_scan, match_scan_unique, thinned_points, Keyframe, LocalMap, ScanMatch, Uniqueness,
    AMBIGUOUS_M,
};
pub use pose_graph::{Constraint, PoseGraph, PoseGraphError, Solve};
pub use poses_txt::{
    loops_txt, parse_poses_txt, poses_txt, read_poses_txt, write_poses_txt, PosesTxtError, Stamp,
};
pub use relations::{Relation, Relations, RelationsError, RelationsScore};
pub use relocalize::{relocalize_by_corners, relocalize_by_search, Relocalization};
pub use report::{
    bridged_loop_errors, is_false_loop, relation_loop_errors, LocalizationReport,
    LocalizationTally, LoopTruth, RebuildReport, BRIDGE_S, FALSE_LOOP_DEG, FALSE_LOOP_M,
};
pub use settings::{
    CornerParams, CornerSettings, Corrector, LocalizationParams, LocalizationSettings,
    LoopDetector, LoopParams, LoopSettings, MatcherParams, MatcherSettings, MotionParams,
    MotionSettings,
};
pub use settle::settle;
pub use table::TableError;
