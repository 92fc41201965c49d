//! Relocalization, the paper's "topological localization": the pose of a scan that has none,
//! in a map built before. From the corners: each of the scan's corners paired with each of the
//! map's landmarks of its kind gives a whole pose (a corner's orientation fixes the heading),
//! and the scan's returns against the map choose among them. The baseline searches the whole
//! map by brute force, with no corners.

use super::matcher::{match_scan, LocalMap};
use super::settings::MatcherParams;
use crate::features::{Corner, Landmark};
use crate::geom::{wrap_angle, Pose2};

/// A relocalized pose and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relocalization {
    /// `world_from_robot`.
    pub pose: Pose2,
    /// The scan matcher's mean fine-field value there.
    pub score: f64,
    /// Candidate poses scored.
    pub candidates: usize,
}

/// Candidates refined by the scan matcher, the best by their coarse score.
const REFINED: usize = 5;

/// The pose where `corner` (robot frame) lands on `landmark`: θ from their orientations, then
/// the translation that puts the corner's point on the landmark's.
fn pose_from_pair(corner: &Corner, landmark: &Landmark) -> Pose2 {
    pose_putting(corner, landmark.point_m(), landmark.alpha_rad)
}

/// The pose where `corner` (robot frame) lands on the point `at` (world) with orientation
/// `alpha_rad`.
pub(super) fn pose_putting(corner: &Corner, at: [f64; 2], alpha_rad: f64) -> Pose2 {
    let theta = wrap_angle(alpha_rad - corner.alpha_rad);
    let (s, c) = theta.sin_cos();
    Pose2::new(
        at[0] - (c * corner.x_m - s * corner.y_m),
        at[1] - (s * corner.x_m + c * corner.y_m),
        theta,
    )
}

/// The best of `candidates`, ranked by the coarse score, the top few refined by the matcher
/// (which searches around each, then climbs), the best refined score kept.
fn best_of(
    map: &LocalMap,
    points: &[[f64; 2]],
    candidates: Vec<Pose2>,
    params: &MatcherParams,
) -> Option<Relocalization> {
    let count = candidates.len();
    let mut ranked: Vec<_> = (candidates.into_iter())
        .map(|pose| (map.coarse_score(points, &pose), pose))
        .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    (ranked.iter().take(REFINED))
        .map(|(_, pose)| match_scan(map, points, pose, params))
        .max_by(|a, b| a.score.total_cmp(&b.score))
        .map(|found| Relocalization {
            pose: found.pose,
            score: found.score,
            candidates: count,
        })
}

/// The pose of a scan from its corners (`corners_robot`) and returns (`points`, thinned; both
/// in the robot frame) in `map`, whose confirmed landmarks are `landmarks`. `None` when the
/// scan holds no corner of a kind the map has.
pub fn relocalize_by_corners(
    map: &LocalMap,
    landmarks: &[Landmark],
    corners_robot: &[Corner],
    points: &[[f64; 2]],
    params: &MatcherParams,
) -> Option<Relocalization> {
    let candidates: Vec<_> = (corners_robot.iter())
        .flat_map(|c| {
            (landmarks.iter())
                .filter(move |l| l.kind == c.kind)
                .map(move |l| pose_from_pair(c, l))
        })
        .collect();
    if candidates.is_empty() {
        return None;
    }
    best_of(map, points, candidates, params)
}

/// The baseline: every pose of a grid over the whole map, `step_m` apart and `step_rad` in
/// heading, ranked and refined as the corners' candidates are.
pub fn relocalize_by_search(
    map: &LocalMap,
    points: &[[f64; 2]],
    step_m: f64,
    step_rad: f64,
    params: &MatcherParams,
) -> Option<Relocalization> {
    let (lo, hi) = map.extent();
    let columns = ((hi[0] - lo[0]) / step_m).floor() as usize;
    let rows = ((hi[1] - lo[1]) / step_m).floor() as usize;
    let headings = (std::f64::consts::TAU / step_rad).round().max(1.0) as usize;
    let mut candidates = Vec::with_capacity(columns * rows * headings);
    for r in 0..rows {
        for c in 0..columns {
            for h in 0..headings {
                candidates.push(Pose2::new(
                    lo[0] + (c as f64 + 0.5) * step_m,
                    lo[1] + (r as f64 + 0.5) * step_m,
                    wrap_angle(h as f64 * step_rad),
                ));
            }
        }
    }
    best_of(map, points, candidates, params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::CornerKind;

    #[test]
    fn a_corner_on_its_landmark_gives_the_pose_it_was_seen_from() {
        let truth = Pose2::new(2.0, -1.0, 0.7);
        let seen = Corner {
            x_m: 1.5,
            y_m: 0.5,
            alpha_rad: 2.0,
            kind: CornerKind::Concave,
            lines: [0, 1],
            spread_m: 0.0,
        };
        let world = seen.transformed(&truth);
        let mut store = crate::features::LandmarkStore::new(Default::default());
        store.observe(&world);
        let pose = pose_from_pair(&seen, &store.all()[0]);
        assert!((pose.x - truth.x).abs() < 1e-9 && (pose.y - truth.y).abs() < 1e-9);
        assert!(wrap_angle(pose.theta - truth.theta).abs() < 1e-9);
    }
}
