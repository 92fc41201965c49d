//! The estimator's last word once every frame is in: the final poses, and the hybrid map's
//! landmarks observed again at them. The map itself followed the poses as each loop closed
//! (`mapping::map_frames` with its poses moved): only its report is gathered here.

use std::time::Instant;

use super::report::RebuildReport;
use super::{LocalizationTally, PoseEstimator};
use crate::features::{FeatureRun, FeatureTruth};
use crate::mapping::MapRun;

/// The tally takes the final poses ([`LocalizationTally::finish`]) and, where loop closure ran,
/// what the map rebuilt as it followed them, and the features of `map`'s frames are observed
/// again at them into `fresh` (`truth` scores them where there is one); else `features` stay.
pub fn settle(
    estimator: Option<&PoseEstimator>,
    tally: &mut LocalizationTally,
    (fresh, truth): (FeatureRun, Option<&dyn FeatureTruth>),
    (map, features): (MapRun, FeatureRun),
) -> (MapRun, FeatureRun) {
    let Some(estimator) = estimator else {
        return (map, features);
    };
    tally.finish(estimator);
    let Some(loops) = estimator.loops() else {
        return (map, features);
    };
    let started = Instant::now();
    let mut features = fresh;
    for (frame, (_, pose)) in map.frames.iter().zip(tally.poses()) {
        features.observe(frame, pose, truth);
    }
    tally.rebuilt(RebuildReport::of(
        &map.rebuilds,
        loops.params().rebuild_tolerance_m,
        started.elapsed().as_secs_f64() * 1e3,
    ));
    (map, features)
}
