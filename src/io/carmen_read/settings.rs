use serde::{Deserialize, Serialize};

use crate::frame::SensorFrame;
use crate::geom::Pose2;

/// Which pose places a scan in the map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseSource {
    /// The best pose the log gives for the scan: the simulator's TRUEPOS where the log has one
    /// (a simulated log, whose scan lines carry odometry as a raw log's do), else the pose written
    /// in the scan line: SLAM-corrected in a corrected log, odometry in a raw one.
    #[default]
    Logged,
    /// The ODOM stream at the scan's time, or the scan line's odometry fields where the log has
    /// no ODOM lines before the scan.
    Odometry,
    /// Estimated by the replay (`thinmap::localization`), from the odometry as above: the
    /// reader gives the odometry, which is the estimator's prior.
    Slam,
}

impl PoseSource {
    /// The name settings files and report.json give it.
    pub fn name(self) -> &'static str {
        match self {
            PoseSource::Logged => "logged",
            PoseSource::Odometry => "odometry",
            PoseSource::Slam => "slam",
        }
    }

    /// The robot's pose in the world by this source: `world_from_robot` (for `Slam`, the
    /// odometry the estimator starts from).
    pub fn world_from_robot(self, frame: &SensorFrame) -> Pose2 {
        match self {
            PoseSource::Logged => frame.truth.or(frame.corrected).unwrap_or(frame.odom),
            PoseSource::Odometry | PoseSource::Slam => frame.odom,
        }
    }
}

/// How a CARMEN log is read, as written in a settings file or given as flags.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogSettings {
    /// Which pose places a scan in the map (default: `logged`).
    pub poses: PoseSource,
    /// Degrees: the first beam's angle for FLASER lines of 180 or 360 readings, which cover 180°
    /// without both ends and so leave it open; in [−180, 180] (default: −90, CARMEN's own reader's
    /// choice, which drops the +90° beam of a 181-beam scan: see the module documentation).
    pub first_beam_angle_deg: f64,
    /// Metres: overrides every scan's maximum range (readings at or above it are no-returns);
    /// positive, or none to take it from the log (default: none).
    pub max_range_m: Option<f64>,
    /// Metres: overrides the front laser's offset ahead of the robot's centre for FLASER lines
    /// (PARAM `robot_frontlaser_offset`), for raw logs that do not write it; finite, or none
    /// (default: none).
    pub front_laser_offset_m: Option<f64>,
    /// Skip malformed lines and count them instead of failing on the first (default: false).
    pub lenient: bool,
}

impl Default for LogSettings {
    fn default() -> Self {
        Self {
            poses: PoseSource::Logged,
            first_beam_angle_deg: -90.0,
            max_range_m: None,
            front_laser_offset_m: None,
            lenient: false,
        }
    }
}

/// Validated [`LogSettings`], angles in radians. `poses` is for the consumer: every frame carries
/// both its odometry and its logged pose, and [`PoseSource::world_from_robot`] picks one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogOptions {
    pub poses: PoseSource,
    pub first_beam_angle_rad: f64,
    pub max_range_m: Option<f64>,
    pub front_laser_offset_m: Option<f64>,
    pub lenient: bool,
}

impl Default for LogOptions {
    fn default() -> Self {
        Self {
            poses: PoseSource::Logged,
            first_beam_angle_rad: -std::f64::consts::FRAC_PI_2,
            max_range_m: None,
            front_laser_offset_m: None,
            lenient: false,
        }
    }
}

/// A log setting outside its bounds: the crate's one range error.
pub type LogSettingsError = crate::out_of_range::OutOfRange;

fn checked(
    field: &'static str,
    value: f64,
    expected: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, LogSettingsError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(LogSettingsError::new(
            field,
            value,
            format!("a finite number {expected}"),
        ))
    }
}

impl TryFrom<LogSettings> for LogOptions {
    type Error = LogSettingsError;

    fn try_from(s: LogSettings) -> Result<Self, Self::Error> {
        let first = checked(
            "first_beam_angle_deg",
            s.first_beam_angle_deg,
            "in [-180, 180]",
            |v| (-180.0..=180.0).contains(&v),
        )?;
        let max_range_m = s
            .max_range_m
            .map(|v| checked("max_range_m", v, "> 0", |v| v > 0.0))
            .transpose()?;
        let front_laser_offset_m = s
            .front_laser_offset_m
            .map(|v| {
                checked("front_laser_offset_m", v, "in [-10, 10]", |v| {
                    v.abs() <= 10.0
                })
            })
            .transpose()?;
        Ok(Self {
            poses: s.poses,
            first_beam_angle_rad: first.to_radians(),
            max_range_m,
            front_laser_offset_m,
            lenient: s.lenient,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_to_the_default_options() {
        assert_eq!(
            LogOptions::try_from(LogSettings::default()),
            Ok(LogOptions::default())
        );
    }

    #[test]
    fn out_of_bounds_settings_name_their_field() {
        let bad = [
            LogSettings {
                first_beam_angle_deg: f64::NAN,
                ..LogSettings::default()
            },
            LogSettings {
                max_range_m: Some(0.0),
                ..LogSettings::default()
            },
            LogSettings {
                front_laser_offset_m: Some(f64::INFINITY),
                ..LogSettings::default()
            },
        ];
        let fields: Vec<_> = bad
            .into_iter()
            .map(|s| LogOptions::try_from(s).map_err(|e| e.field.clone()))
            .collect();
        assert_eq!(
            fields,
            [
                Err("first_beam_angle_deg".to_owned()),
                Err("max_range_m".to_owned()),
                Err("front_laser_offset_m".to_owned())
            ]
        );
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let err = ron::from_str::<LogSettings>("(poses: odometry, beams: 3)");
        assert!(err.is_err());
        let ok: LogSettings = ron::from_str("(poses: odometry, lenient: true)").unwrap();
        assert_eq!(ok.poses, PoseSource::Odometry);
        assert!(ok.lenient);
    }
}
