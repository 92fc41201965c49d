use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use flate2::bufread::MultiGzDecoder;

use super::error::{CarmenError, LineKind};
use super::line::{parse_record, RawScan, Record, TimedPose};
use super::settings::LogOptions;
use super::summary::LogSummary;
use crate::frame::{LaserScan, SensorFrame};
use crate::geom::{wrap_angle, Pose2};

/// CARMEN's own reader's maximum for FLASER lines, which carry none: below every no-return value
/// of the LMS200 logs (81.83, 81.91), so those are no-returns.
pub const FLASER_DEFAULT_MAX_RANGE_M: f64 = 80.0;

const READ_BUFFER_BYTES: usize = 1 << 16;

/// Streams the frames of a CARMEN log, one line at a time.
///
/// Yields every scan as a [`SensorFrame`] in file order, then `None`; a log with no scan ends
/// with [`CarmenError::NoScans`]. After an error (outside lenient mode) it yields nothing more.
/// The odometry pose of a scan is the ODOM stream interpolated at the scan's time between the
/// ODOM lines just before and just after it (the latest one where none follows before the next
/// scan, or where their timestamps do not bracket the scan's), and the scan line's own odometry
/// where no ODOM line came before it. So one scan at most waits for the next line.
pub struct CarmenReader<'a> {
    input: Box<dyn BufRead + 'a>,
    path: PathBuf,
    options: LogOptions,
    buf: Vec<u8>,
    summary: LogSummary,
    last_odom: Option<TimedPose>,
    last_truth: Option<Pose2>,
    /// A scan waiting for the next ODOM line, with the ODOM line before it.
    pending: Option<(SensorFrame, Option<TimedPose>)>,
    ready: Option<SensorFrame>,
    done: bool,
}

/// A whole log read into memory.
#[derive(Clone, Debug, PartialEq)]
pub struct CarmenLog {
    pub frames: Vec<SensorFrame>,
    pub summary: LogSummary,
}

/// Reads a whole log, plain or gzip-compressed.
pub fn read_log(path: &Path, options: LogOptions) -> Result<CarmenLog, CarmenError> {
    let mut reader = CarmenReader::open(path, options)?;
    let frames = reader.by_ref().collect::<Result<Vec<_>, _>>()?;
    Ok(CarmenLog {
        frames,
        summary: reader.into_summary(),
    })
}

impl CarmenReader<'static> {
    /// Opens a log file, gzip-compressed or not (told by its first bytes, not its name).
    pub fn open(path: &Path, options: LogOptions) -> Result<Self, CarmenError> {
        let file = File::open(path).map_err(|source| CarmenError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        CarmenReader::from_reader(
            BufReader::with_capacity(READ_BUFFER_BYTES, file),
            path,
            options,
        )
    }
}

impl<'a> CarmenReader<'a> {
    /// Reads a log from any buffered input, gzip-compressed or not; `path` names it in errors.
    pub fn from_reader(
        mut input: impl BufRead + 'a,
        path: impl Into<PathBuf>,
        options: LogOptions,
    ) -> Result<Self, CarmenError> {
        let path = path.into();
        let gzip = match input.fill_buf() {
            Ok(head) => head.starts_with(&[0x1f, 0x8b]),
            Err(source) => return Err(CarmenError::Io { path, source }),
        };
        let input: Box<dyn BufRead + 'a> = if gzip {
            Box::new(BufReader::with_capacity(
                READ_BUFFER_BYTES,
                MultiGzDecoder::new(input),
            ))
        } else {
            Box::new(input)
        };
        Ok(Self {
            input,
            path,
            options,
            buf: Vec::with_capacity(4096),
            summary: LogSummary::default(),
            last_odom: None,
            last_truth: None,
            pending: None,
            ready: None,
            done: false,
        })
    }

    /// Counts so far; complete after the last frame.
    pub fn summary(&self) -> &LogSummary {
        &self.summary
    }

    pub fn into_summary(self) -> LogSummary {
        self.summary
    }

    /// Reads one line; `Ok(false)` at the end of the input.
    fn step(&mut self) -> Result<bool, CarmenError> {
        self.buf.clear();
        let n = self
            .input
            .read_until(b'\n', &mut self.buf)
            // Errors mid-stream (a cut gzip file) say the line they stopped at.
            .map_err(|source| CarmenError::ReadLine {
                path: self.path.clone(),
                line: self.summary.lines + 1,
                source,
            })?;
        if n == 0 {
            return Ok(false);
        }
        self.summary.lines += 1;
        let line = self.summary.lines;
        let record = match std::str::from_utf8(&self.buf) {
            Err(_) => Err(CarmenError::NotText {
                path: self.path.clone(),
                line,
            }),
            Ok(text) => {
                let tag = text.split_ascii_whitespace().next().unwrap_or("");
                if tag.is_empty() {
                    return Ok(true);
                }
                if tag.starts_with('#') {
                    self.summary.comment_lines += 1;
                    return Ok(true);
                }
                match LineKind::from_tag(tag) {
                    None => {
                        self.summary.skip(tag);
                        return Ok(true);
                    }
                    Some(kind) => parse_record(kind, text, &self.path, line),
                }
            }
        };
        match record {
            Ok(record) => self.take(record),
            Err(_) if self.options.lenient => {
                self.summary.malformed_lines += 1;
                self.summary.first_malformed_line.get_or_insert(line);
            }
            Err(err) => return Err(err),
        }
        Ok(true)
    }

    fn take(&mut self, record: Record) {
        match record {
            Record::Scan(raw) => {
                self.ready = self.pending.take().map(|(frame, _)| frame);
                self.summary.saw_scan_at(raw.time_s);
                self.pending = Some((self.frame(raw), self.last_odom));
            }
            Record::Odom(next) => {
                self.summary.odom_lines += 1;
                if let Some((mut frame, prev)) = self.pending.take() {
                    if let Some(prev) = prev {
                        frame.odom = interpolate(prev, next, frame.time_s);
                    }
                    self.ready = Some(frame);
                }
                self.last_odom = Some(next);
            }
            Record::TruePos(truth) => {
                self.summary.truepos_lines += 1;
                self.last_truth = Some(truth.pose);
            }
            Record::Param(param) => {
                self.summary.param_lines += 1;
                self.summary.laser.apply(param);
            }
            Record::OtherParam => self.summary.param_lines += 1,
        }
    }

    /// A scan line's frame, its odometry the latest ODOM line's (refined when the next one comes).
    fn frame(&self, raw: RawScan) -> SensorFrame {
        let n = raw.ranges_m.len();
        let (start_angle_rad, angle_step_rad, log_max_range_m, robot_from_laser) =
            match raw.described {
                Some((geometry, robot_from_laser)) => (
                    geometry.start_angle_rad,
                    geometry.angle_step_rad,
                    geometry.max_range_m,
                    robot_from_laser,
                ),
                None => {
                    let (start, step) = flaser_beams(n, self.options.first_beam_angle_rad);
                    let laser = &self.summary.laser;
                    (
                        start,
                        step,
                        laser
                            .front_max_range_m
                            .unwrap_or(FLASER_DEFAULT_MAX_RANGE_M),
                        laser.robot_from_front_laser(self.options.front_laser_offset_m),
                    )
                }
            };
        SensorFrame {
            time_s: raw.time_s,
            time_decimals: raw.time_decimals,
            odom: self.last_odom.map_or(raw.odom, |odom| odom.pose),
            scan_odom: Some(raw.odom),
            truth: self.last_truth,
            // The robot's logged pose is where it must be for its laser to land on the logged pose.
            corrected: Some(raw.world_from_laser.compose(&robot_from_laser.inverse())),
            scan: LaserScan {
                start_angle_rad,
                angle_step_rad,
                max_range_m: self.options.max_range_m.unwrap_or(log_max_range_m),
                ranges_m: raw.ranges_m,
                robot_from_laser,
            },
        }
    }
}

