use nalgebra::{Isometry2, Point2, Vector2};
use serde::{Deserialize, Serialize};

use super::wrap_angle;

/// A rigid 2D pose: position in metres and heading in radians (counter-clockwise from +x).
///
/// Read a pose named `world_from_robot` as the transform that maps points in the robot's frame
/// into the world's frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose2 {
    pub const IDENTITY: Pose2 = Pose2 {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };

    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// `self ∘ other`: with `self = a_from_b` and `other = b_from_c`, gives `a_from_c`.
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2 {
            x: self.x + c * other.x - s * other.y,
            y: self.y + s * other.x + c * other.y,
            theta: wrap_angle(self.theta + other.theta),
        }
    }

    /// With `self = a_from_b`, gives `b_from_a`.
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2 {
            x: -c * self.x - s * self.y,
            y: s * self.x - c * self.y,
            theta: wrap_angle(-self.theta),
        }
    }

    /// Maps a point given in this pose's child frame into its parent frame.
    pub fn transform_point(&self, point: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta.sin_cos();
        [
            self.x + c * point[0] - s * point[1],
            self.y + s * point[0] + c * point[1],
        ]
    }

    pub fn translation(&self) -> [f64; 2] {
        [self.x, self.y]
    }

    pub fn to_isometry(&self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.x, self.y), self.theta)
    }

    pub fn from_isometry(iso: &Isometry2<f64>) -> Pose2 {
        let t: Point2<f64> = iso.translation.vector.into();
        Pose2::new(t.x, t.y, iso.rotation.angle())
    }

    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Pose2, b: Pose2) -> bool {
        (a.x - b.x).abs() < 1e-12
            && (a.y - b.y).abs() < 1e-12
            && wrap_angle(a.theta - b.theta).abs() < 1e-12
    }

    #[test]
    fn compose_with_inverse_is_identity() {
        let p = Pose2::new(1.5, -2.0, 2.9);
        assert!(close(p.compose(&p.inverse()), Pose2::IDENTITY));
        assert!(close(p.inverse().compose(&p), Pose2::IDENTITY));
    }

    #[test]
    fn compose_matches_nalgebra() {
        let a = Pose2::new(1.0, 2.0, 0.7);
        let b = Pose2::new(-0.3, 0.4, -2.5);
        let expected = Pose2::from_isometry(&(a.to_isometry() * b.to_isometry()));
        assert!(close(a.compose(&b), expected));
    }

    #[test]
    fn transform_point_rotates_then_translates() {
        let p = Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
        let q = p.transform_point([1.0, 0.0]);
        assert!((q[0] - 1.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    }
}
