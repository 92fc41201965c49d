//! Pose estimation before insertion: a pose source that reads each frame and the map so far and
//! gives the frame its pose (`pose_source: slam`, `replay --poses slam`). Odometry is the prior;
//! the correctors, each switchable, are scan-to-map matching against the recent keyframes
//! (`matcher`, on likelihood fields: `field`) and the paper's corners as landmarks (`corners`).

mod corners;
mod estimator;
mod field;
mod matcher;
mod report;
mod settings;

pub use corners::{correct_with_corners, CornerUpdate};
pub use estimator::{PoseEstimator, ScanEstimate};
pub use field::LikelihoodField;
pub use matcher::{match_scan, thinned_points, LocalMap, ScanMatch};
pub use report::{LocalizationReport, LocalizationTally};
pub use settings::{
    CornerParams, CornerSettings, Corrector, LocalizationParams, LocalizationSettings,
    MatcherParams, MatcherSettings, MotionParams, MotionSettings,
};
