use serde::{Deserialize, Serialize};

use crate::geom::{wrap_angle, Pose2};

/// A fitted wall line: a finite segment between two endpoints, and the infinite line it lies on in
/// normal form `x·cos(normal_rad) + y·sin(normal_rad) = distance_m`, with `distance_m ≥ 0`.
///
/// `start_m` and `end_m` are the projections of the first and the last point (in scan order) onto
/// the total-least-squares line, so the line runs in scan order from start to end.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Line {
    pub start_m: [f64; 2],
    pub end_m: [f64; 2],
    /// Direction of the normal from the frame's origin to the line, in (−π, π].
    pub normal_rad: f64,
    /// Distance of the infinite line from the frame's origin, metres.
    pub distance_m: f64,
    pub point_count: usize,
    /// Beam indices of the first and last point.
    pub first_beam: usize,
    pub last_beam: usize,
    /// Root mean square of the points' orthogonal distances to the line, metres.
    pub rms_residual_m: f64,
}

/// The total-least-squares line of a point set, in normal form: `normal · p = distance_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NormalForm {
    pub normal: [f64; 2],
    pub distance_m: f64,
    pub sum_sq_residual_m2: f64,
}

impl NormalForm {
    /// Orthogonal regression in closed form: the line passes through the centroid, along the
    /// principal axis of the scatter matrix. None for fewer than two distinct points or
    /// non-finite input.
    pub fn fit(points: &[[f64; 2]]) -> Option<NormalForm> {
        if points.len() < 2 {
            return None;
        }
        let n = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |(sx, sy), p| (sx + p[0], sy + p[1]));
        let (mx, my) = (sx / n, sy / n);
        let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
        for p in points {
            let (dx, dy) = (p[0] - mx, p[1] - my);
            sxx += dx * dx;
            syy += dy * dy;
            sxy += dx * dy;
        }
        let spread = sxx + syy;
        if !(spread.is_finite() && spread > 0.0) {
            return None;
        }
        let direction_rad = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let (sin, cos) = direction_rad.sin_cos();
        let mut normal = [-sin, cos];
        let mut distance_m = normal[0] * mx + normal[1] * my;
        if distance_m < 0.0 {
            normal = [-normal[0], -normal[1]];
            distance_m = -distance_m;
        }
        // Summed directly rather than as the smallest eigenvalue, whose closed form cancels.
        let sum_sq_residual_m2 = points
            .iter()
            .map(|p| (normal[0] * (p[0] - mx) + normal[1] * (p[1] - my)).powi(2))
            .sum();
        Some(NormalForm {
            normal,
            distance_m,
            sum_sq_residual_m2,
        })
    }

    /// Signed distance of `p` from the line, positive on the far side from the origin.
    pub fn offset_m(&self, p: [f64; 2]) -> f64 {
        self.normal[0] * p[0] + self.normal[1] * p[1] - self.distance_m
    }

    pub fn project(&self, p: [f64; 2]) -> [f64; 2] {
        let d = self.offset_m(p);
        [p[0] - d * self.normal[0], p[1] - d * self.normal[1]]
    }
}

impl Line {
    /// Fits a line to `points` (in scan order) by total least squares. None when the points do not
    /// define a line (fewer than two distinct points, or non-finite values).
    pub fn fit(points: &[[f64; 2]], first_beam: usize, last_beam: usize) -> Option<Line> {
        let form = NormalForm::fit(points)?;
        let (first, last) = (points.first()?, points.last()?);
        let line = Line {
            start_m: form.project(*first),
            end_m: form.project(*last),
            normal_rad: form.normal[1].atan2(form.normal[0]),
            distance_m: form.distance_m,
            point_count: points.len(),
            first_beam,
            last_beam,
            rms_residual_m: (form.sum_sq_residual_m2 / points.len() as f64).sqrt(),
        };
        line.is_finite().then_some(line)
    }

    fn is_finite(&self) -> bool {
        self.start_m
            .iter()
            .chain(&self.end_m)
            .all(|v| v.is_finite())
            && self.normal_rad.is_finite()
            && self.distance_m.is_finite()
            && self.rms_residual_m.is_finite()
    }

    pub fn length_m(&self) -> f64 {
        super::points::distance(self.start_m, self.end_m)
    }

    /// Unit normal, pointing from the origin toward the line.
    pub fn normal(&self) -> [f64; 2] {
        let (sin, cos) = self.normal_rad.sin_cos();
        [cos, sin]
    }

