//! How the robot drives: a velocity script, then waypoints, followed by a simple pursuit.

use serde::{Deserialize, Serialize};

use super::settings::{in_range, SettingsError};
use crate::geom::{wrap_angle, Pose2};

/// One step of a velocity script.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VelocityStep {
    /// Forward speed, m/s (required).
    pub v_m_s: f64,
    /// Turn rate, degrees per second, counter-clockwise (default: 0).
    #[serde(default)]
    pub omega_deg_s: f64,
    /// How long, seconds (required).
    pub duration_s: f64,
}

/// A point to drive to.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Position in world metres (required).
    pub x: f64,
    pub y: f64,
    /// Cruise speed toward it, m/s (default: 0.5).
    #[serde(default = "default_speed")]
    pub speed_m_s: f64,
}

fn default_speed() -> f64 {
    0.5
}

/// What happens when the script and the waypoints are done.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
pub enum EndBehaviour {
    /// Stand still.
    #[default]
    Stop,
    /// Start again from the first script step (or waypoint).
    Loop,
}

/// The drive section of a scenario: the velocity steps run first, then the waypoints.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveSpec {
    /// Velocity steps (default: none).
    pub script: Vec<VelocityStep>,
    /// Waypoints, visited in order (default: none).
    pub waypoints: Vec<Waypoint>,
    /// At the end: `Stop` or `Loop` (default: Stop).
    pub at_end: EndBehaviour,
    /// A waypoint counts as reached within this distance, metres (default: 0.1).
    pub tolerance_m: f64,
}

impl Default for DriveSpec {
    fn default() -> Self {
        Self {
            script: Vec::new(),
            waypoints: Vec::new(),
            at_end: EndBehaviour::Stop,
            tolerance_m: 0.1,
        }
    }
}

/// Heading error beyond which the robot turns on the spot instead of driving on (radians).
const TURN_IN_PLACE_RAD: f64 = std::f64::consts::FRAC_PI_3;
/// Proportional gain from heading error to turn rate (1/s).
const HEADING_GAIN: f64 = 2.5;
/// Turn-rate limit of the follower (rad/s).
const MAX_TURN_RATE_RAD_S: f64 = 2.0;

/// A validated drive with its progress. The follower steers by the true pose (a perfectly
/// localised robot), so a scenario's path does not depend on odometry noise or the seed.
#[derive(Clone, Debug)]
pub struct DriveScript {
    steps: Vec<VelocityStep>,
    waypoints: Vec<Waypoint>,
    at_end: EndBehaviour,
    tolerance_m: f64,
    /// Index into steps, then waypoints (steps.len() + k); equal to the total when done.
    phase: usize,
    phase_start_s: f64,
}

impl TryFrom<&DriveSpec> for DriveScript {
    type Error = SettingsError;

    fn try_from(s: &DriveSpec) -> Result<Self, SettingsError> {
        let mut steps = Vec::with_capacity(s.script.len());
        for (i, step) in s.script.iter().enumerate() {
            let field = |name: &str| format!("drive.script[{i}].{name}");
            steps.push(VelocityStep {
                v_m_s: in_range(&field("v_m_s"), step.v_m_s, -10.0, 10.0)?,
                omega_deg_s: in_range(&field("omega_deg_s"), step.omega_deg_s, -3600.0, 3600.0)?,
                duration_s: in_range(&field("duration_s"), step.duration_s, 0.0, 1e7)?,
            });
        }
        let mut waypoints = Vec::with_capacity(s.waypoints.len());
        for (i, w) in s.waypoints.iter().enumerate() {
            let field = |name: &str| format!("drive.waypoints[{i}].{name}");
            waypoints.push(Waypoint {
                x: in_range(&field("x"), w.x, -1e3, 1e3)?,
                y: in_range(&field("y"), w.y, -1e3, 1e3)?,
                speed_m_s: in_range(&field("speed_m_s"), w.speed_m_s, 0.01, 10.0)?,
            });
        }
        Ok(DriveScript {
            steps,
            waypoints,
            at_end: s.at_end,
            tolerance_m: in_range("drive.tolerance_m", s.tolerance_m, 0.001, 10.0)?,
            phase: 0,
            phase_start_s: 0.0,
        })
    }
}