/// The first beam's angle and the step of a FLASER line of `n` readings over 180°, as CARMEN's
/// reader has them: 180 and 360 readings are 1° and 0.5° apart, starting at `first_open_rad`;
/// any other count spans −90°..+90° inclusive.
pub fn flaser_beams(n: usize, first_open_rad: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    match n {
        180 | 360 => (first_open_rad, PI / n as f64),
        0 | 1 => (-FRAC_PI_2, 0.0),
        _ => (-FRAC_PI_2, PI / (n - 1) as f64),
    }
}

/// The pose between two ODOM lines at `time_s` where their timestamps bracket it, else the
/// earlier one's (corrected logs write re-anchoring ODOM lines stamped 0 after each scan).
fn interpolate(prev: TimedPose, next: TimedPose, time_s: f64) -> Pose2 {
    let span = next.time_s - prev.time_s;
    if !(span > 0.0 && prev.time_s <= time_s && time_s <= next.time_s) {
        return prev.pose;
    }
    let f = (time_s - prev.time_s) / span;
    let (a, b) = (prev.pose, next.pose);
    Pose2::new(
        a.x + f * (b.x - a.x),
        a.y + f * (b.y - a.y),
        wrap_angle(a.theta + f * wrap_angle(b.theta - a.theta)),
    )
}

impl Iterator for CarmenReader<'_> {
    type Item = Result<SensorFrame, CarmenError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            if let Some(frame) = self.ready.take() {
                return Some(Ok(frame));
            }
            if self.done {
                return None;
            }
            match self.step() {
                Ok(true) => {}
                Ok(false) => {
                    self.done = true;
                    self.ready = self.pending.take().map(|(frame, _)| frame);
                    if self.ready.is_none() && self.summary.scans == 0 {
                        return Some(Err(CarmenError::NoScans {
                            path: self.path.clone(),
                            lines: self.summary.lines,
                        }));
                    }
                }
                Err(err) => {
                    self.done = true;
                    self.pending = None;
                    return Some(Err(err));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn interpolation_takes_the_short_way_across_pi() {
        let at = |time_s, theta| TimedPose {
            time_s,
            pose: Pose2::new(0.0, 0.0, theta),
        };
        let mid = interpolate(at(0.0, PI - 0.1), at(1.0, -PI + 0.1), 0.5);
        assert!((mid.theta.abs() - PI).abs() < 1e-12, "{mid:?}");
        // Timestamps that do not bracket the scan (re-anchoring lines stamped 0) give the earlier.
        let latest = interpolate(at(5.0, 0.3), at(0.0, 0.9), 5.0);
        assert_eq!(latest.theta, 0.3);
        let zeros = interpolate(at(0.0, 0.3), at(0.0, 0.9), 0.0);
        assert_eq!(zeros.theta, 0.3);
    }

    #[test]
    fn flaser_counts_and_steps() {
        let deg = |d: f64| d.to_radians();
        assert_eq!(flaser_beams(181, 0.0), (-PI / 2.0, deg(1.0)));
        assert_eq!(flaser_beams(180, -1.0), (-1.0, deg(1.0)));
        assert_eq!(flaser_beams(360, -1.0), (-1.0, deg(0.5)));
        assert_eq!(flaser_beams(1, -1.0), (-PI / 2.0, 0.0));
    }
}
