//! The SICK LMS200: beam geometry, rate and mounting.

use serde::{Deserialize, Serialize};

use super::noise::{LaserNoise, LaserNoiseSpec};
use super::settings::{in_range, SettingsError};
use crate::geom::Pose2;

/// Laser settings (an LMS200 in mm mode by default).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserSpec {
    /// Number of beams, spread evenly over the field of view with one at each end
    /// (default: 361, i.e. 0.5°; the LMS200 also does 181 at 1°).
    pub beams: usize,
    /// Field of view in degrees, centred on the laser's x axis (default: 180).
    pub fov_deg: f64,
    /// Maximum range in metres; farther means no return (default: 8.192, mm mode; 81.92 in cm mode).
    pub max_range_m: f64,
    /// Scans per second (default: 5; the LMS200 does 5-75, the paper ran at about 2).
    pub rate_hz: f64,
    /// Mounting on the robot: (x forward m, y left m, heading degrees) (default: (0.16, 0, 0)).
    pub mount: (f64, f64, f64),
    /// Range noise (default: LMS200-like, see [`LaserNoiseSpec`]).
    pub noise: LaserNoiseSpec,
}

impl Default for LaserSpec {
    fn default() -> Self {
        Self {
            beams: 361,
            fov_deg: 180.0,
            max_range_m: 8.192,
            rate_hz: 5.0,
            mount: (0.16, 0.0, 0.0),
            noise: LaserNoiseSpec::default(),
        }
    }
}

/// Validated laser settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Laser {
    pub beams: usize,
    pub start_angle_rad: f64,
    pub angle_step_rad: f64,
    pub max_range_m: f64,
    pub rate_hz: f64,
    pub robot_from_laser: Pose2,
    pub noise: LaserNoise,
}

/// Most beams a scan may have (an LMS200 at 0.25° over 100° has 401; this leaves room).
pub const MAX_BEAMS: usize = 4000;

impl TryFrom<&LaserSpec> for Laser {
    type Error = SettingsError;

    fn try_from(s: &LaserSpec) -> Result<Self, SettingsError> {
        let beams = in_range("laser.beams", s.beams as f64, 2.0, MAX_BEAMS as f64)? as usize;
        let fov_rad = in_range("laser.fov_deg", s.fov_deg, 1.0, 360.0)?.to_radians();
        Ok(Laser {
            beams,
            start_angle_rad: -fov_rad / 2.0,
            angle_step_rad: fov_rad / (beams - 1) as f64,
            max_range_m: in_range("laser.max_range_m", s.max_range_m, 0.1, 100.0)?,
            rate_hz: in_range("laser.rate_hz", s.rate_hz, 0.1, 100.0)?,
            robot_from_laser: Pose2::new(
                in_range("laser.mount.0", s.mount.0, -5.0, 5.0)?,
                in_range("laser.mount.1", s.mount.1, -5.0, 5.0)?,
                in_range("laser.mount.2", s.mount.2, -360.0, 360.0)?.to_radians(),
            ),
            noise: LaserNoise::try_from(&s.noise)?,
        })
    }
}

impl Laser {
    /// Field of view, radians.
    pub fn fov_rad(&self) -> f64 {
        self.angle_step_rad * (self.beams - 1) as f64
    }

    pub fn beam_angle_rad(&self, i: usize) -> f64 {
        self.start_angle_rad + i as f64 * self.angle_step_rad
    }
}
