//! One log line into one record: tokenising, counting and checking every field.

use std::path::Path;

use super::error::{CarmenError, LineKind};
use super::fields::Cursor;
use crate::geom::Pose2;

const FLASER_LAYOUT: &str =
    "FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp";
const ROBOTLASER1_LAYOUT: &str = "ROBOTLASER1 type start_angle fov resolution max_range accuracy \
     remission_mode n r1..rn m e1..em laser_x laser_y laser_theta robot_x robot_y robot_theta \
     tv rv forward_safety side_safety turn_axis ipc_timestamp host logger_timestamp";
const ODOM_LAYOUT: &str = "ODOM x y theta tv rv accel ipc_timestamp host logger_timestamp";
const TRUEPOS_LAYOUT: &str = "TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta \
     ipc_timestamp host logger_timestamp";
const PARAM_LAYOUT: &str = "PARAM name value [host timestamp]";

/// A laser's own description of its beams (ROBOTLASER1 carries one; FLASER does not).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamGeometry {
    pub start_angle_rad: f64,
    pub angle_step_rad: f64,
    pub max_range_m: f64,
}

/// A scan line as logged, before the log's settings give it angles and an offset.
#[derive(Clone, Debug, PartialEq)]
pub struct RawScan {
    pub time_s: f64,
    /// Decimals of the timestamp's text, to write it back as logged.
    pub time_decimals: u8,
    pub ranges_m: Vec<f64>,
    /// Where the laser was in the world, as logged (FLASER `x y theta`, ROBOTLASER1's laser pose):
    /// SLAM-corrected in a corrected log.
    pub world_from_laser: Pose2,
    /// The robot's odometry pose, as logged in the scan line.
    pub odom: Pose2,
    /// ROBOTLASER1: its geometry and `robot_from_laser` (from its two poses). FLASER: none.
    pub described: Option<(BeamGeometry, Pose2)>,
}

/// A pose with the time it was logged at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedPose {
    pub time_s: f64,
    pub pose: Pose2,
}

/// The PARAM lines the reader uses; every other parameter is skipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LaserParam {
    /// `robot_frontlaser_offset`: metres ahead of the robot's centre.
    FrontOffsetM(f64),
    /// `robot_frontlaser_side_offset`: metres to the left.
    FrontSideOffsetM(f64),
    /// `robot_frontlaser_angular_offset`: radians, counter-clockwise.
    FrontAngularOffsetRad(f64),
    /// `robot_front_laser_max`: metres.
    FrontMaxRangeM(f64),
    /// `laser_front_laser_resolution`: degrees.
    FrontResolutionDeg(f64),
}

/// One parsed line.
#[derive(Clone, Debug, PartialEq)]
pub enum Record {
    Scan(RawScan),
    Odom(TimedPose),
    /// TRUEPOS: the simulator's true pose.
    TruePos(TimedPose),
    Param(LaserParam),
    /// A PARAM the reader does not use.
    OtherParam,
}

/// Parses `text`, line number `line` of `path`, whose tag is `kind` (`text` starts with it).
pub fn parse_record(
    kind: LineKind,
    text: &str,
    path: &Path,
    line: u64,
) -> Result<Record, CarmenError> {
    let layout = match kind {
        LineKind::Flaser => FLASER_LAYOUT,
        LineKind::RobotLaser1 => ROBOTLASER1_LAYOUT,
        LineKind::Odom => ODOM_LAYOUT,
        LineKind::TruePos => TRUEPOS_LAYOUT,
        LineKind::Param => PARAM_LAYOUT,
    };
    let mut c = Cursor::new(kind, layout, text, path, line);
    c.word()?; // the tag
    match kind {
        LineKind::Flaser => flaser(&mut c).map(Record::Scan),
        LineKind::RobotLaser1 => robot_laser1(&mut c).map(Record::Scan),
        LineKind::Odom => {
            c.expect_total(10)?;
            let pose = c.pose(["x", "y", "theta"])?;
            for name in ["tv", "rv", "accel"] {
                c.finite(name)?;
            }
            let time_s = c.finite("ipc_timestamp")?;
            Ok(Record::Odom(TimedPose { time_s, pose }))
        }
        LineKind::TruePos => {
            c.expect_total(10)?;
            let pose = c.pose(["true_x", "true_y", "true_theta"])?;
            c.pose(["odom_x", "odom_y", "odom_theta"])?;
            let time_s = c.finite("ipc_timestamp")?;
            Ok(Record::TruePos(TimedPose { time_s, pose }))
        }
        LineKind::Param => param(&mut c),
    }
}

