//! `report.json`'s `localization`: which poses placed the scans, what the estimator did, and how
//! far the poses were from the truth where one is known.

use std::collections::BTreeMap;

use serde::Serialize;

use super::{
    Corrector, LoopDetector, LoopTally, PoseEstimator, PoseGraphReport, ScanEstimate, Stamp,
};
use crate::geom::{wrap_angle, Pose2};
use crate::mapping::{Rebuild, ScanTiming};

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
    /// Each loop detector's candidates, and the pose graph under the front end (null unless
    /// loop closure ran). With it, the poses (poses.txt, the errors above, relations) are the
    /// last solve's.
    pub loops: Option<BTreeMap<LoopDetector, LoopTally>>,
    pub pose_graph: Option<PoseGraphReport>,
    /// The loops accepted against the truth, where both ends have one (null otherwise).
    pub loop_truth: Option<LoopTruth>,
    /// How the map followed the poses each solve moved (null without loop closure).
    pub rebuild: Option<RebuildReport>,
}

/// `report.json`'s `localization.rebuild`: each time a solve moved the poses of scans mapped
/// before, the windows their cells lay in and go to were rebuilt from every scan reaching them
/// at its pose now, and the skeleton and graph redone there.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RebuildReport {
    /// A scan's windows are rebuilt once one of its cells lies farther than this from where
    /// its pose now puts it, metres (`loops.rebuild_tolerance_m`).
    pub tolerance_m: f64,
    /// Rebuilds: one after each solve that moved a scan beyond the tolerance, and, if any
    /// did, a last one at the end with tolerance 0 over every window, so that the final map is
    /// the final poses' (`each`'s last).
    pub rebuilds: usize,
    pub windows_total: usize,
    pub windows_max: usize,
    pub scans_reinserted_total: usize,
    /// Grid, skeleton and graph of every rebuild together, and of the longest, wall-clock.
    pub wall_ms_total: f64,
    pub wall_ms_max: f64,
    /// The hybrid map's landmarks observed again at the final poses, at the end, wall-clock.
    pub landmarks_ms: f64,
    /// Each rebuild, in order.
    pub each: Vec<Rebuild>,
}

impl RebuildReport {
    pub fn of(rebuilds: &[Rebuild], tolerance_m: f64, landmarks_ms: f64) -> Self {
        Self {
            tolerance_m,
            rebuilds: rebuilds.len(),
            windows_total: rebuilds.iter().map(|r| r.windows).sum(),
            windows_max: rebuilds.iter().map(|r| r.windows).max().unwrap_or(0),
            scans_reinserted_total: rebuilds.iter().map(|r| r.scans_reinserted).sum(),
            wall_ms_total: rebuilds.iter().map(|r| r.wall_ms).sum(),
            wall_ms_max: rebuilds.iter().map(|r| r.wall_ms).fold(0.0, f64::max),
            landmarks_ms,
            each: rebuilds.to_vec(),
        }
    }
}

/// Accepted loops scored against the truth: each loop's measured pose against the true pose
/// of its second scan in its first's frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LoopTruth {
    pub checked: usize,
    /// Loops off by more than [`FALSE_LOOP_M`] or [`FALSE_LOOP_DEG`]: a place taken for
    /// another.
    pub false_loops: usize,
    pub worst_m: f64,
    pub worst_deg: f64,
}

/// A loop this far from the truth is false: several times what a scan match is off by.
pub const FALSE_LOOP_M: f64 = 0.3;
pub const FALSE_LOOP_DEG: f64 = 3.0;

/// How far a loop's scan may lie from the nearest scan of a sparse truth for
/// [`bridged_loop_errors`] and [`relation_loop_errors`]: the estimate's own drift over that
/// long is a few millimetres.
pub const BRIDGE_S: f64 = 3.0;

impl LoopTruth {
    /// Scores loops `(from, to, measured)` given each end's true pose (`None` unknown).
    pub fn of(loops: impl Iterator<Item = (Option<Pose2>, Option<Pose2>, Pose2)>) -> Option<Self> {
        Self::of_errors(
            loops.map(|(from, to, measured)| {
                Some(loop_error(from?.inverse().compose(&to?), measured))
            }),
        )
    }

