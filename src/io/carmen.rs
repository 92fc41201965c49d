//! CARMEN logs, written: `PARAM` lines for the laser, `ODOM`, `TRUEPOS` and `ROBOTLASER1`
//! (metres, radians, seconds), the format real robots' logs use, so `thinmap replay` reads
//! simulated and recorded runs alike.
//!
//! What a replay maps with (ranges, beam angles, the maximum range, poses, timestamps) is written
//! exactly by [`push_exact`]: the shortest decimal that reads back as the same `f64`, so a replay
//! of a simulated log maps the very frames the simulation mapped (rounding ranges to millimetres
//! moves a beam's end cell wherever it lies within half a millimetre of a cell border). Other
//! numbers have a fixed number of decimals ([`push_fixed`]). Both give the same bytes for the
//! same values on every machine, so a run's log is byte-identical for a seed.

use crate::frame::LaserScan;
use crate::geom::Pose2;

/// The host name written in every line.
pub const HOST: &str = "thinmap";
/// ROBOTLASER1 laser type of a SICK LMS (CARMEN's `SICK_LMS`).
const LASER_TYPE_SICK_LMS: u32 = 0;
/// CARMEN writes this turn axis when the robot drives straight (metres).
const STRAIGHT_TURN_AXIS_M: f64 = 100_000.0;

/// A CARMEN log being written into memory.
#[derive(Default)]
pub struct CarmenWriter {
    buf: Vec<u8>,
}

/// The laser as `PARAM` lines describe it (CARMEN's own parameter units: degrees for the field
/// of view and resolution, metres for offsets and range).
pub struct LaserParams {
    pub robot_from_laser: Pose2,
    pub fov_rad: f64,
    pub resolution_rad: f64,
    pub max_range_m: f64,
}

/// One `ROBOTLASER1` line's content.
pub struct RobotLaser<'a> {
    pub time_s: f64,
    pub scan: &'a LaserScan,
    /// Range accuracy, metres (written as CARMEN's `accuracy` field).
    pub accuracy_m: f64,
    /// The robot's pose by odometry.
    pub odom: Pose2,
    pub tv_m_s: f64,
    pub rv_rad_s: f64,
}

impl CarmenWriter {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    pub fn len(&self) -> usize {
        self.buf.len()
    }

    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }

    /// A `#` line; newlines in `text` are replaced by spaces so it stays one line.
    pub fn comment(&mut self, text: &str) {
        self.buf.extend_from_slice(b"# ");
        self.buf
            .extend(text.bytes().map(|b| if b == b'\n' { b' ' } else { b }));
        self.buf.push(b'\n');
    }

    fn param(&mut self, name: &str, value: f64) {
        self.buf.extend_from_slice(b"PARAM ");
        self.buf.extend_from_slice(name.as_bytes());
        self.num(value, 6);
        self.buf.push(b' ');
        self.buf.extend_from_slice(HOST.as_bytes());
        self.buf.extend_from_slice(b" 0.000000\n");
    }

    /// The front laser's `PARAM` lines (`PARAM name value host timestamp`).
    pub fn laser_params(&mut self, p: &LaserParams) {
        self.param("robot_frontlaser_offset", p.robot_from_laser.x);
        self.param("robot_frontlaser_side_offset", p.robot_from_laser.y);
        self.param("robot_frontlaser_angular_offset", p.robot_from_laser.theta);
        self.param("laser_front_laser_fov", p.fov_rad.to_degrees());
        self.param(
            "laser_front_laser_resolution",
            p.resolution_rad.to_degrees(),
        );
        self.param("robot_front_laser_max", p.max_range_m);
    }

    /// `ODOM x y theta tv rv accel timestamp host logger_timestamp`.
    pub fn odom(&mut self, time_s: f64, odom: &Pose2, tv_m_s: f64, rv_rad_s: f64, accel_m_s2: f64) {
        self.buf.extend_from_slice(b"ODOM");
        self.pose(odom);
        self.num(tv_m_s, 6);
        self.num(rv_rad_s, 6);
        self.num(accel_m_s2, 6);
        self.tail(time_s);
    }

    /// `TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta timestamp host logger_timestamp`.
    pub fn truepos(&mut self, time_s: f64, truth: &Pose2, odom: &Pose2) {
        self.buf.extend_from_slice(b"TRUEPOS");
        self.pose(truth);
        self.pose(odom);
        self.tail(time_s);
    }

    /// `ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
    /// n r1..rn 0 laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv
    /// forward_safety side_safety turn_axis timestamp host logger_timestamp`, poses by odometry.
    pub fn robot_laser(&mut self, l: &RobotLaser) {
        let s = l.scan;
        self.buf.extend_from_slice(b"ROBOTLASER1 ");
        self.int(LASER_TYPE_SICK_LMS as u64);
        self.exact(s.start_angle_rad);
        self.exact(s.angle_step_rad * s.ranges_m.len().saturating_sub(1) as f64);
        self.exact(s.angle_step_rad);
        self.exact(s.max_range_m);
        self.num(l.accuracy_m, 3);
        self.buf.extend_from_slice(b" 0 ");
        self.int(s.ranges_m.len() as u64);
        for &r in &s.ranges_m {
            self.exact(if s.is_return(r) { r } else { s.max_range_m });
        }
        self.buf.extend_from_slice(b" 0");
        self.pose(&l.odom.compose(&s.robot_from_laser));
        self.pose(&l.odom);
        self.num(l.tv_m_s, 6);
        self.num(l.rv_rad_s, 6);
        self.num(0.0, 1);
        self.num(0.0, 1);
        let turn_axis = if l.rv_rad_s.abs() > 1e-9 {
            (l.tv_m_s / l.rv_rad_s).clamp(-STRAIGHT_TURN_AXIS_M, STRAIGHT_TURN_AXIS_M)
        } else {
            STRAIGHT_TURN_AXIS_M
        };
        self.num(turn_axis, 6);
        self.tail(l.time_s);
    }

    fn pose(&mut self, p: &Pose2) {
        self.exact(p.x);
        self.exact(p.y);
        self.exact(p.theta);
    }

    fn exact(&mut self, value: f64) {
        self.buf.push(b' ');
        push_exact(&mut self.buf, value);
    }

    fn num(&mut self, value: f64, decimals: u32) {
        self.buf.push(b' ');
        push_fixed(&mut self.buf, value, decimals);
    }

    fn int(&mut self, value: u64) {
        push_u64(&mut self.buf, value);
    }

    /// ` timestamp host logger_timestamp\n`.
    fn tail(&mut self, time_s: f64) {
        self.exact(time_s);
        self.buf.push(b' ');
        self.buf.extend_from_slice(HOST.as_bytes());
        self.exact(time_s);
        self.buf.push(b'\n');
    }
}