fn flaser(c: &mut Cursor) -> Result<RawScan, CarmenError> {
    let n = c.count("num_readings", 1, 9)?;
    c.expect_total(n + 11)?;
    let ranges_m = c.ranges(n)?;
    let world_from_laser = c.pose(["x", "y", "theta"])?;
    let odom = c.pose(["odom_x", "odom_y", "odom_theta"])?;
    let stamp = c.stamp("ipc_timestamp")?;
    Ok(RawScan {
        time_s: stamp.time_s,
        time_decimals: stamp.decimals,
        ranges_m,
        world_from_laser,
        odom,
        described: None,
    })
}

fn robot_laser1(c: &mut Cursor) -> Result<RawScan, CarmenError> {
    // The remission count sits after the readings, so the total is checked in two steps.
    c.expect_at_least(24)?;
    c.word()?; // laser_type
    let start_angle_rad = c.finite("start_angle")?;
    c.finite("fov")?;
    let angle_step_rad = c.bounded("angular_resolution", "a step in (0, π]", |v| {
        v > 0.0 && v <= std::f64::consts::PI
    })?;
    let max_range_m = c.bounded("maximum_range", "a range > 0", |v| v > 0.0)?;
    c.finite("accuracy")?;
    c.word()?; // remission_mode
    let n = c.count("num_readings", 1, 15)?;
    let ranges_m = c.ranges(n)?;
    let m = c.count("num_remissions", 0, 14)?;
    c.expect_total(n + m + 24)?;
    for _ in 0..m {
        c.finite("remission")?;
    }
    let world_from_laser = c.pose(["laser_x", "laser_y", "laser_theta"])?;
    let world_from_robot = c.pose(["robot_x", "robot_y", "robot_theta"])?;
    for name in ["tv", "rv", "forward_safety", "side_safety", "turn_axis"] {
        c.finite(name)?;
    }
    let stamp = c.stamp("ipc_timestamp")?;
    let geometry = BeamGeometry {
        start_angle_rad,
        angle_step_rad,
        max_range_m,
    };
    let robot_from_laser = world_from_robot.inverse().compose(&world_from_laser);
    Ok(RawScan {
        time_s: stamp.time_s,
        time_decimals: stamp.decimals,
        ranges_m,
        world_from_laser,
        // CARMEN's robot pose in a ROBOTLASER1 line is its odometry (thinmap's writer too).
        odom: world_from_robot,
        described: Some((geometry, robot_from_laser)),
    })
}

