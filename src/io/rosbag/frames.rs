//! A bag's scans as [`SensorFrame`]s: the topics picked, the robot's poses and the laser's
//! mounting read in a first pass, then the scans streamed in a second.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::messages::{
    decode, LaserScanMsg, OdometryMsg, TfMessage, Time, LASER_SCAN, ODOMETRY, TF_MESSAGE,
};
use super::storage::{Bag, Compression, Messages, RawMessage, StorageKind, Topic};
use super::tf::{Mount, PoseTrack, TfTree};
use super::BagError;
use crate::frame::{LaserScan, SensorFrame};
use crate::geom::Pose2;
use crate::io::carmen_read::{LogOptions, PoseSource};

/// REP 105's frame names: the odometry frame, and the robot's where no odometry names it.
const ODOM_FRAME: &str = "odom";
/// REP 105's world-fixed frame, which a SLAM or localization node publishes as `map → odom`.
const MAP_FRAME: &str = "map";
const BASE_FRAME: &str = "base_link";

/// Which topics to read, where the bag has more than one of a type (`--scan-topic`,
/// `--odom-topic`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BagTopics {
    pub scan: Option<String>,
    pub odom: Option<String>,
}

/// What a replay read from a bag: report.json's `log`.
#[derive(Clone, Debug, Serialize)]
pub struct BagSummary {
    pub format: &'static str,
    pub storage: StorageKind,
    /// rosbag2's own compression: none, of each file whole, or of each message.
    pub compression: Compression,
    pub files: usize,
    pub topics: Vec<Topic>,
    pub scan_topic: String,
    /// Where the robot's pose came from: an odometry topic, or `/tf` (`odom → base_link`);
    /// for `--poses logged` in a bag with `/tf`'s `map → odom`, that transform composed with it.
    pub poses_from: String,
    pub base_frame: String,
    /// The scans' frame and how it sits on the robot (`/tf_static`, else `/tf`).
    pub laser_frame: String,
    pub laser_mount: MountFacts,
    /// Scans turned into frames.
    pub scans: usize,
    /// Scans whose stamp is outside the poses' time span, skipped.
    pub scans_without_pose: usize,
    /// Readings REP 117 calls invalid (NaN, −∞, below `range_min` or above `range_max`),
    /// ignored; +∞ readings are no-returns.
    pub readings_discarded: u64,
    #[serde(skip)]
    pub scan_time_span_s: Option<(f64, f64)>,
}

/// The laser's mounting as report.json gives it.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct MountFacts {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_deg: f64,
    pub upside_down: bool,
}

impl BagSummary {
    /// Seconds from the first scan to the last; none when that is not positive.
    pub fn duration_s(&self) -> Option<f64> {
        self.scan_time_span_s
            .map(|(first, last)| last - first)
            .filter(|d| *d > 0.0)
    }
}

/// The robot's motion, and what the first pass learnt about the bag.
struct FirstPass {
    topics: Vec<Topic>,
    /// Odometry topic name → its poses and the robot frame it names.
    odometry: BTreeMap<String, (PoseTrack, String)>,
    /// `odom → child` on `/tf`, by child.
    tf_motion: BTreeMap<String, PoseTrack>,
    /// `map → odom` on `/tf`: the correction a SLAM node running on the robot published.
    map_from_odom: PoseTrack,
    tree: TfTree,
}

/// Streams a rosbag2's scans as frames. Every frame's `odom` is the robot's pose at the scan's
/// stamp (its header's). Where `/tf` has `map → odom`, that composed with it is the frame's
/// `corrected` pose, which [`PoseSource::Logged`] places it at, as a corrected CARMEN log's.
pub struct BagReader {
    path: PathBuf,
    options: LogOptions,
    scans: Messages,
    scan_topic: String,
    track: PoseTrack,
    map_from_odom: PoseTrack,
    tree: TfTree,
    /// Laser frame → its mounting, as first looked up.
    mounts: BTreeMap<String, Mount>,
    summary: BagSummary,
    failed: bool,
}

/// A message error at `raw`.
fn message_error(path: &Path, topic: &str, raw: &RawMessage, message: String) -> BagError {
    BagError::Message {
        path: path.to_owned(),
        topic: topic.to_owned(),
        index: raw.index,
        message,
    }
}

