//! The Pioneer 2 DX: a differential-drive body whose commands are wheel speeds.

use serde::{Deserialize, Serialize};

use super::settings::{in_range, SettingsError};
use crate::geom::{wrap_angle, Pose2};

/// Robot settings (a Pioneer 2 DX by default). The robot frame sits midway between the wheels,
/// x forward; the body is centred on it.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Body length along x, metres (default: 0.44).
    pub body_length_m: f64,
    /// Body width along y, metres (default: 0.38).
    pub body_width_m: f64,
    /// Distance between the wheels' contact points, metres (default: 0.33).
    pub track_m: f64,
    /// Wheel diameter, metres (default: 0.19).
    pub wheel_diameter_m: f64,
    /// Top speed of either wheel over the ground, m/s (default: 1.2; the Pioneer 2 DX reaches 1.6).
    pub max_wheel_speed_m_s: f64,
    /// Largest change of a wheel's ground speed, m/s² (default: 1.0).
    pub max_wheel_accel_m_s2: f64,
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self {
            body_length_m: 0.44,
            body_width_m: 0.38,
            track_m: 0.33,
            wheel_diameter_m: 0.19,
            max_wheel_speed_m_s: 1.2,
            max_wheel_accel_m_s2: 1.0,
        }
    }
}

/// Validated robot settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub body_length_m: f64,
    pub body_width_m: f64,
    pub track_m: f64,
    pub wheel_radius_m: f64,
    pub max_wheel_speed_m_s: f64,
    pub max_wheel_accel_m_s2: f64,
}

impl TryFrom<&RobotSpec> for Robot {
    type Error = SettingsError;

    fn try_from(s: &RobotSpec) -> Result<Self, SettingsError> {
        Ok(Robot {
            body_length_m: in_range("robot.body_length_m", s.body_length_m, 0.05, 5.0)?,
            body_width_m: in_range("robot.body_width_m", s.body_width_m, 0.05, 5.0)?,
            track_m: in_range("robot.track_m", s.track_m, 0.05, 5.0)?,
            wheel_radius_m: in_range("robot.wheel_diameter_m", s.wheel_diameter_m, 0.01, 2.0)?
                / 2.0,
            max_wheel_speed_m_s: in_range(
                "robot.max_wheel_speed_m_s",
                s.max_wheel_speed_m_s,
                0.01,
                10.0,
            )?,
            max_wheel_accel_m_s2: in_range(
                "robot.max_wheel_accel_m_s2",
                s.max_wheel_accel_m_s2,
                0.01,
                100.0,
            )?,
        })
    }
}

/// Ground speeds of the two wheels, m/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelSpeeds {
    pub left_m_s: f64,
    pub right_m_s: f64,
}

impl Robot {
    /// Wheel speeds for a body velocity, scaled down together (keeping the curvature) when one
    /// wheel would exceed its top speed.
    pub fn wheels_for(&self, v_m_s: f64, omega_rad_s: f64) -> WheelSpeeds {
        let half = omega_rad_s * self.track_m / 2.0;
        let (l, r) = (v_m_s - half, v_m_s + half);
        let peak = l.abs().max(r.abs());
        let scale = if peak > self.max_wheel_speed_m_s {
            self.max_wheel_speed_m_s / peak
        } else {
            1.0
        };
        WheelSpeeds {
            left_m_s: l * scale,
            right_m_s: r * scale,
        }
    }

    /// Moves each wheel's speed toward its command by at most the acceleration limit over `dt_s`.
    pub fn accelerate(&self, current: WheelSpeeds, command: WheelSpeeds, dt_s: f64) -> WheelSpeeds {
        let step = self.max_wheel_accel_m_s2 * dt_s;
        let toward = |from: f64, to: f64| from + (to - from).clamp(-step, step);
        WheelSpeeds {
            left_m_s: toward(current.left_m_s, command.left_m_s),
            right_m_s: toward(current.right_m_s, command.right_m_s),
        }
    }

    /// Body velocity (v, ω) of given wheel speeds.
    pub fn body_velocity(&self, wheels: WheelSpeeds) -> (f64, f64) {
        (
            (wheels.left_m_s + wheels.right_m_s) / 2.0,
            (wheels.right_m_s - wheels.left_m_s) / self.track_m,
        )
    }
}

/// The pose after driving at constant (v, ω) for `dt_s`: the exact arc, not an Euler step.
pub fn integrate_arc(pose: Pose2, v_m_s: f64, omega_rad_s: f64, dt_s: f64) -> Pose2 {
    let dtheta = omega_rad_s * dt_s;
    // Chord of the arc, along the mean heading: exact for constant v and ω.
    let chord = if dtheta.abs() < 1e-9 {
        v_m_s * dt_s
    } else {
        2.0 * v_m_s / omega_rad_s * (dtheta / 2.0).sin()
    };
    let mid = pose.theta + dtheta / 2.0;
    Pose2::new(
        pose.x + chord * mid.cos(),
        pose.y + chord * mid.sin(),
        wrap_angle(pose.theta + dtheta),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn quarter_circle_ends_on_the_circle() {
        // v = 1, ω = π/2 for 1 s: a quarter circle of radius 2/π.
        let p = integrate_arc(Pose2::IDENTITY, 1.0, PI / 2.0, 1.0);
        let r = 2.0 / PI;
        assert!(
            (p.x - r).abs() < 1e-12
                && (p.y - r).abs() < 1e-12
                && (p.theta - PI / 2.0).abs() < 1e-12
        );
    }

    #[test]
    fn wheel_limits_keep_the_curvature() {
        let robot = Robot::try_from(&RobotSpec::default()).unwrap();
        let w = robot.wheels_for(3.0, 3.0);
        let (v, omega) = robot.body_velocity(w);
        assert!((omega / v - 1.0).abs() < 1e-12);
        assert!(w.right_m_s <= robot.max_wheel_speed_m_s + 1e-12);
    }
}
