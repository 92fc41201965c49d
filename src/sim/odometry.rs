//! Odometry: the odometry motion model of Probabilistic Robotics (Thrun, Burgard, Fox, 2005,
//! table 5.6), applied to the true wheel motion between two odometry updates.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::settings::{in_range, SettingsError};
use crate::geom::{wrap_angle, Pose2};

/// Odometry settings. Variances of the model are α1·δrot² + α2·δtrans² for rotations and
/// α3·δtrans² + α4·(δrot1² + δrot2²) for the translation (rad², m²).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OdometrySpec {
    /// Noise on or off; off gives odometry equal to the truth (default: true).
    pub noise: bool,
    /// Odometry updates (and `ODOM` lines) per second (default: 10).
    pub rate_hz: f64,
    /// Rotation noise from rotation, rad²/rad² (default: 0.01).
    pub alpha1: f64,
    /// Rotation noise from translation, rad²/m² (default: 0.0005).
    pub alpha2: f64,
    /// Translation noise from translation, m²/m² (default: 0.005).
    pub alpha3: f64,
    /// Translation noise from rotation, m²/rad² (default: 0.0005).
    pub alpha4: f64,
}

impl Default for OdometrySpec {
    fn default() -> Self {
        Self {
            noise: true,
            rate_hz: 10.0,
            alpha1: 0.01,
            alpha2: 0.0005,
            alpha3: 0.005,
            alpha4: 0.0005,
        }
    }
}

/// Validated odometry settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Odometry {
    pub noise: bool,
    pub rate_hz: f64,
    pub alphas: [f64; 4],
}

impl TryFrom<&OdometrySpec> for Odometry {
    type Error = SettingsError;

    fn try_from(s: &OdometrySpec) -> Result<Self, SettingsError> {
        Ok(Odometry {
            noise: s.noise,
            rate_hz: in_range("odometry.rate_hz", s.rate_hz, 0.1, 1000.0)?,
            alphas: [
                in_range("odometry.alpha1", s.alpha1, 0.0, 10.0)?,
                in_range("odometry.alpha2", s.alpha2, 0.0, 10.0)?,
                in_range("odometry.alpha3", s.alpha3, 0.0, 10.0)?,
                in_range("odometry.alpha4", s.alpha4, 0.0, 10.0)?,
            ],
        })
    }
}

/// Below this translation (metres) the direction of travel is meaningless: δrot1 is taken as 0.
const MIN_TRANSLATION_M: f64 = 1e-9;

impl Odometry {
    /// The odometry pose after the robot truly moved from `before` to `after`.
    pub fn advance(&self, odom: Pose2, before: Pose2, after: Pose2, rng: &mut ChaCha8Rng) -> Pose2 {
        let (dx, dy) = (after.x - before.x, after.y - before.y);
        let mut trans = dx.hypot(dy);
        let mut rot1 = if trans < MIN_TRANSLATION_M {
            0.0
        } else {
            wrap_angle(dy.atan2(dx) - before.theta)
        };
        // Driving backwards: a negative translation along the heading, not a half turn.
        if rot1.abs() > std::f64::consts::FRAC_PI_2 {
            rot1 = wrap_angle(rot1 + std::f64::consts::PI);
            trans = -trans;
        }
        let rot2 = wrap_angle(after.theta - before.theta - rot1);
        let (rot1, trans, rot2) = if self.noise {
            let [a1, a2, a3, a4] = self.alphas;
            let mut noisy = |variance: f64| variance.sqrt() * rng.sample::<f64, _>(StandardNormal);
            (
                rot1 - noisy(a1 * rot1 * rot1 + a2 * trans * trans),
                trans - noisy(a3 * trans * trans + a4 * (rot1 * rot1 + rot2 * rot2)),
                rot2 - noisy(a1 * rot2 * rot2 + a2 * trans * trans),
            )
        } else {
            (rot1, trans, rot2)
        };
        let heading = odom.theta + rot1;
        Pose2::new(
            odom.x + trans * heading.cos(),
            odom.y + trans * heading.sin(),
            wrap_angle(heading + rot2),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::stream;

    #[test]
    fn noise_off_reproduces_the_motion_in_the_odometry_frame() {
        let o = Odometry::try_from(&OdometrySpec {
            noise: false,
            ..OdometrySpec::default()
        })
        .unwrap();
        let (before, after) = (Pose2::new(1.0, 2.0, 0.3), Pose2::new(1.5, 2.1, 0.5));
        let odom = Pose2::new(-4.0, 0.0, 1.0);
        let got = o.advance(odom, before, after, &mut stream(1, "t"));
        let want = odom.compose(&before.inverse().compose(&after));
        assert!((got.x - want.x).abs() < 1e-12 && (got.y - want.y).abs() < 1e-12);
        assert!(wrap_angle(got.theta - want.theta).abs() < 1e-12);
        let back = o.advance(odom, after, before, &mut stream(1, "t"));
        let want = odom.compose(&after.inverse().compose(&before));
        assert!((back.x - want.x).abs() < 1e-12 && (back.y - want.y).abs() < 1e-12);
    }
}
