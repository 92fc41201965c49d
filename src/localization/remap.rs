//! The map again once loop closure has moved the poses: every kept frame mapped afresh at its
//! final pose, so that the map, its graph and the hybrid map's landmarks follow the poses that
//! poses.txt gives. The whole map is built again, once, at the end; rebuilding only the windows
//! of moved scans after each solve is not done.

use std::convert::Infallible;

use super::LocalizationTally;
use crate::features::{FeatureRun, FeatureTruth};
use crate::frame::SensorFrame;
use crate::mapping::{map_frames, MapRun, MappingConfig};

/// The map and its features (into `features`, fresh) again, every frame at the tally's pose
/// (after loop closure, the last solve's): the map then follows the poses poses.txt gives.
/// `truth` scores the features where there is one.
pub fn remap(
    frames: &[SensorFrame],
    tally: &LocalizationTally,
    mapping: MappingConfig,
    mut features: FeatureRun,
    truth: Option<&dyn FeatureTruth>,
) -> (MapRun, FeatureRun) {
    let poses = (frames.iter().zip(tally.poses())).map(|(frame, (_, pose))| {
        features.observe(frame, pose, truth);
        Ok::<_, Infallible>((frame.clone(), *pose))
    });
    let Ok(map) = map_frames(poses, mapping, |_, _, _, _| Ok(()));
    (map, features)
}
