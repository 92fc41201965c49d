//! The ground-truth relations of Kümmerle et al., "On measuring the accuracy of SLAM
//! algorithms" (Autonomous Robots 27, 2009), and the score of an estimate's poses against them.
//!
//! A relation `t1 t2 x y z roll pitch yaw` is the pose of the scan at `t2` in the frame of the
//! scan at `t1` (metres, radians). Only the planar part (x, y, yaw) is scored; z, roll and pitch
//! must be finite numbers but are ignored.

use std::path::Path;

use serde::Serialize;

use super::table::{read_text, rows, TableError};
use crate::geom::Pose2;

/// A relations file's error: the file, the line and the field.
pub type RelationsError = TableError;

const FIELDS: [&str; 8] = ["t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"];

/// How far apart a pose's timestamp and a relation's may be and still be the same scan (s). The
/// files write microseconds, and the rebuilt Intel log has scans as close as 6 µs apart (1,479
/// consecutive pairs under 1 ms): a 1 ms window gives 7 of its relations a neighbouring scan's
/// pose (the corrected poses then score 0.56°, not the 0.42° the data README states), so only
/// the same microsecond matches.
const SAME_SCAN_S: f64 = 0.5e-6;

/// One relation: where the scan at `t2_s` was, seen from the scan at `t1_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relation {
    pub t1_s: f64,
    pub t2_s: f64,
    pub first_from_second: Pose2,
}

/// A relations file, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Relations {
    relations: Vec<Relation>,
}

/// An estimate's error over the relations it covers: translation `|ε.xy|` and rotation
/// `|ε.θ|` of `ε = δ_true⁻¹ ∘ δ_est` (Kümmerle's `δ_est ⊖ δ_true`), with `δ_est = p1⁻¹ ∘ p2`.
/// `used` relations had a pose at both ends, `missing` did not; the standard deviations are the
/// population's, and every figure is null when no relation was used.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RelationsScore {
    pub used: usize,
    pub missing: usize,
    pub translation_m_mean: Option<f64>,
    pub translation_m_std: Option<f64>,
    pub rotation_deg_mean: Option<f64>,
    pub rotation_deg_std: Option<f64>,
}

impl Relations {
    pub fn read(path: &Path) -> Result<Relations, RelationsError> {
        Relations::parse(&read_text(path)?, path)
    }

    /// Reads a relations file's text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Relations, RelationsError> {
        let relations = rows(text, path, &FIELDS)?
            .into_iter()
            .map(|[t1_s, t2_s, x, y, _z, _roll, _pitch, yaw]| Relation {
                t1_s,
                t2_s,
                first_from_second: Pose2::new(x, y, yaw),
            })
            .collect();
        Ok(Relations { relations })
    }

    pub fn relations(&self) -> &[Relation] {
        &self.relations
    }

    /// Scores `poses`, (timestamp, `world_from_robot`) in any order, each relation's ends taken
    /// at the pose of the same timestamp (to the microsecond).
    pub fn score(&self, poses: &[(f64, Pose2)]) -> RelationsScore {
        let errors: Vec<_> = self.errors(poses).into_iter().flatten().collect();
        let translation_m: Vec<_> = errors.iter().map(|e| e[0]).collect();
        let rotation_deg: Vec<_> = errors.iter().map(|e| e[1]).collect();
        let (translation_m_mean, translation_m_std) = mean_std(&translation_m);
        let (rotation_deg_mean, rotation_deg_std) = mean_std(&rotation_deg);
        RelationsScore {
            used: translation_m.len(),
            missing: self.relations.len() - translation_m.len(),
            translation_m_mean,
            translation_m_std,
            rotation_deg_mean,
            rotation_deg_std,
        }
    }

    /// Each relation's translation and rotation error (metres, degrees) under `poses`, in the
    /// file's order; `None` where an end has no pose.
    pub fn errors(&self, poses: &[(f64, Pose2)]) -> Vec<Option<[f64; 2]>> {
        let mut by_time: Vec<(f64, Pose2)> = poses
            .iter()
            .copied()
            .filter(|(t, _)| t.is_finite())
            .collect();
        by_time.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at = |t: f64| -> Option<Pose2> {
            let i = by_time.partition_point(|(s, _)| *s < t);
            [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .filter_map(|k| by_time.get(k))
                .map(|&(s, pose)| ((s - t).abs(), pose))
                .filter(|&(gap_s, _)| gap_s <= SAME_SCAN_S)
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, pose)| pose)
        };
        (self.relations.iter())
            .map(|r| {
                let (p1, p2) = (at(r.t1_s)?, at(r.t2_s)?);
                let estimated = p1.inverse().compose(&p2);
                let error = r.first_from_second.inverse().compose(&estimated);
                // `compose` wraps the angle into (−π, π].
                Some([error.x.hypot(error.y), error.theta.abs().to_degrees()])
            })
            .collect()
    }
}