fn param(c: &mut Cursor) -> Result<Record, CarmenError> {
    c.expect_at_least(3)?;
    let name = c.word()?;
    let make: fn(f64) -> LaserParam = match name {
        "robot_frontlaser_offset" => LaserParam::FrontOffsetM,
        "robot_frontlaser_side_offset" => LaserParam::FrontSideOffsetM,
        "robot_frontlaser_angular_offset" => LaserParam::FrontAngularOffsetRad,
        "robot_front_laser_max" => LaserParam::FrontMaxRangeM,
        "laser_front_laser_resolution" => LaserParam::FrontResolutionDeg,
        _ => return Ok(Record::OtherParam),
    };
    let value = match make(0.0) {
        LaserParam::FrontMaxRangeM(_) => c.bounded("param_value", "a range > 0", |v| v > 0.0)?,
        LaserParam::FrontResolutionDeg(_) => {
            c.bounded("param_value", "degrees in (0, 180]", |v| {
                v > 0.0 && v <= 180.0
            })?
        }
        _ => c.finite("param_value")?,
    };
    Ok(Record::Param(make(value)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::carmen_read::FieldProblem;

    fn parse(text: &str) -> Result<Record, CarmenError> {
        let tag = text.split_ascii_whitespace().next().unwrap();
        parse_record(
            LineKind::from_tag(tag).unwrap(),
            text,
            Path::new("t.log"),
            7,
        )
    }

    #[test]
    fn flaser_fields_in_order() {
        let r = parse("FLASER 2 1.5 81.83 0.1 0.2 0.3 1.1 1.2 1.3 5.5 nohost 5.6").unwrap();
        assert_eq!(
            r,
            Record::Scan(RawScan {
                time_s: 5.5,
                time_decimals: 1,
                ranges_m: vec![1.5, 81.83],
                world_from_laser: Pose2::new(0.1, 0.2, 0.3),
                odom: Pose2::new(1.1, 1.2, 1.3),
                described: None,
            })
        );
    }

    #[test]
    fn robotlaser1_fields_in_order() {
        let text = "ROBOTLASER1 0 -1.5 3.0 0.5 8.1 0.01 0 2 1 2 1 9 \
                    1 0 0 0.5 0 0 0.3 0.1 0 0 0 4.0 host 4.1";
        let Record::Scan(scan) = parse(text).unwrap() else {
            panic!("not a scan")
        };
        assert_eq!(scan.ranges_m, [1.0, 2.0]);
        assert_eq!((scan.time_s, scan.time_decimals), (4.0, 1));
        assert_eq!(scan.odom, Pose2::new(0.5, 0.0, 0.0));
        let (geometry, robot_from_laser) = scan.described.unwrap();
        assert_eq!(
            geometry,
            BeamGeometry {
                start_angle_rad: -1.5,
                angle_step_rad: 0.5,
                max_range_m: 8.1
            }
        );
        assert_eq!(robot_from_laser, Pose2::new(0.5, 0.0, 0.0));
    }

    #[test]
    fn odom_truepos_and_param() {
        assert_eq!(
            parse("ODOM 1 2 3 0.1 0.2 0 9.5 h 9.5").unwrap(),
            Record::Odom(TimedPose {
                time_s: 9.5,
                pose: Pose2::new(1.0, 2.0, 3.0)
            })
        );
        assert_eq!(
            parse("TRUEPOS 1 2 3 4 5 6 9.5 h 9.5").unwrap(),
            Record::TruePos(TimedPose {
                time_s: 9.5,
                pose: Pose2::new(1.0, 2.0, 3.0)
            })
        );
        assert_eq!(
            parse("PARAM robot_frontlaser_offset -0.04 merci 1.0").unwrap(),
            Record::Param(LaserParam::FrontOffsetM(-0.04))
        );
        assert_eq!(
            parse("PARAM laser_front_laser_resolution 0.5").unwrap(),
            Record::Param(LaserParam::FrontResolutionDeg(0.5))
        );
        assert_eq!(
            parse("PARAM laser_front_laser_dev /dev/usb/ttyUSB1 merci 1.0").unwrap(),
            Record::OtherParam
        );
    }

    #[test]
    fn errors_give_field_and_column() {
        let err = parse("FLASER 2 1.5 -2 0 0 0 0 0 0 1 h 1").unwrap_err();
        assert_eq!(
            err.to_string(),
            "t.log:7:14: FLASER field 4 (range) is `-2`: a negative range, \
             expected a range in metres, finite and >= 0"
        );
        let err = parse("FLASER 99999999999 1").unwrap_err();
        assert!(
            matches!(err, CarmenError::FieldCount { found: 3, .. }),
            "{err}"
        );
        let err = parse("FLASER 0 0 0 0 0 0 0 1 h 1").unwrap_err();
        assert!(
            matches!(
                err,
                CarmenError::BadField {
                    problem: FieldProblem::OutOfRange,
                    field: 2,
                    ..
                }
            ),
            "{err}"
        );
        let err = parse("ROBOTLASER1 0 -1.5 3.0 0 8.1 0.01 0 1 1 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1");
        assert!(matches!(
            err,
            Err(CarmenError::BadField {
                name: "angular_resolution",
                ..
            })
        ));
    }
}