    /// Scores loops by their errors (metres, degrees; `None`: not checked).
    pub fn of_errors(errors: impl Iterator<Item = Option<[f64; 2]>>) -> Option<Self> {
        let errors: Vec<[f64; 2]> = errors.flatten().collect();
        (!errors.is_empty()).then(|| LoopTruth {
            checked: errors.len(),
            false_loops: errors.iter().filter(|e| is_false_loop(e)).count(),
            worst_m: errors.iter().map(|e| e[0]).fold(0.0, f64::max),
            worst_deg: errors.iter().map(|e| e[1]).fold(0.0, f64::max),
        })
    }
}

/// Whether a loop off by `error` (metres, degrees) is false.
pub fn is_false_loop(error: &[f64; 2]) -> bool {
    error[0] > FALSE_LOOP_M || error[1] > FALSE_LOOP_DEG
}

/// A loop's error (metres, degrees) against `truth`, the true pose of its second scan in its
/// first's frame.
fn loop_error(truth: Pose2, measured: Pose2) -> [f64; 2] {
    let m = (truth.x - measured.x).hypot(truth.y - measured.y);
    [
        m,
        wrap_angle(truth.theta - measured.theta).to_degrees().abs(),
    ]
}

/// Each loop's error against a sparse truth (`truth`, e.g. the corrected poses of a few scans
/// of a log), each loop end's true pose taken from the nearest scan the truth has, within
/// [`BRIDGE_S`], and carried to the loop's scan by the estimate's own motion in between
/// (`estimate`, every scan's pose by time); `None` where an end has no truth that near.
pub fn bridged_loop_errors(
    loops: &[(Stamp, Stamp, Pose2)],
    truth: &[(f64, Pose2)],
    estimate: &[(f64, Pose2)],
) -> Vec<Option<[f64; 2]>> {
    let truth = by_time(truth);
    let estimated = by_time(estimate);
    let true_at = |t: f64| {
        let i = truth.partition_point(|p| p.0 < t);
        let near = (i.checked_sub(1).into_iter().chain([i]))
            .filter_map(|j| truth.get(j))
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .filter(|p| (p.0 - t).abs() <= BRIDGE_S)?;
        Some(near.1.compose(&motion(&estimated, near.0, t)?))
    };
    (loops.iter())
        .map(|(from, to, measured)| {
            let truth = true_at(from.time_s)?
                .inverse()
                .compose(&true_at(to.time_s)?);
            Some(loop_error(truth, *measured))
        })
        .collect()
}

/// Each loop's error against the relations (the benchmark's own truth, Kümmerle et al.): the
/// relation whose ends lie nearest the loop's, each within [`BRIDGE_S`] (either way round),
/// carried to the loop's scans by the estimate's own motion; `None` where no relation joins
/// the loop's two ends.
pub fn relation_loop_errors(
    loops: &[(Stamp, Stamp, Pose2)],
    relations: &[super::Relation],
    estimate: &[(f64, Pose2)],
) -> Vec<Option<[f64; 2]>> {
    let estimated = by_time(estimate);
    let both_ways = |r: &super::Relation| {
        let x = r.first_from_second;
        [(r.t1_s, r.t2_s, x), (r.t2_s, r.t1_s, x.inverse())]
    };
    (loops.iter())
        .map(|(from, to, measured)| {
            let (from, to) = (from.time_s, to.time_s);
            let (_, a, b, a_to_b) = (relations.iter().flat_map(both_ways))
                .map(|(a, b, x)| ((a - from).abs().max((b - to).abs()), a, b, x))
                .filter(|r| r.0 <= BRIDGE_S)
                .min_by(|p, q| p.0.total_cmp(&q.0))?;
            let truth = motion(&estimated, from, a)?
                .compose(&a_to_b)
                .compose(&motion(&estimated, b, to)?);
            Some(loop_error(truth, *measured))
        })
        .collect()
}

/// `poses` sorted by time.
fn by_time(poses: &[(f64, Pose2)]) -> Vec<(f64, Pose2)> {
    let mut sorted = poses.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    sorted
}

