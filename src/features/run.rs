//! Features over a run: both extractors on every scan, their scores against the truth, the
//! landmark store, and the hybrid map.

use std::time::{Duration, Instant};

use serde::Serialize;

use super::landmark::{LandmarkParams, LandmarkStore};
use super::score::{
    corner_errors, score_corners, score_lines, CornerTally, LineTally, CORNER_GATE_M,
    CORNER_GATE_RAD,
};
use super::visible::{FeatureTruth, TrueCorner};
use super::{Extractor, FeatureParams, Landmark};
use crate::frame::SensorFrame;
use crate::geom::Pose2;

/// Extraction, scoring and landmarks over the frames of one run.
///
/// The paper's extractor feeds the landmarks; split-and-merge runs beside it as the baseline.
/// Scores need the truth: frames observed without a world add to the landmarks and the speed only.
#[derive(Clone, Debug)]
pub struct FeatureRun {
    params: FeatureParams,
    store: LandmarkStore,
    /// The right-angle corners of the world last given, computed once.
    truth_corners: Option<Vec<TrueCorner>>,
    /// Indices into `truth_corners` seen by at least one scan.
    ever_seen: Vec<bool>,
    scans: usize,
    paper_time: Duration,
    split_merge_time: Duration,
    corners: [CornerTally; 2],
    lines: [LineTally; 2],
}

impl FeatureRun {
    pub fn new(params: &FeatureParams, landmarks: &LandmarkParams) -> Self {
        Self {
            params: *params,
            store: LandmarkStore::new(*landmarks),
            truth_corners: None,
            ever_seen: Vec::new(),
            scans: 0,
            paper_time: Duration::ZERO,
            split_merge_time: Duration::ZERO,
            corners: [CornerTally::default(); 2],
            lines: [LineTally::default(); 2],
        }
    }

    /// Extracts the features of `frame` with both extractors, places the paper's corners in the
    /// world by `world_from_robot` (the run's pose) and fuses them into the landmarks. With
    /// `truth`, scores both against what the scan sees, from the frame's true pose when it has one
    /// (so the scores measure the extractors, not the pose), else from `world_from_robot`.
    ///
    /// `truth` must be the same world on every call of a run. A frame whose scoring pose is not
    /// finite is not scored.
    pub fn observe(
        &mut self,
        frame: &SensorFrame,
        world_from_robot: &Pose2,
        truth: Option<&dyn FeatureTruth>,
    ) {
        let scan = &frame.scan;
        let started = Instant::now();
        let paper = Extractor::Paper.extract(scan, &self.params);
        let between = Instant::now();
        let baseline = Extractor::SplitMerge.extract(scan, &self.params);
        self.split_merge_time += between.elapsed();
        self.paper_time += between - started;
        self.scans += 1;

        let world_from_laser = world_from_robot.compose(&scan.robot_from_laser);
        for corner in &paper.corners {
            self.store.observe(&corner.transformed(&world_from_laser));
        }

        let true_from_laser = frame
            .truth
            .unwrap_or(*world_from_robot)
            .compose(&scan.robot_from_laser);
        // A pose that is not finite places nothing: such a scan has no truth to be scored by.
        let Some(world) = truth.filter(|_| true_from_laser.is_finite()) else {
            return;
        };
        let corners = self.truth_corners.get_or_insert_with(|| world.corners());
        self.ever_seen.resize(corners.len(), false);
        let seen = world.visible(corners, &true_from_laser, scan, frame.time_s, &self.params);
        for &i in &seen.corners {
            if let Some(flag) = self.ever_seen.get_mut(i) {
                *flag = true;
            }
        }
        for (k, features) in [paper, baseline].iter().enumerate() {
            let world_corners: Vec<_> = features
                .corners
                .iter()
                .map(|c| c.transformed(&true_from_laser))
                .collect();
            let world_lines: Vec<_> = features
                .lines
                .iter()
                .map(|l| l.transformed(&true_from_laser))
                .collect();
            score_corners(&world_corners, corners, &seen, &mut self.corners[k]);
            score_lines(&world_lines, &seen, &mut self.lines[k]);
        }
    }

    /// The landmarks so far, as the corner corrector reads them.
    pub fn landmark_store(&self) -> &LandmarkStore {
        &self.store
    }

    /// Every landmark, confirmed or not, in id order.
    pub fn landmarks(&self) -> &[Landmark] {
        self.store.all()
    }

    /// The confirmed landmarks, in id order: the ones that get feature nodes.
    pub fn confirmed_landmarks(&self) -> Vec<Landmark> {
        self.store.confirmed().copied().collect()
    }

    /// The figures of `report.json` (`corners`, `lines`, `features`).
    pub fn report(&self) -> FeatureReport {
        let per_scan = |t: &CornerTally| CornerScanReport {
            precision: t.precision(),
            recall: t.recall(),
            mean_position_error_m: t.mean_position_error_m(),
            mean_orientation_error_deg: t.mean_orientation_error_rad().map(f64::to_degrees),
        };
        let lines = |t: &LineTally| LineReport {
            true_pos: t.true_pos(),
            false_pos: t.false_pos(),
        };
        let rate = |time: Duration| {
            let secs = time.as_secs_f64();
            (secs > 0.0).then(|| self.scans as f64 / secs)
        };
        FeatureReport {
            corners: CornersReport {
                per_scan: per_scan(&self.corners[0]),
                landmarks: self.landmark_report(),
                baseline_split_merge: per_scan(&self.corners[1]),
            },
            lines: LinesReport {
                paper: lines(&self.lines[0]),
                split_merge: lines(&self.lines[1]),
            },
            features: SpeedReport {
                scans_per_s: rate(self.paper_time),
                split_merge_scans_per_s: rate(self.split_merge_time),
            },
        }
    }

