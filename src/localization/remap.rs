//! The map again once loop closure has moved the poses: every kept frame mapped afresh at its
//! final pose, so that the map, its graph and the hybrid map's landmarks follow the poses that
//! poses.txt gives. The whole map is built again, once, at the end; rebuilding only the windows
//! of moved scans after each solve is not done.

use std::convert::Infallible;
use std::time::Instant;

use super::report::RemapReport;
use super::{LocalizationTally, PoseEstimator};
use crate::features::{FeatureRun, FeatureTruth};
use crate::frame::SensorFrame;
use crate::mapping::{map_frames, MapRun, MappingConfig};

/// The map and its features (into `features`, fresh) again, every frame at the tally's pose
/// (after loop closure, the last solve's): the map then follows the poses poses.txt gives.
/// `truth` scores the features where there is one. The tally records what it cost.
pub fn remap(
    frames: &[SensorFrame],
    tally: &mut LocalizationTally,
    mapping: MappingConfig,
    mut features: FeatureRun,
    truth: Option<&dyn FeatureTruth>,
) -> (MapRun, FeatureRun) {
    let started = Instant::now();
    let poses = (frames.iter().zip(tally.poses())).map(|(frame, (_, pose))| {
        features.observe(frame, pose, truth);
        Ok::<_, Infallible>((frame.clone(), *pose))
    });
    let Ok(map) = map_frames(poses, mapping, |_, _, _, _| Ok(()));
    tally.remapped(RemapReport {
        scans: frames.len(),
        windows: map.memory.windows_total,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    });
    (map, features)
}

/// The estimator's last word once every frame is in: the tally takes the final poses
/// ([`LocalizationTally::finish`]) and, where loop closure ran, `mapped` (the map and features
/// of the online poses) is built again at them from the `kept` frames into `fresh`.
pub fn settle(
    estimator: Option<&PoseEstimator>,
    tally: &mut LocalizationTally,
    kept: &[SensorFrame],
    mapping: MappingConfig,
    (fresh, truth): (FeatureRun, Option<&dyn FeatureTruth>),
    mapped: (MapRun, FeatureRun),
) -> (MapRun, FeatureRun) {
    let Some(estimator) = estimator else {
        return mapped;
    };
    tally.finish(estimator);
    match estimator.loops() {
        Some(_) => remap(kept, tally, mapping, fresh, truth),
        None => mapped,
    }
}
