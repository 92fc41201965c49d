//! The online pose source: each frame's pose from the odometry since the last frame, corrected
//! by the scan matcher and the corner landmarks, before the scan is inserted.

use std::time::{Duration, Instant};

use nalgebra::{Matrix3, Vector3};

use super::corners::{correct_with_corners, CornerUpdate};
use super::loops::LoopCloser;
use super::matcher::{match_scan, thinned_points, LocalMap};
use super::settings::LocalizationParams;
use crate::features::{Extractor, FeatureParams, LandmarkStore, ScanPoints};
use crate::frame::SensorFrame;
use crate::geom::Pose2;
use crate::mapping::Moved;

/// What the estimator did for one scan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanEstimate {
    /// `world_from_robot`: the pose the scan is inserted at.
    pub pose: Pose2,
    /// The scan matcher's verdict: `None` when it did not run (off, or nothing mapped yet).
    pub matched: Option<bool>,
    pub corners: CornerUpdate,
    /// A loop closed and the solve moved the poses of the scans before
    /// ([`PoseEstimator::final_poses`] has them).
    pub moved_poses: bool,
    /// Wall-clock time of the whole estimate.
    pub time: Duration,
}

/// Estimates each frame's pose online. The map frame is the first frame's odometry frame, so
/// with no corrector on every pose is the odometry's.
#[derive(Clone, Debug)]
pub struct PoseEstimator {
    params: LocalizationParams,
    features: FeatureParams,
    last_odom: Option<Pose2>,
    pose: Pose2,
    /// Of the pose (x, y, θ), in the world frame.
    covariance: Matrix3<f64>,
    local_map: Option<LocalMap>,
    loops: Option<LoopCloser>,
    /// Each scan's pose as the keyframe it follows and the offset from it (or, before the
    /// first keyframe, the pose alone): a loop closure moves the keyframes, and the scans with
    /// them.
    anchors: Vec<(Option<usize>, Pose2)>,
    /// The scan (its index among those estimated) each keyframe was taken at.
    keyframe_scans: Vec<usize>,
}

impl PoseEstimator {
    pub fn new(params: LocalizationParams, features: FeatureParams) -> Self {
        let local_map = params.scan_matching.as_ref().map(LocalMap::new);
        let loops = (params.loops.clone())
            .zip(params.scan_matching)
            .map(|(loops, matcher)| LoopCloser::new(loops, matcher));
        Self {
            params,
            features,
            last_odom: None,
            pose: Pose2::IDENTITY,
            covariance: Matrix3::zeros(),
            local_map,
            loops,
            anchors: Vec::new(),
            keyframe_scans: Vec::new(),
        }
    }

    /// The loop closer, where loop closure is on.
    pub fn loops(&self) -> Option<&LoopCloser> {
        self.loops.as_ref()
    }

    /// The scan each keyframe was taken at, by its index among the scans estimated.
    pub fn keyframe_scans(&self) -> &[usize] {
        &self.keyframe_scans
    }

    /// Every scan's pose so far after the last loop closed, in order: the poses moved with
    /// their keyframes. `None` without loop closure (the poses are those estimated).
    pub fn final_poses(&self) -> Option<Vec<Pose2>> {
        self.loops.as_ref()?;
        let keyframes = self.local_map.as_ref()?.keyframes();
        let poses = (self.anchors.iter())
            .map(|(keyframe, offset)| match keyframe {
                Some(k) => keyframes[*k].pose.compose(offset),
                None => *offset,
            })
            .collect();
        Some(poses)
    }

    /// Where `estimate` (this estimator's last) moved the poses of the scans before: every
    /// scan's pose now and how far a scan may move before the map rebuilds its windows.
    pub fn moved(&self, estimate: &ScanEstimate) -> Option<Moved> {
        let tolerance_m = self.loops.as_ref()?.params().rebuild_tolerance_m;
        estimate.moved_poses.then(|| Moved {
            poses: self.final_poses().unwrap_or_default(),
            tolerance_m,
        })
    }

    pub fn params(&self) -> &LocalizationParams {
        &self.params
    }

