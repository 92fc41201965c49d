//! `report.json`'s `localization`: which poses placed the scans, what the estimator did, and how
//! far the poses were from the truth where one is known.

use serde::Serialize;

use super::{Corrector, ScanEstimate, Stamp};
use crate::geom::{wrap_angle, Pose2};
use crate::mapping::ScanTiming;

/// The poses a run or replay inserted its scans at, and how good they were.
#[derive(Clone, Debug, Serialize)]
pub struct LocalizationReport {
    /// The pose source: `truth`, `odometry` or `slam` (a run); `logged`, `odometry` or `slam`
    /// (a replay).
    pub poses: &'static str,
    /// The correctors on, in the order they ran (empty unless `slam`).
    pub correctors: Vec<Corrector>,
    pub scans: usize,
    /// Scans the matcher ran on, and of those the ones whose match it accepted (null unless
    /// scan matching is on).
    pub scans_matched: Option<usize>,
    pub scans_match_accepted: Option<usize>,
    /// Corners the corner corrector saw and used, over all scans (null unless it is on).
    pub corners_seen: Option<usize>,
    pub corners_used: Option<usize>,
    /// The estimator's wall-clock time per scan (null unless `slam`).
    pub per_scan_ms_p50: Option<f64>,
    pub per_scan_ms_p99: Option<f64>,
    /// Root mean square of the position and heading errors against the truth over every scan,
    /// metres and degrees: the absolute trajectory error, in the world frame the run starts in
    /// (no alignment: the estimate starts at the true pose); null without a truth.
    pub ate_m: Option<f64>,
    pub ate_deg: Option<f64>,
}

/// What a run's localization saw, scan by scan.
#[derive(Clone, Debug, Default)]
pub struct LocalizationTally {
    /// Each scan's timestamp and the pose it was inserted at: poses.txt.
    poses: Vec<(Stamp, Pose2)>,
    estimates: Vec<ScanEstimate>,
    /// Each scan's position and heading error against the truth (metres, degrees), where known.
    errors: Vec<Option<[f64; 2]>>,
    scans: usize,
    squared_m: f64,
    squared_deg: f64,
    truths: usize,
}

impl LocalizationTally {
    /// One scan of time `stamp` inserted at `pose`, with the estimator's record where it ran
    /// and the truth where known.
    pub fn add(
        &mut self,
        stamp: Stamp,
        pose: &Pose2,
        estimate: Option<ScanEstimate>,
        truth: Option<Pose2>,
    ) {
        self.scans += 1;
        self.poses.push((stamp, *pose));
        self.estimates.extend(estimate);
        let error = truth.map(|truth| {
            let m = (pose.x - truth.x).hypot(pose.y - truth.y);
            [m, wrap_angle(pose.theta - truth.theta).to_degrees().abs()]
        });
        if let Some([m, deg]) = error {
            self.squared_m += m * m;
            self.squared_deg += deg * deg;
            self.truths += 1;
        }
        self.errors.push(error);
    }

    pub fn poses(&self) -> &[(Stamp, Pose2)] {
        &self.poses
    }

    /// The poses by time, as relations are scored.
    pub fn timed_poses(&self) -> Vec<(f64, Pose2)> {
        self.poses.iter().map(|(s, p)| (s.time_s, *p)).collect()
    }

    /// Each scan's error against the truth, in order (`None` where the frame had no truth).
    pub fn errors(&self) -> &[Option<[f64; 2]>] {
        &self.errors
    }

    /// The estimator's record of each scan, in order (empty when it did not run).
    pub fn estimates(&self) -> &[ScanEstimate] {
        &self.estimates
    }

    /// The report, naming `correctors` (the estimator's settings) only where it ran.
    pub fn report(&self, poses: &'static str, correctors: Vec<Corrector>) -> LocalizationReport {
        let estimated = !self.estimates.is_empty();
        let correctors = if estimated { correctors } else { Vec::new() };
        let count = |keep: &dyn Fn(&ScanEstimate) -> bool| {
            estimated.then(|| self.estimates.iter().filter(|e| keep(e)).count())
        };
        let matching = correctors.contains(&Corrector::ScanMatching);
        let corners = correctors.contains(&Corrector::Corners);
        let sum = |f: &dyn Fn(&ScanEstimate) -> usize| {
            (estimated && corners).then(|| self.estimates.iter().map(f).sum())
        };
        let timing = estimated
            .then(|| ScanTiming::of(&self.estimates.iter().map(|e| e.time).collect::<Vec<_>>()));
        let rms = |sum: f64| (self.truths > 0).then(|| (sum / self.truths as f64).sqrt());
        LocalizationReport {
            poses,
            scans: self.scans,
            scans_matched: count(&|e| e.matched.is_some()).filter(|_| matching),
            scans_match_accepted: count(&|e| e.matched == Some(true)).filter(|_| matching),
            corners_seen: sum(&|e| e.corners.seen),
            corners_used: sum(&|e| e.corners.used),
            per_scan_ms_p50: timing.map(|t| t.per_scan_ms_p50),
            per_scan_ms_p99: timing.map(|t| t.per_scan_ms_p99),
            ate_m: rms(self.squared_m),
            ate_deg: rms(self.squared_deg),
            correctors,
        }
    }
}