/// The estimate's motion from its scan at `from` to its scan at `to` (in the first's frame).
fn motion(estimated: &[(f64, Pose2)], from: f64, to: f64) -> Option<Pose2> {
    let at = |t: f64| {
        let i = estimated.partition_point(|p| p.0 < t);
        (estimated.get(i)).filter(|p| p.0 == t).map(|p| p.1)
    };
    Some(at(from)?.inverse().compose(&at(to)?))
}

/// What a run's localization saw, scan by scan.
#[derive(Clone, Debug, Default)]
pub struct LocalizationTally {
    /// Each scan's timestamp and the pose it was inserted at: poses.txt.
    poses: Vec<(Stamp, Pose2)>,
    estimates: Vec<ScanEstimate>,
    truths: Vec<Option<Pose2>>,
    loops: Option<(BTreeMap<LoopDetector, LoopTally>, PoseGraphReport)>,
    /// The loops accepted, between the stamps of their keyframes' scans: loops.txt.
    loop_relations: Vec<(Stamp, Stamp, Pose2)>,
    loop_truth: Option<LoopTruth>,
    rebuild: Option<RebuildReport>,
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
        self.poses.push((stamp, *pose));
        self.estimates.extend(estimate);
        self.truths.push(truth);
    }

    /// The estimator's last word once every scan is in: where loop closure ran, each pose
    /// becomes the one its keyframe was solved to, and its loops are reported.
    pub fn finish(&mut self, estimator: &PoseEstimator) {
        let Some(loops) = estimator.loops() else {
            return;
        };
        if let Some(poses) = estimator.final_poses() {
            debug_assert_eq!(poses.len(), self.poses.len());
            for ((_, pose), moved) in self.poses.iter_mut().zip(poses) {
                *pose = moved;
            }
        }
        self.loops = Some((loops.tallies(), loops.graph_report()));
        let scan = |node: usize| estimator.keyframe_scans()[node];
        self.loop_truth = LoopTruth::of((loops.accepted().iter()).map(|&(from, to, measured)| {
            (self.truths[scan(from)], self.truths[scan(to)], measured)
        }));
        let stamp = |node: usize| self.poses[scan(node)].0;
        self.loop_relations = (loops.accepted().iter())
            .map(|&(from, to, measured)| (stamp(from), stamp(to), measured))
            .collect();
    }

    /// Records how the map followed the poses.
    pub fn rebuilt(&mut self, rebuild: RebuildReport) {
        self.rebuild = Some(rebuild);
    }

    /// The loops accepted, `(t1, t2, pose of t2's scan in t1's frame)`, where loop closure
    /// ran (`None` otherwise).
    pub fn loop_relations(&self) -> Option<&[(Stamp, Stamp, Pose2)]> {
        self.loops.as_ref().map(|_| self.loop_relations.as_slice())
    }

    pub fn poses(&self) -> &[(Stamp, Pose2)] {
        &self.poses
    }

    /// The poses by time, as relations are scored.
    pub fn timed_poses(&self) -> Vec<(f64, Pose2)> {
        self.poses.iter().map(|(s, p)| (s.time_s, *p)).collect()
    }

    /// Each scan's position and heading error against the truth (metres, degrees), in order
    /// (`None` where the frame had no truth).
    pub fn errors(&self) -> Vec<Option<[f64; 2]>> {
        (self.poses.iter().zip(&self.truths))
            .map(|((_, pose), truth)| {
                truth.map(|truth| {
                    let m = (pose.x - truth.x).hypot(pose.y - truth.y);
                    [m, wrap_angle(pose.theta - truth.theta).to_degrees().abs()]
                })
            })
            .collect()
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
        let errors: Vec<[f64; 2]> = self.errors().into_iter().flatten().collect();
        let rms = |i: usize| {
            let sum: f64 = errors.iter().map(|e| e[i] * e[i]).sum();
            (!errors.is_empty()).then(|| (sum / errors.len() as f64).sqrt())
        };
        let (loops, pose_graph) = self.loops.clone().unzip();
        LocalizationReport {
            poses,
            scans: self.poses.len(),
            scans_matched: count(&|e| e.matched.is_some()).filter(|_| matching),
            scans_match_accepted: count(&|e| e.matched == Some(true)).filter(|_| matching),
            corners_seen: sum(&|e| e.corners.seen),
            corners_used: sum(&|e| e.corners.used),
            per_scan_ms_p50: timing.map(|t| t.per_scan_ms_p50),
            per_scan_ms_p99: timing.map(|t| t.per_scan_ms_p99),
            ate_m: rms(0),
            ate_deg: rms(1),
            loops,
            pose_graph,
            loop_truth: self.loop_truth,
            rebuild: self.rebuild.clone(),
            correctors,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::localization::Relation;

    fn stamp(time_s: f64) -> Stamp {
        Stamp {
            time_s,
            decimals: 1,
        }
    }

    /// A robot driving along x at 1 m/s, turning 0.01 rad/s, one scan every 0.5 s.
    fn estimate() -> Vec<(f64, Pose2)> {
        (0..40)
            .map(|i| {
                let t = 0.5 * i as f64;
                (t, Pose2::new(t, 0.0, 0.01 * t))
            })
            .collect()
    }

    fn between(poses: &[(f64, Pose2)], a: f64, b: f64) -> Pose2 {
        let at = |t: f64| poses.iter().find(|p| p.0 == t).unwrap().1;
        at(a).inverse().compose(&at(b))
    }

    #[test]
    fn a_loop_is_scored_by_the_relation_nearest_its_ends_carried_by_the_estimate() {
        let poses = estimate();
        let truth = |a: f64, b: f64| {
            // The truth: the estimate, but the robot turned 4° more between 2 s and 15 s.
            between(&poses, a, b).compose(&Pose2::new(0.0, 0.0, 4f64.to_radians()))
        };
        let relations = [
            // Joins scans 1 s and 0.5 s from the loop's ends, the other way round.
            Relation {
                t1_s: 15.5,
                t2_s: 2.0,
                first_from_second: truth(2.0, 15.5).inverse(),
            },
            // Farther from the loop's ends than the first.
            Relation {
                t1_s: 0.0,
                t2_s: 16.0,
                first_from_second: Pose2::new(9.0, 9.0, 1.0),
            },
        ];
        let measured = between(&poses, 1.0, 15.0);
        let loops = [
            (stamp(1.0), stamp(15.0), measured),
            // No relation joins ends this far from the loop's.
            (stamp(8.0), stamp(19.5), measured),
        ];
        let errors = relation_loop_errors(&loops, &relations, &poses);
        let [m, deg] = errors[0].expect("the first relation joins the first loop's ends");
        // The 4° turn at 15.5 s swings the half metre back to 15 s by 2 · 0.5 m · sin 2°.
        let swing_m = 2.0 * 0.5 * 2f64.to_radians().sin();
        assert!(
            (m - swing_m).abs() < 1e-3 && (deg - 4.0).abs() < 1e-9,
            "{m} m, {deg}°"
        );
        assert_eq!(errors[1], None);
        let truth = LoopTruth::of_errors(errors.into_iter()).unwrap();
        assert_eq!((truth.checked, truth.false_loops), (1, 1));
    }

    #[test]
    fn a_sparse_truth_is_carried_to_the_loops_scans_by_the_estimate() {
        let poses = estimate();
        // The truth every 10 s: the estimate moved 0.2 m as a whole, so every loop is exact.
        let sparse: Vec<(f64, Pose2)> = (poses.iter())
            .filter(|p| p.0 % 10.0 == 0.0)
            .map(|&(t, p)| (t, Pose2::new(0.0, 0.2, 0.0).compose(&p)))
            .collect();
        let loops = [
            (stamp(1.0), stamp(9.0), between(&poses, 1.0, 9.0)),
            // 5 s from the nearest truth, beyond BRIDGE_S.
            (stamp(5.0), stamp(9.0), between(&poses, 5.0, 9.0)),
        ];
        let errors = bridged_loop_errors(&loops, &sparse, &poses);
        let [m, deg] = errors[0].unwrap();
        assert!(m < 1e-9 && deg < 1e-9, "{m} m, {deg}°");
        assert_eq!(errors[1], None);
    }
}