/// The bag's topics and their types, for an error that must say what there is.
fn listed(topics: &[Topic]) -> String {
    let all: Vec<String> = (topics.iter())
        .map(|t| format!("{} ({})", t.name, t.type_name))
        .collect();
    if all.is_empty() {
        "none".to_owned()
    } else {
        all.join(", ")
    }
}

fn first_pass(bag: &Bag) -> Result<FirstPass, BagError> {
    let mut pass = FirstPass {
        topics: Vec::new(),
        odometry: BTreeMap::new(),
        tf_motion: BTreeMap::new(),
        map_from_odom: PoseTrack::default(),
        tree: TfTree::default(),
    };
    let mut messages = bag.messages(None);
    while let Some(raw) = messages.next() {
        let raw = raw?;
        let topic = &messages.topics[raw.topic];
        let bad = |m: String| message_error(&bag.path, &topic.name, &raw, m);
        let read = [LASER_SCAN, ODOMETRY, TF_MESSAGE].contains(&topic.type_name.as_str());
        if read && topic.encoding != "cdr" {
            return Err(bad(format!(
                "message encoding {:?}: expected cdr",
                topic.encoding
            )));
        }
        match topic.type_name.as_str() {
            ODOMETRY => {
                let odometry: OdometryMsg = decode(&raw.data).map_err(bad)?;
                let (track, child) = pass.odometry.entry(topic.name.clone()).or_default();
                track.push(odometry.header.stamp.ns(), odometry.pose.planar());
                if child.is_empty() {
                    child.clone_from(&odometry.child_frame_id.0);
                }
            }
            TF_MESSAGE => {
                let tf: TfMessage = decode(&raw.data).map_err(bad)?;
                for t in &tf.transforms {
                    let (parent, child) = (&t.header.frame_id.0, &t.child_frame_id.0);
                    let moving = topic.name != "/tf_static";
                    if parent == ODOM_FRAME && moving {
                        let track = pass.tf_motion.entry(child.clone()).or_default();
                        track.push(t.header.stamp.ns(), t.transform.planar());
                    } else if parent == MAP_FRAME && child == ODOM_FRAME && moving {
                        (pass.map_from_odom).push(t.header.stamp.ns(), t.transform.planar());
                    } else if !pass.tree.add(parent, child, &t.transform) {
                        return Err(bad(format!(
                            "the transform {parent} → {child} is not finite or not a rotation"
                        )));
                    }
                }
            }
            _ => {}
        }
    }
    pass.topics = messages.topics;
    Ok(pass)
}