impl DriveScript {
    /// The body velocity (v m/s, ω rad/s) wanted at `time_s` from the true pose.
    pub fn command(&mut self, time_s: f64, pose: &Pose2) -> (f64, f64) {
        let total = self.steps.len() + self.waypoints.len();
        // Bounded: each pass either returns or advances the phase; a loop that finishes every
        // phase at once (all steps of zero length, all waypoints reached) stands still.
        for _ in 0..=total {
            if self.phase >= total {
                if self.at_end == EndBehaviour::Loop && total > 0 {
                    self.phase = 0;
                    self.phase_start_s = time_s;
                } else {
                    return (0.0, 0.0);
                }
            }
            if let Some(step) = self.steps.get(self.phase) {
                if time_s < self.phase_start_s + step.duration_s {
                    return (step.v_m_s, step.omega_deg_s.to_radians());
                }
                self.phase_start_s += step.duration_s;
                self.phase += 1;
                continue;
            }
            let k = self.phase - self.steps.len();
            let Some(goal) = self.waypoints.get(k) else {
                return (0.0, 0.0);
            };
            let (dx, dy) = (goal.x - pose.x, goal.y - pose.y);
            let distance = dx.hypot(dy);
            if distance < self.tolerance_m {
                self.phase += 1;
                self.phase_start_s = time_s;
                continue;
            }
            let error = wrap_angle(dy.atan2(dx) - pose.theta);
            let omega = (HEADING_GAIN * error).clamp(-MAX_TURN_RATE_RAD_S, MAX_TURN_RATE_RAD_S);
            let last = k + 1 == self.waypoints.len() && self.at_end == EndBehaviour::Stop;
            let cruise = if last {
                goal.speed_m_s.min(distance)
            } else {
                goal.speed_m_s
            };
            let v = if error.abs() > TURN_IN_PLACE_RAD {
                0.0
            } else {
                cruise * error.cos()
            };
            return (v, omega);
        }
        (0.0, 0.0)
    }
}

impl DriveScript {
    /// The same script for a world moved by `offset_m`: waypoints move, velocity steps do not.
    pub fn translated(&self, offset_m: [f64; 2]) -> DriveScript {
        let mut moved = self.clone();
        for w in &mut moved.waypoints {
            w.x += offset_m[0];
            w.y += offset_m[1];
        }
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_steps_run_in_order_then_stop() {
        let spec = DriveSpec {
            script: vec![
                VelocityStep {
                    v_m_s: 1.0,
                    omega_deg_s: 0.0,
                    duration_s: 2.0,
                },
                VelocityStep {
                    v_m_s: 0.0,
                    omega_deg_s: 90.0,
                    duration_s: 1.0,
                },
            ],
            ..DriveSpec::default()
        };
        let mut d = DriveScript::try_from(&spec).unwrap();
        assert_eq!(d.command(0.5, &Pose2::IDENTITY), (1.0, 0.0));
        assert_eq!(d.command(2.5, &Pose2::IDENTITY).1, 90f64.to_radians());
        assert_eq!(d.command(3.5, &Pose2::IDENTITY), (0.0, 0.0));
    }

    #[test]
    fn waypoint_behind_turns_in_place() {
        let spec = DriveSpec {
            waypoints: vec![Waypoint {
                x: -2.0,
                y: 0.1,
                speed_m_s: 0.5,
            }],
            ..DriveSpec::default()
        };
        let mut d = DriveScript::try_from(&spec).unwrap();
        let (v, omega) = d.command(0.0, &Pose2::IDENTITY);
        assert_eq!(v, 0.0);
        assert!(omega > 0.0);
    }
}