    /// Unit direction from start to end (along the line, a quarter turn from the normal, if the
    /// endpoints coincide).
    pub fn direction(&self) -> [f64; 2] {
        let (dx, dy) = (
            self.end_m[0] - self.start_m[0],
            self.end_m[1] - self.start_m[1],
        );
        let length = (dx * dx + dy * dy).sqrt();
        if length > 0.0 {
            [dx / length, dy / length]
        } else {
            let n = self.normal();
            [-n[1], n[0]]
        }
    }

    /// Orthogonal distance of `p` from the infinite line, metres.
    pub fn distance_to_point_m(&self, p: [f64; 2]) -> f64 {
        let n = self.normal();
        (n[0] * p[0] + n[1] * p[1] - self.distance_m).abs()
    }

    /// Where the two infinite lines cross; None when they are parallel within 1e-9 rad.
    pub fn intersection(&self, other: &Line) -> Option<[f64; 2]> {
        let (a, b) = (self.normal(), other.normal());
        let det = a[0] * b[1] - a[1] * b[0];
        if det.abs() < 1e-9 {
            return None;
        }
        Some([
            (self.distance_m * b[1] - other.distance_m * a[1]) / det,
            (a[0] * other.distance_m - b[0] * self.distance_m) / det,
        ])
    }

    /// The same line in the parent frame of `parent_from_self` (for the caller who wants lines in
    /// the robot's or the world's frame).
    pub fn transformed(&self, parent_from_self: &Pose2) -> Line {
        let start_m = parent_from_self.transform_point(self.start_m);
        let end_m = parent_from_self.transform_point(self.end_m);
        let mut normal_rad = wrap_angle(self.normal_rad + parent_from_self.theta);
        let (sin, cos) = normal_rad.sin_cos();
        let mut distance_m = cos * start_m[0] + sin * start_m[1];
        if distance_m < 0.0 {
            normal_rad = wrap_angle(normal_rad + std::f64::consts::PI);
            distance_m = -distance_m;
        }
        Line {
            start_m,
            end_m,
            normal_rad,
            distance_m,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_a_wall_in_normal_form_with_projected_endpoints() {
        // The wall y = 2, points jittered by ±1 cm across it.
        let points: Vec<[f64; 2]> = (0..11)
            .map(|i| [i as f64 * 0.1, 2.0 + if i % 2 == 0 { 0.01 } else { -0.01 }])
            .collect();
        let line = Line::fit(&points, 3, 13).unwrap();
        assert!((line.normal_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
        assert!((line.distance_m - 2.0).abs() < 2e-3);
        assert!(line.start_m[0].abs() < 1e-3 && line.end_m[0] > 0.999);
        assert!(line.distance_to_point_m(line.start_m) < 1e-12);
        assert!((line.rms_residual_m - 0.01).abs() < 1e-3);
        assert_eq!(
            (line.point_count, line.first_beam, line.last_beam),
            (11, 3, 13)
        );
        assert!((line.direction()[0] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn vertical_and_degenerate_point_sets() {
        let vertical = [[-1.0, 0.0], [-1.0, 1.0], [-1.0, 2.0]];
        let line = Line::fit(&vertical, 0, 2).unwrap();
        assert!((line.normal_rad.abs() - std::f64::consts::PI).abs() < 1e-12);
        assert!((line.distance_m - 1.0).abs() < 1e-12);
        assert_eq!(Line::fit(&[[1.0, 1.0], [1.0, 1.0]], 0, 1), None);
        assert_eq!(Line::fit(&[[1.0, 1.0]], 0, 0), None);
        assert_eq!(Line::fit(&[[f64::NAN, 1.0], [1.0, 2.0]], 0, 1), None);
    }

    #[test]
    fn intersection_and_transform() {
        let a = Line::fit(&[[0.0, 1.0], [2.0, 1.0]], 0, 1).unwrap();
        let b = Line::fit(&[[3.0, 0.0], [3.0, 2.0]], 2, 3).unwrap();
        let x = a.intersection(&b).unwrap();
        assert!((x[0] - 3.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
        let pose = Pose2::new(1.0, -4.0, 2.5);
        let moved = a.transformed(&pose);
        let refit = Line::fit(
            &[
                pose.transform_point([0.0, 1.0]),
                pose.transform_point([2.0, 1.0]),
            ],
            0,
            1,
        )
        .unwrap();
        assert!(wrap_angle(moved.normal_rad - refit.normal_rad).abs() < 1e-9);
        assert!((moved.distance_m - refit.distance_m).abs() < 1e-9);
        assert!(super::super::points::distance(moved.end_m, refit.end_m) < 1e-9);
    }
}
