use serde::Deserialize;

use crate::sim::{DriveSpec, LaserSpec, OdometrySpec, RobotSpec};

/// A scenario file (`scenarios/*.ron`). Every field has a default; add sections as fields.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioSpec {
    /// The world file, relative to the scenario file (default: none, which is an error).
    pub world: String,
    /// The robot's true pose at time 0 (default: the origin, heading +x).
    pub start: StartSpec,
    /// How the robot drives (default: it stands still).
    pub drive: DriveSpec,
    /// The robot (default: a Pioneer 2 DX).
    pub robot: RobotSpec,
    /// The laser (default: an LMS200, 361 beams at 5 Hz, 8.192 m).
    pub laser: LaserSpec,
    /// Odometry (default: 10 Hz with mild noise).
    pub odometry: OdometrySpec,
    /// Robot time to simulate, seconds (default: 60).
    pub duration_s: f64,
    /// Seed of every random stream (default: 1).
    pub seed: u64,
    /// Physics time step, seconds (default: 0.01).
    pub physics_dt_s: f64,
}

impl Default for ScenarioSpec {
    fn default() -> Self {
        Self {
            world: String::new(),
            start: StartSpec::default(),
            drive: DriveSpec::default(),
            robot: RobotSpec::default(),
            laser: LaserSpec::default(),
            odometry: OdometrySpec::default(),
            duration_s: 60.0,
            seed: 1,
            physics_dt_s: 0.01,
        }
    }
}

/// A start pose in file units.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartSpec {
    /// Metres (default: 0).
    pub x: f64,
    /// Metres (default: 0).
    pub y: f64,
    /// Degrees counter-clockwise from +x (default: 0).
    pub heading_deg: f64,
}