    /// The pose of `frame`: odometry since the last frame, then the correctors on.
    /// `landmarks` are the hybrid map's so far (this frame's corners not yet fused).
    pub fn estimate(&mut self, frame: &SensorFrame, landmarks: &LandmarkStore) -> ScanEstimate {
        let started = Instant::now();
        self.predict(&frame.scan_odom.unwrap_or(frame.odom));
        let laser = frame.scan.robot_from_laser;
        let (mut matched, mut moved_poses) = (None, false);
        if let (Some(matcher), Some(map)) = (&self.params.scan_matching, &mut self.local_map) {
            let returns = ScanPoints::from_scan(&frame.scan).transformed(&laser);
            let points = thinned_points(&returns.points_m, matcher.point_spacing_m);
            if !map.is_empty() {
                let seen = (matcher.overlap_tolerance_m)
                    .map(|tolerance| map.seen(&points, &self.pose, tolerance));
                let found =
                    match_scan(map, seen.as_deref().unwrap_or(&points), &self.pose, matcher);
                if found.accepted {
                    self.pose = found.pose;
                    let (xy, theta) = (matcher.sigma_xy_m.powi(2), matcher.sigma_rad.powi(2));
                    self.covariance = Matrix3::from_diagonal(&Vector3::new(xy, xy, theta));
                }
                matched = Some(found.accepted);
            }
            if map.add_if_keyframe(&self.pose, &points, [laser.x, laser.y], matcher) {
                self.keyframe_scans.push(self.anchors.len());
                if let Some(loops) = &mut self.loops {
                    let corners = match loops.wants_corners() {
                        true => (Extractor::Paper
                            .extract(&frame.scan, &self.features)
                            .corners)
                            .iter()
                            .map(|c| c.transformed(&laser))
                            .collect(),
                        false => Vec::new(),
                    };
                    if let Some(poses) = loops.on_keyframe(map, corners) {
                        map.repose(poses, matcher);
                        moved_poses = true;
                        self.pose = map.keyframes().last().map_or(self.pose, |k| k.pose);
                    }
                }
            }
        }
        let mut corners = CornerUpdate::default();
        if let Some(params) = &self.params.corners {
            let found = Extractor::Paper.extract(&frame.scan, &self.features);
            let in_robot: Vec<_> = (found.corners.iter())
                .map(|c| c.transformed(&laser))
                .collect();
            corners = correct_with_corners(
                &mut self.pose,
                &mut self.covariance,
                &in_robot,
                landmarks,
                params,
            );
        }
        let anchor = (self.local_map.as_ref())
            .and_then(|map| map.keyframes().len().checked_sub(1).map(|k| (k, map)))
            .map(|(k, map)| {
                (
                    Some(k),
                    map.keyframes()[k].pose.inverse().compose(&self.pose),
                )
            });
        self.anchors.push(anchor.unwrap_or((None, self.pose)));
        ScanEstimate {
            pose: self.pose,
            matched,
            corners,
            moved_poses,
            time: started.elapsed(),
        }
    }

    /// Moves the pose by the odometry's increment since the last frame and grows its
    /// uncertainty with the distance driven and the angle turned.
    fn predict(&mut self, odom: &Pose2) {
        let Some(last) = self.last_odom.replace(*odom) else {
            self.pose = *odom;
            return;
        };
        let step = last.inverse().compose(odom);
        let (s, c) = self.pose.theta.sin_cos();
        #[rustfmt::skip]
        let jacobian = Matrix3::new(
            1.0, 0.0, -s * step.x - c * step.y,
            0.0, 1.0, c * step.x - s * step.y,
            0.0, 0.0, 1.0,
        );
        self.pose = self.pose.compose(&step);
        let m = &self.params.motion;
        let distance = step.x.hypot(step.y);
        let sigma_xy = m.translation_per_m * distance;
        let sigma_theta = m.rotation_per_rad * step.theta.abs() + m.rotation_rad_per_m * distance;
        let noise = Matrix3::from_diagonal(&Vector3::new(
            sigma_xy * sigma_xy,
            sigma_xy * sigma_xy,
            sigma_theta * sigma_theta,
        ));
        self.covariance = jacobian * self.covariance * jacobian.transpose() + noise;
    }
}