/// Appends `value` as the shortest decimal that parses back to the same `f64` (Rust's `{}`:
/// never an exponent, the same digits on every platform); non-finite values as `nan`.
pub fn push_exact(buf: &mut Vec<u8>, value: f64) {
    use std::io::Write as _;
    if value.is_finite() {
        // Writing into a Vec cannot fail.
        let _ = write!(buf, "{value}");
    } else {
        buf.extend_from_slice(b"nan");
    }
}

/// Appends `value` with exactly `decimals` decimals (at most 9), rounding half away from zero;
/// non-finite values are written as `nan`, and "-0.000" is written as "0.000".
pub fn push_fixed(buf: &mut Vec<u8>, value: f64, decimals: u32) {
    if !value.is_finite() {
        buf.extend_from_slice(b"nan");
        return;
    }
    let scale = 10u64.pow(decimals.min(9));
    let scaled = (value.abs() * scale as f64).round();
    if scaled >= u64::MAX as f64 {
        buf.extend_from_slice(format!("{value:.prec$}", prec = decimals as usize).as_bytes());
        return;
    }
    let scaled = scaled as u64;
    if value < 0.0 && scaled != 0 {
        buf.push(b'-');
    }
    push_u64(buf, scaled / scale);
    if decimals > 0 {
        buf.push(b'.');
        let frac = scaled % scale;
        let digits = frac.to_string();
        buf.extend(std::iter::repeat_n(
            b'0',
            decimals.min(9) as usize - digits.len(),
        ));
        buf.extend_from_slice(digits.as_bytes());
    }
}

fn push_u64(buf: &mut Vec<u8>, mut value: u64) {
    let mut digits = [0u8; 20];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (value % 10) as u8;
        n += 1;
        value /= 10;
        if value == 0 {
            break;
        }
    }
    buf.extend(digits[..n].iter().rev());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(v: f64, d: u32) -> String {
        let mut b = Vec::new();
        push_fixed(&mut b, v, d);
        String::from_utf8(b).unwrap()
    }

    #[test]
    fn fixed_point_matches_the_usual_notation() {
        assert_eq!(fixed(1.5, 3), "1.500");
        assert_eq!(fixed(-0.0004, 3), "0.000");
        assert_eq!(fixed(-2.0625, 2), "-2.06");
        assert_eq!(fixed(8.192, 3), "8.192");
        assert_eq!(fixed(123.000001, 6), "123.000001");
        assert_eq!(fixed(7.0, 0), "7");
        assert_eq!(fixed(f64::NAN, 3), "nan");
    }

    #[test]
    fn exact_numbers_read_back_as_the_same_f64() {
        for v in [
            0.1 + 0.2,
            -1.0 / 3.0,
            8.192,
            1e-7,
            123456.789e10,
            -0.0,
            f64::MIN_POSITIVE,
        ] {
            let mut b = Vec::new();
            push_exact(&mut b, v);
            let text = String::from_utf8(b).unwrap();
            assert!(!text.contains('e'), "{text}");
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
        }
    }

    #[test]
    fn odom_line_has_its_fields() {
        let mut w = CarmenWriter::new();
        w.odom(1.25, &Pose2::new(1.0, -2.0, 0.5), 0.3, -0.1, 0.0);
        assert_eq!(
            String::from_utf8(w.into_bytes()).unwrap(),
            "ODOM 1 -2 0.5 0.300000 -0.100000 0.000000 1.25 thinmap 1.25\n"
        );
    }
}