/// The one topic of `type_name`, or the one `chosen`; an error lists the candidates.
fn pick_topic(
    path: &Path,
    topics: &[Topic],
    type_name: &'static str,
    chosen: Option<&str>,
    flag: &'static str,
) -> Result<Option<String>, BagError> {
    let of_type: Vec<&Topic> = topics.iter().filter(|t| t.type_name == type_name).collect();
    match chosen {
        Some(name) => match topics.iter().find(|t| t.name == name) {
            Some(t) if t.type_name == type_name => Ok(Some(name.to_owned())),
            found => Err(BagError::Topic {
                path: path.to_owned(),
                message: format!(
                    "{flag} {name}: {}; expected a {type_name} topic; the bag has: {}",
                    found.map_or("no such topic".to_owned(), |t| format!(
                        "of type {}",
                        t.type_name
                    )),
                    listed(topics)
                ),
            }),
        },
        None => match of_type.as_slice() {
            [] => Ok(None),
            [one] => Ok(Some(one.name.clone())),
            many => Err(BagError::Topic {
                path: path.to_owned(),
                message: format!(
                    "{} topics of type {type_name} ({}): pick one with {flag}",
                    many.len(),
                    many.iter()
                        .map(|t| t.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }),
        },
    }
}

/// The robot's poses, its frame and where they came from: the odometry topic, else `/tf`'s
/// `odom → base_link` (or `odom →` its one child).
fn robot_motion(
    path: &Path,
    pass: &mut FirstPass,
    odom_topic: Option<String>,
) -> Result<(PoseTrack, String, String), BagError> {
    Ok(match odom_topic {
        Some(name) => {
            let (track, child) = pass.odometry.remove(&name).unwrap_or_default();
            let base = if child.is_empty() {
                BASE_FRAME.to_owned()
            } else {
                child
            };
            (track, base, name)
        }
        None => {
            let base = match pass.tf_motion.keys().collect::<Vec<_>>().as_slice() {
                [one] => (*one).clone(),
                _ => BASE_FRAME.to_owned(),
            };
            let track = pass
                .tf_motion
                .remove(&base)
                .ok_or_else(|| BagError::Topic {
                    path: path.to_owned(),
                    message: format!(
                        "no robot motion: no {ODOMETRY} topic and no {ODOM_FRAME} → {base} on /tf"
                    ),
                })?;
            (track, base.clone(), format!("/tf {ODOM_FRAME} → {base}"))
        }
    })
}

impl BagReader {
    /// Opens the bag at `path` (a rosbag2 folder, an `.mcap` or a `.db3`) and reads its
    /// motion and transforms; the scans are read as the frames are taken.
    pub fn open(path: &Path, options: LogOptions, topics: &BagTopics) -> Result<Self, BagError> {
        let bag = Bag::open(path)?;
        let mut pass = first_pass(&bag)?;
        let bag_topics = std::mem::take(&mut pass.topics);
        let scan_topic = pick_topic(
            path,
            &bag_topics,
            LASER_SCAN,
            topics.scan.as_deref(),
            "--scan-topic",
        )?
        .ok_or_else(|| BagError::Topic {
            path: path.to_owned(),
            message: format!(
                "no {LASER_SCAN} topic; the bag has: {}",
                listed(&bag_topics)
            ),
        })?;
        let odom_topic = pick_topic(
            path,
            &bag_topics,
            ODOMETRY,
            topics.odom.as_deref(),
            "--odom-topic",
        )?;
        let (mut track, base_frame, mut poses_from) = robot_motion(path, &mut pass, odom_topic)?;
        track.finish();
        pass.map_from_odom.finish();
        if options.poses == PoseSource::Logged && !pass.map_from_odom.is_empty() {
            poses_from = format!("/tf {MAP_FRAME} → {ODOM_FRAME} ∘ {poses_from}");
        }
        let summary = BagSummary {
            format: "rosbag2",
            storage: bag.kind,
            compression: bag.compression,
            files: bag.files.len(),
            topics: bag_topics,
            scan_topic: scan_topic.clone(),
            poses_from,
            base_frame,
            laser_frame: String::new(),
            laser_mount: MountFacts::default(),
            scans: 0,
            scans_without_pose: 0,
            readings_discarded: 0,
            scan_time_span_s: None,
        };
        Ok(BagReader {
            path: path.to_owned(),
            options,
            scans: bag.messages(Some(&scan_topic)),
            scan_topic,
            track,
            map_from_odom: pass.map_from_odom,
            tree: pass.tree,
            mounts: BTreeMap::new(),
            summary,
            failed: false,
        })
    }

    /// What was read; complete once every frame has been taken.
    pub fn into_summary(self) -> BagSummary {
        self.summary
    }

    /// The laser frame's mounting on the robot; the first found is reported.
    fn mount(&mut self, frame_id: &str) -> Option<Mount> {
        if let Some(mount) = self.mounts.get(frame_id) {
            return Some(*mount);
        }
        let base = &self.summary.base_frame;
        let mount = if frame_id == base || frame_id.is_empty() {
            Some(Mount {
                robot_from_laser: Pose2::new(0.0, 0.0, 0.0),
                upside_down: false,
            })
        } else {
            self.tree.mount(base, frame_id)
        }?;
        if self.mounts.is_empty() {
            let p = mount.robot_from_laser;
            self.summary.laser_frame = frame_id.to_owned();
            self.summary.laser_mount = MountFacts {
                x_m: p.x,
                y_m: p.y,
                yaw_deg: p.theta.to_degrees(),
                upside_down: mount.upside_down,
            };
        }
        self.mounts.insert(frame_id.to_owned(), mount);
        Some(mount)
    }

    /// The frame of one scan message; none for a scan outside the poses' span.
    fn frame(&mut self, raw: &RawMessage) -> Result<Option<SensorFrame>, BagError> {
        let bad =
            |reader: &Self, message| message_error(&reader.path, &reader.scan_topic, raw, message);
        let msg: LaserScanMsg = decode(&raw.data).map_err(|m| bad(self, m))?;
        let frame_id = msg.header.frame_id.0.clone();
        let mount = self.mount(&frame_id).ok_or_else(|| {
            bad(self, format!(
                "no transform joins the scan's frame {frame_id:?} to the robot's {:?} on /tf_static or /tf",
                self.summary.base_frame
            ))
        })?;
        let (scan, discarded) =
            laser_scan(&msg, &mount, self.options.max_range_m).map_err(|m| bad(self, m))?;
        self.summary.readings_discarded += discarded;
        let stamp = msg.header.stamp.ns();
        let Some(odom) = self.track.at(stamp) else {
            self.summary.scans_without_pose += 1;
            return Ok(None);
        };
        let corrected = self.map_from_odom.at(stamp).map(|m| m.compose(&odom));
        // A scan before the first correction (or after the last) has no pose in the map frame:
        // placed at its odometry it would sit in another frame.
        let logged = self.options.poses == PoseSource::Logged;
        if logged && corrected.is_none() && !self.map_from_odom.is_empty() {
            self.summary.scans_without_pose += 1;
            return Ok(None);
        }
        let (time_s, time_decimals) = seconds(msg.header.stamp);
        self.summary.scans += 1;
        self.summary.scan_time_span_s = Some(match self.summary.scan_time_span_s {
            None => (time_s, time_s),
            Some((first, last)) => (first.min(time_s), last.max(time_s)),
        });
        Ok(Some(SensorFrame {
            time_s,
            time_decimals,
            scan,
            odom,
            scan_odom: None,
            truth: None,
            corrected,
        }))
    }
}

impl Iterator for BagReader {
    type Item = Result<SensorFrame, BagError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.failed {
            let raw = match self.scans.next()? {
                Ok(raw) => raw,
                Err(e) => {
                    self.failed = true;
                    return Some(Err(e));
                }
            };
            match self.frame(&raw) {
                Ok(Some(frame)) => return Some(Ok(frame)),
                Ok(None) => continue,
                Err(e) => {
                    self.failed = true;
                    return Some(Err(e));
                }
            }
        }
        None
    }
}

/// A stamp in seconds, and the fewest decimals that write its nanoseconds exactly: parsed from
/// that decimal text, so that a stamp a CARMEN log wrote as `32.9068` reads back as the same
/// `f64` the CARMEN reader gives.
fn seconds(stamp: Time) -> (f64, u8) {
    if stamp.sec < 0 {
        return (stamp.ns() as f64 * 1e-9, 9);
    }
    let mut nanos = stamp.nanosec.min(999_999_999);
    let mut decimals = 9u8;
    while decimals > 0 && nanos.is_multiple_of(10) {
        nanos /= 10;
        decimals -= 1;
    }
    let text = match decimals {
        0 => stamp.sec.to_string(),
        d => format!("{}.{:0width$}", stamp.sec, nanos, width = d as usize),
    };
    (text.parse().unwrap_or(f64::NAN), decimals)
}

/// The scan in the robot's frame, its readings as REP 117 defines them, and how many were
/// discarded. Angles must be finite and `angle_increment` non-zero; `max_range_m` (a setting)
/// caps the scan's `range_max`.
fn laser_scan(
    msg: &LaserScanMsg,
    mount: &Mount,
    max_range_m: Option<f64>,
) -> Result<(LaserScan, u64), String> {
    let field = |name: &str, v: f32| format!("{name} = {v}");
    if !msg.angle_min.is_finite() {
        return Err(field("angle_min", msg.angle_min) + ": expected a finite angle");
    }
    if !msg.angle_increment.is_finite() || msg.angle_increment == 0.0 {
        return Err(field("angle_increment", msg.angle_increment)
            + ": expected a finite angle other than 0");
    }
    if !(msg.range_max.is_finite() && msg.range_max > 0.0) {
        return Err(field("range_max", msg.range_max) + ": expected a finite range > 0");
    }
    if !(msg.range_min.is_finite() && msg.range_min >= 0.0 && msg.range_min < msg.range_max) {
        return Err(field("range_min", msg.range_min) + ": expected a range in [0, range_max)");
    }
    let (range_min, range_max) = (f64::from(msg.range_min), f64::from(msg.range_max));
    let mut discarded = 0;
    let ranges_m = (msg.ranges.iter())
        .map(|&r| {
            let r = f64::from(r);
            if r == f64::INFINITY {
                r
            } else if r.is_nan() || r < range_min || r > range_max {
                discarded += 1;
                f64::NAN
            } else {
                r
            }
        })
        .collect();
    // Upside down, the laser's counter-clockwise sweep is clockwise on the robot.
    let sign = if mount.upside_down { -1.0 } else { 1.0 };
    let scan = LaserScan {
        start_angle_rad: sign * f64::from(msg.angle_min),
        angle_step_rad: sign * f64::from(msg.angle_increment),
        max_range_m: max_range_m.map_or(range_max, |m| m.min(range_max)),
        ranges_m,
        robot_from_laser: mount.robot_from_laser,
    };
    Ok((scan, discarded))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::rosbag::messages::Header;

    fn scan(ranges: Vec<f32>) -> LaserScanMsg {
        LaserScanMsg {
            header: Header::default(),
            angle_min: -1.0,
            angle_max: 1.0,
            angle_increment: 0.5,
            time_increment: 0.0,
            scan_time: 0.0,
            range_min: 0.1,
            range_max: 30.0,
            ranges,
        }
    }

    const LEVEL: Mount = Mount {
        robot_from_laser: Pose2 {
            x: 0.1,
            y: 0.0,
            theta: 0.0,
        },
        upside_down: false,
    };

    #[test]
    fn readings_mean_what_rep_117_says() {
        let msg = scan(vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.05,
            31.0,
            2.5,
            30.0,
        ]);
        let (s, discarded) = laser_scan(&msg, &LEVEL, None).unwrap();
        assert_eq!(discarded, 4);
        let r = &s.ranges_m;
        assert!(r[0].is_nan() && r[2].is_nan() && r[3].is_nan() && r[4].is_nan());
        // +∞: nothing within range_max, a no-return that clears free space.
        assert!(r[1].is_infinite() && !s.is_return(r[1]));
        assert!(s.is_return(r[5]));
        // range_max itself is the legacy drivers' no-return.
        assert!(!s.is_return(r[6]));
        assert_eq!(s.max_range_m, 30.0);
        let capped = laser_scan(&msg, &LEVEL, Some(8.0)).unwrap().0;
        assert_eq!(capped.max_range_m, 8.0);
    }

    #[test]
    fn an_upside_down_laser_turns_the_other_way() {
        let flipped = Mount {
            upside_down: true,
            ..LEVEL
        };
        let s = laser_scan(&scan(vec![1.0; 5]), &flipped, None).unwrap().0;
        assert_eq!((s.start_angle_rad, s.angle_step_rad), (1.0, -0.5));
    }

    #[test]
    fn degenerate_angles_and_ranges_are_refused_by_field() {
        let mut msg = scan(vec![1.0]);
        msg.angle_increment = 0.0;
        assert!(laser_scan(&msg, &LEVEL, None)
            .unwrap_err()
            .starts_with("angle_increment = 0"));
        let mut msg = scan(vec![1.0]);
        msg.range_max = f32::NAN;
        assert!(laser_scan(&msg, &LEVEL, None)
            .unwrap_err()
            .starts_with("range_max"));
        let mut msg = scan(vec![1.0]);
        msg.range_min = 40.0;
        assert!(laser_scan(&msg, &LEVEL, None)
            .unwrap_err()
            .starts_with("range_min"));
    }

    #[test]
    fn stamps_keep_their_decimals() {
        let t = |sec, nanosec| seconds(Time { sec, nanosec });
        assert_eq!(t(32, 906_800_000), ("32.9068".parse().unwrap(), 4));
        assert_eq!(t(5, 0), (5.0, 0));
        assert_eq!(t(976_052_857, 337_530_123).1, 9);
    }
}
