use serde::{Deserialize, Serialize};

use super::points::distance;
use super::{CornerPoint, FeatureParams, Line};
use crate::geom::{wrap_angle, Pose2};

/// Whether a corner bulges away from the robot or toward it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CornerKind {
    /// A room's inner corner: free space makes a 90° wedge at the vertex.
    Concave,
    /// An outer corner (a pillar, a door jamb, a wall's end): free space wraps 270° around it.
    Convex,
}

/// A right-angle corner C(x, y, α) of the paper's eqs. (5)-(8), with its kind.
///
/// `alpha_rad` is the direction of the bisector of the corner that points into free space: for a
/// concave corner the bisector of its two arms (into the room), for a convex corner the opposite
/// of that bisector (away from the solid). A robot sees both faces of a corner only from that side,
/// so α points roughly toward the robot, and it is a property of the corner, not of the viewpoint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Corner {
    pub x_m: f64,
    pub y_m: f64,
    /// In (−π, π].
    pub alpha_rad: f64,
    pub kind: CornerKind,
    /// Indices of its two lines in the extractor's line list, in scan order.
    pub lines: [usize; 2],
    /// How far from the true vertex the corner point may be for want of samples, metres: with
    /// the midpoint rule, half the gap |P2 − P3| between the facing endpoints (the vertex of a
    /// right angle is as far from the midpoint of the hypotenuse as both its ends are, whatever
    /// the arms' lengths); zero for the intersection, which does not depend on where the samples
    /// stop. Landmark fusion weights by it.
    pub spread_m: f64,
}

impl Corner {
    pub fn point_m(&self) -> [f64; 2] {
        [self.x_m, self.y_m]
    }

    /// The same corner in the parent frame of `parent_from_self`.
    pub fn transformed(&self, parent_from_self: &Pose2) -> Corner {
        let [x_m, y_m] = parent_from_self.transform_point(self.point_m());
        Corner {
            x_m,
            y_m,
            alpha_rad: wrap_angle(self.alpha_rad + parent_from_self.theta),
            ..*self
        }
    }
}

