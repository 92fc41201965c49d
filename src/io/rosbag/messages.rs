//! The ROS 2 message layouts a replay reads, as their CDR serialization lays them out: fields in
//! declaration order, the `cdr` crate doing the encoding (encapsulation header, endianness,
//! alignment). Only the prefix a replay needs is declared: CDR is read front to back, and the
//! fields after it (an odometry's covariance and twist, a scan's intensities) are left unread.

use serde::de::{Deserializer, SeqAccess, Visitor};
use serde::Deserialize;

use crate::geom::Pose2;

/// The three types read; every other type is counted and skipped.
pub const LASER_SCAN: &str = "sensor_msgs/msg/LaserScan";
pub const ODOMETRY: &str = "nav_msgs/msg/Odometry";
pub const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";

/// `builtin_interfaces/msg/Time`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, PartialOrd, Ord)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// Nanoseconds since the epoch (negative before it).
    pub fn ns(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }
}

/// A CDR string read as a sequence of bytes, so that a corrupt length is refused when the
/// bytes run out instead of being allocated first (the `cdr` crate's own string reader
/// allocates the length it reads). The trailing NUL is dropped; invalid UTF-8 is replaced.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RosString(pub String);

impl<'de> Deserialize<'de> for RosString {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Bytes;
        impl<'de> Visitor<'de> for Bytes {
            type Value = RosString;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a CDR string")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RosString, A::Error> {
                let mut bytes = Vec::new();
                while let Some(b) = seq.next_element::<u8>()? {
                    bytes.push(b);
                }
                if bytes.last() == Some(&0) {
                    bytes.pop();
                }
                Ok(RosString(String::from_utf8_lossy(&bytes).into_owned()))
            }
        }
        deserializer.deserialize_seq(Bytes)
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: RosString,
}

/// `sensor_msgs/msg/LaserScan` up to its ranges (intensities are not read).
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct LaserScanMsg {
    pub header: Header,
    pub angle_min: f32,
    pub angle_max: f32,
    pub angle_increment: f32,
    pub time_increment: f32,
    pub scan_time: f32,
    pub range_min: f32,
    pub range_max: f32,
    pub ranges: Vec<f32>,
}

/// `geometry_msgs/msg/Vector3` and `Point`: the same layout.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// `geometry_msgs/msg/Pose` and `Transform`: a translation, then a rotation.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub struct Pose3 {
    pub translation: Vector3,
    pub rotation: Quaternion,
}

impl Pose3 {
    pub fn is_finite(&self) -> bool {
        let (t, q) = (self.translation, self.rotation);
        [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
            .iter()
            .all(|v| v.is_finite())
    }

    /// The planar pose: x, y and the yaw of the rotation (REP 103's z-up frames).
    pub fn planar(&self) -> Pose2 {
        let q = self.rotation;
        let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        Pose2::new(self.translation.x, self.translation.y, yaw)
    }
}

/// `nav_msgs/msg/Odometry` up to its pose (covariance and twist are not read).
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct OdometryMsg {
    pub header: Header,
    pub child_frame_id: RosString,
    pub pose: Pose3,
}

/// `geometry_msgs/msg/TransformStamped`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: RosString,
    pub transform: Pose3,
}

/// `tf2_msgs/msg/TFMessage`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}

/// Decodes one CDR message (its 4-byte encapsulation header first), reading no further than
/// `data`; the error says what was wrong.
pub fn decode<'de, T: Deserialize<'de>>(data: &[u8]) -> Result<T, String> {
    cdr::deserialize_from::<_, T, _>(data, cdr::Bounded(data.len() as u64))
        .map_err(|e| e.to_string())
}
