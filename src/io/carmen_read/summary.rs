use std::collections::BTreeMap;

use serde::Serialize;

use super::line::LaserParam;
use crate::geom::Pose2;

/// The front laser's PARAM lines, as far as the log has given them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LaserParams {
    /// `robot_frontlaser_offset`, metres ahead of the robot's centre (absent: 0).
    pub front_offset_m: Option<f64>,
    /// `robot_frontlaser_side_offset`, metres to the left (absent: 0).
    pub front_side_offset_m: Option<f64>,
    /// `robot_frontlaser_angular_offset`, radians (absent: 0).
    pub front_angular_offset_rad: Option<f64>,
    /// `robot_front_laser_max`, metres: readings at or above it are no-returns.
    pub front_max_range_m: Option<f64>,
    /// `laser_front_laser_resolution`, degrees. Reported only: a FLASER line's beam step follows
    /// from its reading count, as in CARMEN's own reader.
    pub front_resolution_deg: Option<f64>,
}

impl LaserParams {
    pub(crate) fn apply(&mut self, param: LaserParam) {
        match param {
            LaserParam::FrontOffsetM(v) => self.front_offset_m = Some(v),
            LaserParam::FrontSideOffsetM(v) => self.front_side_offset_m = Some(v),
            LaserParam::FrontAngularOffsetRad(v) => self.front_angular_offset_rad = Some(v),
            LaserParam::FrontMaxRangeM(v) => self.front_max_range_m = Some(v),
            LaserParam::FrontResolutionDeg(v) => self.front_resolution_deg = Some(v),
        }
    }

    /// Where the front laser sits on the robot, with `front_offset_m` overriding the log's offset
    /// ahead of the centre.
    pub fn robot_from_front_laser(&self, front_offset_m: Option<f64>) -> Pose2 {
        Pose2::new(
            front_offset_m.or(self.front_offset_m).unwrap_or(0.0),
            self.front_side_offset_m.unwrap_or(0.0),
            self.front_angular_offset_rad.unwrap_or(0.0),
        )
    }
}

/// What a read saw besides the frames: counts by line type, the log's time span, its laser
/// parameters. Complete once the reader has returned its last frame. Serialized as a replay's
/// `report.json` `log` section has it (the time span is in `timing`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LogSummary {
    /// Lines read, blank and comment lines included.
    pub lines: u64,
    /// Scans turned into frames (FLASER and ROBOTLASER1 lines).
    pub scans: usize,
    pub odom_lines: usize,
    pub truepos_lines: usize,
    pub param_lines: usize,
    /// `#` lines.
    pub comment_lines: usize,
    /// Lines of other types (NEFF, RLASER, SYNC…), by tag: skipped.
    pub skipped: BTreeMap<String, usize>,
    /// Malformed lines skipped in lenient mode.
    #[serde(rename = "skipped_malformed")]
    pub malformed_lines: usize,
    /// The first of them, for a message.
    pub first_malformed_line: Option<u64>,
    /// Earliest and latest scan timestamps, seconds.
    #[serde(skip)]
    pub scan_time_span_s: Option<(f64, f64)>,
    pub laser: LaserParams,
}

impl LogSummary {
    /// Seconds from the earliest scan to the latest; `None` when that span is not positive, as in
    /// logs whose timestamps are all zero, so that a real-time factor (duration / processing time)
    /// is reported as unknown instead of dividing by zero or claiming 0×.
    pub fn duration_s(&self) -> Option<f64> {
        self.scan_time_span_s
            .map(|(first, last)| last - first)
            .filter(|d| *d > 0.0)
    }

    pub(crate) fn saw_scan_at(&mut self, time_s: f64) {
        self.scans += 1;
        self.scan_time_span_s = Some(match self.scan_time_span_s {
            None => (time_s, time_s),
            Some((first, last)) => (first.min(time_s), last.max(time_s)),
        });
    }

    pub(crate) fn skip(&mut self, tag: &str) {
        match self.skipped.get_mut(tag) {
            Some(n) => *n += 1,
            None => {
                self.skipped.insert(tag.to_string(), 1);
            }
        }
    }
}