/// The mean and the population standard deviation, none of an empty list.
fn mean_std(values: &[f64]) -> (Option<f64>, Option<f64>) {
    if values.is_empty() {
        return (None, None);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    (Some(mean), Some(variance.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Relations, RelationsError> {
        Relations::parse(text, Path::new("intel.relations"))
    }

    fn error(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    fn close(a: Option<f64>, b: f64) -> bool {
        a.is_some_and(|a| (a - b).abs() < 1e-9)
    }

    #[test]
    fn reads_relations_skipping_comments_and_blank_lines() {
        let r =
            parse("# t1 t2 x y z roll pitch yaw\n\n1.5 2.5 0.1 0.2 0 0 0 -0.3\r\n  \n").unwrap();
        assert_eq!(
            r.relations(),
            [Relation {
                t1_s: 1.5,
                t2_s: 2.5,
                first_from_second: Pose2::new(0.1, 0.2, -0.3),
            }]
        );
    }

    #[test]
    fn bad_lines_name_the_file_the_line_and_the_field() {
        let good = "1 2 0 0 0 0 0 0\n";
        assert_eq!(
            error(&format!("{good}\n1 2 3\n")),
            "intel.relations:3: 3 fields, expected 8 (t1 t2 x y z roll pitch yaw)"
        );
        assert_eq!(
            error(&format!("{good}1 2 0 abc 0 0 0 0\n")),
            "intel.relations:2: field 4 (y): \"abc\" is not a number"
        );
        assert_eq!(
            error("# header\n1 2 0 0 inf 0 0 0\n"),
            "intel.relations:2: field 5 (z): \"inf\" is not finite"
        );
        assert_eq!(
            error("1 x 0 0 0 0 0 0\n"),
            "intel.relations:1: field 2 (t2): \"x\" is not a number"
        );
        assert_eq!(
            error("1 2 0 0 0 0 0 1e400 9\n"),
            "intel.relations:1: 9 fields, expected 8 (t1 t2 x y z roll pitch yaw)"
        );
        assert_eq!(
            error("1 2 0 0 0 0 0 1e400\n"),
            "intel.relations:1: field 8 (yaw): \"1e400\" is not finite"
        );
    }

    /// Three relations in a ring and the poses that realise them exactly.
    fn truth() -> (Relations, Vec<(f64, Pose2)>) {
        let poses = vec![
            (10.0, Pose2::new(1.0, 2.0, 0.3)),
            (10.5, Pose2::new(2.0, 2.5, 1.9)),
            (11.0, Pose2::new(1.5, 3.5, -2.8)),
        ];
        let relation = |a: usize, b: usize| Relation {
            t1_s: poses[a].0,
            t2_s: poses[b].0,
            first_from_second: poses[a].1.inverse().compose(&poses[b].1),
        };
        let relations = vec![relation(0, 1), relation(1, 2), relation(2, 0)];
        (Relations { relations }, poses)
    }

    #[test]
    fn the_truth_scores_zero_whatever_the_order_of_the_poses() {
        let (relations, mut poses) = truth();
        poses.reverse();
        let s = relations.score(&poses);
        assert_eq!((s.used, s.missing), (3, 0));
        for v in [
            s.translation_m_mean,
            s.translation_m_std,
            s.rotation_deg_mean,
            s.rotation_deg_std,
        ] {
            assert!(close(v, 0.0), "{s:?}");
        }
    }

    #[test]
    fn a_relation_without_a_pose_at_an_end_is_missing() {
        let (relations, poses) = truth();
        // The pose at 10.5 s gone: two relations lose an end. A pose 2 µs off is another scan.
        let mut fewer = vec![poses[0], poses[2]];
        fewer.push((10.5 + 2e-6, poses[1].1));
        let s = relations.score(&fewer);
        assert_eq!((s.used, s.missing), (1, 2));
        assert!(close(s.translation_m_mean, 0.0));
        // The same microsecond, however the text wrote it, is the same scan.
        let s = relations.score(&[
            poses[0],
            poses[2],
            ("10.500000".parse().unwrap(), poses[1].1),
        ]);
        assert_eq!((s.used, s.missing), (3, 0));
    }

    #[test]
    fn no_pose_at_all_gives_null_figures() {
        let (relations, _) = truth();
        let s = relations.score(&[]);
        assert_eq!((s.used, s.missing), (0, 3));
        assert_eq!(
            serde_json::to_value(s).unwrap(),
            serde_json::json!({
                "used": 0, "missing": 3,
                "translation_m_mean": null, "translation_m_std": null,
                "rotation_deg_mean": null, "rotation_deg_std": null,
            })
        );
    }

    /// The second scan placed off its true pose (in its own frame) by 0.1 m and 1° in one
    /// relation and by 0.3 m and −3° in another: means 0.2 m and 2°, population deviations 0.1 m
    /// and 1°, wherever the scans are in the world.
    #[test]
    fn a_known_offset_gives_the_known_error() {
        let quarter = std::f64::consts::FRAC_PI_2;
        let first_from_second = Pose2::new(1.0, 0.0, quarter);
        let relations = Relations {
            relations: vec![
                Relation {
                    t1_s: 0.0,
                    t2_s: 1.0,
                    first_from_second,
                },
                Relation {
                    t1_s: 2.0,
                    t2_s: 3.0,
                    first_from_second: Pose2::IDENTITY,
                },
            ],
        };
        let p0 = Pose2::new(5.0, -1.0, 0.7);
        let p2 = Pose2::new(-3.0, 4.0, -2.0);
        let off = |dx: f64, deg: f64| Pose2::new(0.0, dx, deg.to_radians());
        let poses = [
            (0.0, p0),
            (1.0, p0.compose(&first_from_second).compose(&off(0.1, 1.0))),
            (2.0, p2),
            (3.0, p2.compose(&off(-0.3, -3.0))),
        ];
        let s = relations.score(&poses);
        assert_eq!((s.used, s.missing), (2, 0));
        assert!(close(s.translation_m_mean, 0.2), "{s:?}");
        assert!(close(s.translation_m_std, 0.1), "{s:?}");
        assert!(close(s.rotation_deg_mean, 2.0), "{s:?}");
        assert!(close(s.rotation_deg_std, 1.0), "{s:?}");
    }

    proptest::proptest! {
        /// Any text gives relations or a located error, never a panic.
        #[test]
        fn arbitrary_text_never_panics(text in "\\PC*") {
            if let Err(e) = parse(&text) {
                proptest::prop_assert!(e.to_string().starts_with("intel.relations:"));
            }
        }

        /// Lines of number-like tokens, the mix a damaged file has.
        #[test]
        fn scrambled_tokens_never_panic(
            lines in proptest::collection::vec(
                proptest::collection::vec(
                    proptest::sample::select(vec![
                        "0", "1.5", "-2", "1e400", "nan", "inf", "#", "x", "", "976052905.167303",
                    ]),
                    0..10,
                ),
                0..6,
            ),
        ) {
            let text: String = lines.iter().map(|l| l.join(" ") + "\n").collect();
            if let Ok(r) = parse(&text) {
                let poses: Vec<(f64, Pose2)> = r
                    .relations()
                    .iter()
                    .map(|r| (r.t1_s, r.first_from_second))
                    .collect();
                let s = r.score(&poses);
                proptest::prop_assert_eq!(s.used + s.missing, r.relations().len());
            }
        }
    }
}