/// The corners formed by lines consecutive in `lines` (which is in scan order), seen from
/// `viewpoint_m` (the laser, at the origin of the laser frame).
///
/// Consecutive means consecutive among the kept lines: a segment rejected between two lines (too
/// few points, too short) or no-returns between them do not keep them from forming a corner; the
/// ε_cd gate does. The last and first lines of a full-circle scan are not paired.
///
/// With line 1 from P1 to P2 and line 2 from P3 to P4 (P2 and P3 facing each other):
/// - Eq. (5): `|P2 − P3| < ε_cd`.
/// - Eq. (6): the two directions are 90° apart within ε_cs. Line directions only count modulo π
///   (a wall has no sense), so the angle δ between them is folded into [0°, 90°] and the test
///   `|δ − 90°| < ε_cs` is evaluated as `|d̂1 · d̂2| < sin ε_cs`, which has no seam at ±π.
/// - Eq. (7): the corner point is the midpoint of P2 and P3 (the paper's rule, the default), or the
///   intersection of the two fitted lines ([`CornerPoint::Intersection`]).
/// - Eq. (8): the paper averages the atan2 of P1 − P2 and of P3 − P4, which bisects arm 1 pointing
///   away from the vertex and arm 2 pointing toward it — a direction along the corner's diagonal
///   chord, and a raw average that breaks at ±π. We take instead the free-space bisector (see
///   [`Corner`]) from the sum of the arms' unit vectors u1 = (P1 − P2)/|·|, u2 = (P4 − P3)/|·|.
///
/// Kind: with d1 = P2 − P1 and d2 = P4 − P3, the corner is concave when the second line turns
/// toward the viewpoint's side of the first, `cross(d1, d2) · cross(d1, V − P1) > 0`, and convex
/// otherwise. Walking the scan with the viewer on the left, a left turn closes a 90° wedge of free
/// space around the viewer. (The vertex is then usually farther than the arms' ends, but not when
/// the viewer stands deep inside the corner's triangle, so distances would be the wrong test.)
pub fn find_corners(lines: &[Line], viewpoint_m: [f64; 2], params: &FeatureParams) -> Vec<Corner> {
    let sin_tolerance = params.corner_angle_tolerance_rad.sin();
    let mut corners = Vec::new();
    for (k, pair) in lines.windows(2).enumerate() {
        let (first, second) = (&pair[0], &pair[1]);
        if distance(first.end_m, second.start_m) >= params.corner_gap_m {
            continue;
        }
        let (d1, d2) = (first.direction(), second.direction());
        if (d1[0] * d2[0] + d1[1] * d2[1]).abs() >= sin_tolerance {
            continue;
        }
        let to_viewer = [
            viewpoint_m[0] - first.start_m[0],
            viewpoint_m[1] - first.start_m[1],
        ];
        let turn = cross(d1, d2) * cross(d1, to_viewer);
        let kind = if turn > 0.0 {
            CornerKind::Concave
        } else {
            CornerKind::Convex
        };
        let arms = [d2[0] - d1[0], d2[1] - d1[1]];
        let into_free = match kind {
            CornerKind::Concave => arms,
            CornerKind::Convex => [-arms[0], -arms[1]],
        };
        let midpoint = [
            0.5 * (first.end_m[0] + second.start_m[0]),
            0.5 * (first.end_m[1] + second.start_m[1]),
        ];
        let (point, spread_m) = match params.corner_point {
            CornerPoint::Midpoint => None,
            CornerPoint::Intersection => first.intersection(second).map(|p| (p, 0.0)),
        }
        .unwrap_or((midpoint, 0.5 * distance(first.end_m, second.start_m)));
        corners.push(Corner {
            x_m: point[0],
            y_m: point[1],
            alpha_rad: into_free[1].atan2(into_free[0]),
            kind,
            lines: [k, k + 1],
            spread_m,
        });
    }
    corners
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_4, PI};

    fn line(a: [f64; 2], b: [f64; 2]) -> Line {
        Line::fit(&[a, b], 0, 1).unwrap()
    }

    #[test]
    fn concave_and_convex_with_the_free_space_bisector() {
        let params = FeatureParams::default();
        // A room's corner at (2, 2) seen from the origin: walls x = 2 then y = 2, scanned CCW.
        let room = [
            line([2.0, -1.0], [2.0, 1.95]),
            line([1.95, 2.0], [-1.0, 2.0]),
        ];
        let c = find_corners(&room, [0.0, 0.0], &params);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].kind, c[0].lines), (CornerKind::Concave, [0, 1]));
        assert!((c[0].x_m - 1.975).abs() < 1e-12 && (c[0].y_m - 1.975).abs() < 1e-12);
        // Half the 7.1 cm gap: as far as the midpoint is from the true vertex (2, 2).
        assert!((c[0].spread_m - 0.05_f64.hypot(0.05) / 2.0).abs() < 1e-12);
        assert!((distance(c[0].point_m(), [2.0, 2.0]) - c[0].spread_m).abs() < 1e-12);
        let exact = FeatureParams {
            corner_point: CornerPoint::Intersection,
            ..params
        };
        let at_vertex = find_corners(&room, [0.0, 0.0], &exact);
        assert!(distance(at_vertex[0].point_m(), [2.0, 2.0]) < 1e-12);
        assert_eq!(at_vertex[0].spread_m, 0.0);
        assert!((wrap_angle(c[0].alpha_rad + 3.0 * FRAC_PI_4)).abs() < 1e-12);
        // A box's corner at (2, 2): faces y = 2 then x = 2, scanned CCW.
        let pillar = [line([3.0, 2.0], [2.0, 2.0]), line([2.0, 2.0], [2.0, 3.0])];
        let c = find_corners(&pillar, [0.0, 0.0], &params);
        assert_eq!(c[0].kind, CornerKind::Convex);
        assert!((wrap_angle(c[0].alpha_rad + 3.0 * FRAC_PI_4)).abs() < 1e-12);
        // The same box scanned clockwise: same kind, same α.
        let cw = [line([2.0, 3.0], [2.0, 2.0]), line([2.0, 2.0], [3.0, 2.0])];
        let c = find_corners(&cw, [0.0, 0.0], &params);
        assert_eq!(c[0].kind, CornerKind::Convex);
        assert!((wrap_angle(c[0].alpha_rad + 3.0 * FRAC_PI_4)).abs() < 1e-12);
    }

    #[test]
    fn a_viewer_inside_the_corner_triangle_still_sees_a_concave_corner() {
        let params = FeatureParams::default();
        let room = [line([0.0, 3.0], [0.0, 0.0]), line([0.0, 0.0], [3.0, 0.0])];
        let c = find_corners(&room, [0.5, 0.5], &params);
        assert_eq!(c[0].kind, CornerKind::Concave);
        assert!(wrap_angle(c[0].alpha_rad - FRAC_PI_4).abs() < 1e-12);
    }

    #[test]
    fn gates_on_gap_and_angle_and_handles_the_seam() {
        let params = FeatureParams::default();
        let far = [line([2.0, -1.0], [2.0, 1.5]), line([1.5, 2.0], [-1.0, 2.0])];
        assert!(find_corners(&far, [0.0, 0.0], &params).is_empty());
        let tilt = 15_f64.to_radians();
        let skew = [
            line([2.0, -1.0], [2.0, 2.0]),
            line([2.0, 2.0], [2.0 - tilt.cos(), 2.0 + tilt.sin()]),
        ];
        assert!(find_corners(&skew, [0.0, 0.0], &params).is_empty());
        // Directions near ±π: line 1 runs along −x (atan2 = ±π), line 2 down −y.
        let seam = [
            line([1.0, -2.0 + 1e-9], [-2.0, -2.0 - 1e-9]),
            line([-2.0, -2.0], [-2.0, 1.0]),
        ];
        let c = find_corners(&seam, [0.0, 0.0], &params);
        assert_eq!(c[0].kind, CornerKind::Concave);
        assert!(wrap_angle(c[0].alpha_rad - FRAC_PI_4).abs() < 1e-6);
        assert!(wrap_angle(c[0].alpha_rad - PI).abs() > 1.0);
    }
}
