//! The sensor stream: what the mapping stack consumes, from the simulator or from a log alike.

use std::fmt;

use crate::geom::Pose2;

/// One planar laser scan: ranges in metres, beam `i` at `start_angle_rad + i · angle_step_rad`
/// in the laser's frame (counter-clockwise, so for an LMS200 from −90° on the right to +90°).
///
/// A reading that is not finite or is at or above `max_range_m` is a no-return: it says the beam
/// met nothing up to the maximum, and marks nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct LaserScan {
    pub start_angle_rad: f64,
    pub angle_step_rad: f64,
    pub max_range_m: f64,
    pub ranges_m: Vec<f64>,
    /// Where the laser sits on the robot.
    pub robot_from_laser: Pose2,
}

impl LaserScan {
    pub fn beam_angle_rad(&self, i: usize) -> f64 {
        self.start_angle_rad + i as f64 * self.angle_step_rad
    }

    pub fn is_return(&self, range_m: f64) -> bool {
        range_m.is_finite() && range_m >= 0.0 && range_m < self.max_range_m
    }
}

/// One timestamped scan with the poses that go with it.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorFrame {
    pub time_s: f64,
    /// The decimals a log wrote `time_s` with (6, microseconds, for the simulator): poses.txt
    /// writes the stamp back as the log gave it, so that a relations file's stamps find it.
    pub time_decimals: u8,
    pub scan: LaserScan,
    /// The robot's pose by odometry (drifts).
    pub odom: Pose2,
    /// The odometry a log wrote in the scan line itself, where it has one: the logger's pairing
    /// of odometry with this scan. In a log whose scans were written out of step with its ODOM
    /// stream (the rebuilt Intel log, at about 3 % of its scans) it agrees with the scan where
    /// `odom` does not, so the pose estimator takes its increments from it.
    pub scan_odom: Option<Pose2>,
    /// The true pose, where the simulator knows it.
    pub truth: Option<Pose2>,
    /// A corrected pose, where a log carries one (SLAM-corrected logs).
    pub corrected: Option<Pose2>,
}

impl SensorFrame {
    /// The frame's timestamp with its decimals.
    pub fn stamp(&self) -> Stamp {
        Stamp {
            time_s: self.time_s,
            decimals: self.time_decimals,
        }
    }
}

/// A timestamp with the number of decimals its log wrote, so that it is written back the same:
/// `976052857.337530` stays that, `0.2` stays `0.2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stamp {
    pub time_s: f64,
    pub decimals: u8,
}

impl Stamp {
    /// A stamp written as decimal digits with an optional sign and point (`976052857.337530`,
    /// `0.2`, `12`), finite, with at most 255 decimals; `None` for anything else (`1e3`, `inf`).
    /// Display gives the text back for any stamp with no `+`, no needless leading zero and at
    /// most 15 significant digits (an `f64` holds 15 exactly): every CARMEN log's.
    pub fn parse(text: &str) -> Option<Stamp> {
        let unsigned = text.strip_prefix(['-', '+']).unwrap_or(text);
        let (whole, fraction) = unsigned.split_once('.').unwrap_or((unsigned, ""));
        let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        if (whole.is_empty() && fraction.is_empty()) || !digits(whole) || !digits(fraction) {
            return None;
        }
        let decimals = u8::try_from(fraction.len()).ok()?;
        let time_s: f64 = text.parse().ok()?;
        time_s.is_finite().then_some(Stamp { time_s, decimals })
    }
}

impl fmt::Display for Stamp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.*}", usize::from(self.decimals), self.time_s)
    }
}