    /// Confirmed landmarks matched one-to-one to the world's right-angle corners, nearest first,
    /// within the per-scan corner gates. A confirmed landmark within the gates of a corner that
    /// another landmark already took is a duplicate.
    fn landmark_report(&self) -> LandmarkReport {
        let confirmed = self.confirmed_landmarks();
        let Some(truth) = &self.truth_corners else {
            return LandmarkReport {
                count: confirmed.len(),
                ..LandmarkReport::default()
            };
        };
        let as_corner = |l: &Landmark| super::Corner {
            x_m: l.x_m,
            y_m: l.y_m,
            alpha_rad: l.alpha_rad,
            kind: l.kind,
            lines: [0, 0],
            spread_m: 0.0,
        };
        let mut pairs: Vec<(f64, usize, usize, f64, f64)> = Vec::new();
        for (i, l) in confirmed.iter().enumerate() {
            for (j, t) in truth.iter().enumerate() {
                if let Some((d, a)) = corner_errors(&as_corner(l), t) {
                    pairs.push((d / CORNER_GATE_M + a / CORNER_GATE_RAD, i, j, d, a));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut landmark_used = vec![false; confirmed.len()];
        let mut truth_used = vec![false; truth.len()];
        let (mut matched, mut sum_d, mut sum_a) = (0, 0.0, 0.0);
        for &(_, i, j, d, a) in &pairs {
            if !landmark_used[i] && !truth_used[j] {
                landmark_used[i] = true;
                truth_used[j] = true;
                matched += 1;
                sum_d += d;
                sum_a += a;
            }
        }
        let duplicates = (0..confirmed.len())
            .filter(|&i| !landmark_used[i] && pairs.iter().any(|p| p.1 == i))
            .count();
        LandmarkReport {
            count: confirmed.len(),
            true_visible: Some(self.ever_seen.iter().filter(|&&s| s).count()),
            matched: Some(matched),
            duplicates: Some(duplicates),
            mean_position_error_m: (matched > 0).then(|| sum_d / matched as f64),
            mean_orientation_error_deg: (matched > 0)
                .then(|| (sum_a / matched as f64).to_degrees()),
        }
    }

    /// The figures the scenario checks read. `hybrid` is the run's hybrid map, for the feature
    /// node count.
    pub fn metrics(&self, feature_nodes: Option<usize>) -> FeatureMetrics {
        let report = self.report();
        FeatureMetrics {
            corner_precision: report.corners.per_scan.precision,
            corner_recall: report.corners.per_scan.recall,
            landmark_duplicates: report.corners.landmarks.duplicates.map(|d| d as f64),
            feature_nodes: feature_nodes.map(|n| n as f64),
        }
    }
}

/// Figures for the scenario checks; None where not measured (no truth, no graph).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeatureMetrics {
    pub corner_precision: Option<f64>,
    pub corner_recall: Option<f64>,
    pub landmark_duplicates: Option<f64>,
    pub feature_nodes: Option<f64>,
}

/// The feature part of `report.json`: three top-level keys, `corners`, `lines` and `features`
/// (flatten it into the report). Ratios and errors are `null` where nothing was there to
/// measure; `features` holds wall-clock rates, non-deterministic like `timing`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FeatureReport {
    pub corners: CornersReport,
    pub lines: LinesReport,
    pub features: SpeedReport,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CornersReport {
    /// The paper's extractor, summed over all scans.
    pub per_scan: CornerScanReport,
    pub landmarks: LandmarkReport,
    pub baseline_split_merge: CornerScanReport,
}

/// Corner matches summed over scans (not a mean of per-scan ratios: scans that see more corners
/// weigh more).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct CornerScanReport {
    /// Extracted corners matching a true right-angle corner / extracted corners.
    pub precision: Option<f64>,
    /// Clearly visible true corners found / clearly visible true corners.
    pub recall: Option<f64>,
    pub mean_position_error_m: Option<f64>,
    pub mean_orientation_error_deg: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LandmarkReport {
    /// Confirmed landmarks.
    pub count: usize,
    /// True right-angle corners clearly visible in at least one scan.
    pub true_visible: Option<usize>,
    /// Confirmed landmarks matched one-to-one to true corners.
    pub matched: Option<usize>,
    /// Confirmed landmarks on a true corner another landmark already matched.
    pub duplicates: Option<usize>,
    pub mean_position_error_m: Option<f64>,
    pub mean_orientation_error_deg: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LinesReport {
    pub paper: LineReport,
    pub split_merge: LineReport,
}

/// Nguyen et al.'s figures, summed over scans.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LineReport {
    pub true_pos: Option<f64>,
    pub false_pos: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SpeedReport {
    /// The paper's extractor (points, segments, lines, corners), scans per wall-clock second.
    pub scans_per_s: Option<f64>,
    pub split_merge_scans_per_s: Option<f64>,
}
