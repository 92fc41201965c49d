//! CARMEN log reading: every line type, gzip, the beam conventions, malformed lines, and the real
//! Intel and Freiburg 079 logs (each read whole: 0.2-0.4 s a log in release, measured).

use std::f64::consts::{FRAC_PI_2, PI};
use std::io::Write;
use std::path::Path;

use thinmap::frame::SensorFrame;

use crate::shared_path;
use thinmap::io::carmen_read::{
    read_log, CarmenError, CarmenLog, CarmenReader, FieldProblem, LineKind, LogOptions,
    LogSettings, PoseSource,
};

const MIXED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/carmen/mixed.log"
);

fn read_bytes(bytes: &[u8], options: LogOptions) -> Result<CarmenLog, CarmenError> {
    let mut reader = CarmenReader::from_reader(bytes, "inline.log", options)?;
    let frames = reader.by_ref().collect::<Result<Vec<_>, _>>()?;
    Ok(CarmenLog {
        frames,
        summary: reader.into_summary(),
    })
}

fn read_text(text: &str) -> Result<CarmenLog, CarmenError> {
    read_bytes(text.as_bytes(), LogOptions::default())
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    encoder.write_all(bytes).unwrap();
    encoder.finish().unwrap()
}

/// A FLASER line of `n` readings (all `range`), pose `x y theta` both as laser and odometry.
fn flaser(n: usize, range: &str, pose: [f64; 3], time_s: f64) -> String {
    let ranges = vec![range; n].join(" ");
    let [x, y, t] = pose;
    format!("FLASER {n} {ranges} {x} {y} {t} {x} {y} {t} {time_s} nohost {time_s}\n")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn fixture_reads_every_line_type() {
    let log = read_log(Path::new(MIXED), LogOptions::default()).unwrap();
    let s = &log.summary;
    assert_eq!(
        (
            s.lines,
            s.scans,
            s.odom_lines,
            s.truepos_lines,
            s.param_lines,
            s.comment_lines
        ),
        (13, 2, 3, 1, 3, 2)
    );
    assert_eq!(
        s.skipped
            .iter()
            .map(|(k, v)| (k.as_str(), *v))
            .collect::<Vec<_>>(),
        [("NEFF", 1), ("SYNC", 1)]
    );
    assert_eq!(s.laser.front_offset_m, Some(0.1));
    assert_eq!(s.duration_s(), Some(1.5));

    // FLASER: 5 readings span −90°..+90° inclusive; PARAM gives the offset and the maximum.
    let f = &log.frames[0];
    assert!(close(f.scan.start_angle_rad, -FRAC_PI_2) && close(f.scan.angle_step_rad, PI / 4.0));
    assert_eq!(f.scan.max_range_m, 50.0);
    assert_eq!(f.scan.ranges_m, [1.0, 2.0, 50.0, 3.0, 4.0]);
    assert!(
        !f.scan.is_return(f.scan.ranges_m[2]),
        "a reading at the maximum is a no-return"
    );
    assert_eq!(f.scan.robot_from_laser.x, 0.1);
    // The logged pose is the laser's: the robot sits 0.1 m behind it.
    let corrected = f.corrected.unwrap();
    assert!(close(corrected.x, 0.0) && close(corrected.y, 0.0));
    // ODOM at 10.0 (0, 0, 0) and 11.0 (1, 0, 0.5) bracket the scan at 10.5.
    assert!(close(f.odom.x, 0.5) && close(f.odom.theta, 0.25));
    assert_eq!(f.truth, None);

    // ROBOTLASER1: its own angles and maximum; its two poses give the offset; TRUEPOS the truth.
    let r = &log.frames[1];
    assert!(close(r.scan.start_angle_rad, -FRAC_PI_2) && close(r.scan.angle_step_rad, FRAC_PI_2));
    assert_eq!(r.scan.max_range_m, 8.192);
    assert!(!r.scan.is_return(8.192) && r.scan.is_return(2.5));
    let offset = r.scan.robot_from_laser;
    assert!(close(offset.x, 0.2) && close(offset.y, 0.0) && close(offset.theta, 0.0));
    let corrected = r.corrected.unwrap();
    assert!(close(corrected.x, 2.0) && close(corrected.y, 1.0) && close(corrected.theta, 0.0));
    let truth = r.truth.unwrap();
    assert_eq!((truth.x, truth.y, truth.theta), (2.0, 1.0, 0.25));
    // ODOM at 11.0 and 12.5 bracket 12.0: two thirds of the way.
    assert!(close(r.odom.x, 1.0 + 2.0 / 3.0) && close(r.odom.y, 2.0 / 3.0));
    assert_eq!(r.time_s, 12.0);
}

#[test]
fn gzip_and_plain_give_identical_frames() {
    let plain = std::fs::read(MIXED).unwrap();
    let a = read_bytes(&plain, LogOptions::default()).unwrap();
    let b = read_bytes(&gzip(&plain), LogOptions::default()).unwrap();
    assert_eq!(a, b);
    // Concatenated gzip members (as `cat a.gz b.gz` makes) are one stream.
    let half = plain.len() / 2;
    let cut = half + plain[half..].iter().position(|&c| c == b'\n').unwrap() + 1;
    let mut two = gzip(&plain[..cut]);
    two.extend(gzip(&plain[cut..]));
    assert_eq!(read_bytes(&two, LogOptions::default()).unwrap(), a);
}

#[test]
fn a_gzip_file_is_told_by_its_content_not_its_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("looks_plain.log");
    std::fs::write(&path, gzip(&std::fs::read(MIXED).unwrap())).unwrap();
    let log = read_log(&path, LogOptions::default()).unwrap();
    assert_eq!(log.summary.scans, 2);
}

#[test]
fn beam_conventions_for_181_and_180_readings() {
    let one = |n: usize, options: LogOptions| -> SensorFrame {
        let log = read_bytes(flaser(n, "1.0", [0.0; 3], 1.0).as_bytes(), options).unwrap();
        log.frames[0].clone()
    };
    let deg = |d: f64| d.to_radians();
    // 181 and 361: −90°..+90° inclusive.
    for (n, step) in [(181, 1.0), (361, 0.5)] {
        let f = one(n, LogOptions::default());
        assert!(close(f.scan.start_angle_rad, deg(-90.0)), "{n}");
        assert!(close(f.scan.angle_step_rad, deg(step)), "{n}");
        assert!(close(f.scan.beam_angle_rad(n - 1), deg(90.0)), "{n}");
    }
    // 180 and 360: 1° and 0.5° from −90° by default, the last beam short of +90°.
    for (n, step) in [(180, 1.0), (360, 0.5)] {
        let f = one(n, LogOptions::default());
        assert!(close(f.scan.start_angle_rad, deg(-90.0)), "{n}");
        assert!(close(f.scan.angle_step_rad, deg(step)), "{n}");
        assert!(close(f.scan.beam_angle_rad(n - 1), deg(90.0 - step)), "{n}");
    }
    // The setting moves the first beam (here to centre the fan) and only for open counts.
    let settings = LogSettings {
        first_beam_angle_deg: -89.5,
        ..LogSettings::default()
    };
    let options = LogOptions::try_from(settings).unwrap();
    let f = one(180, options);
    assert!(close(f.scan.start_angle_rad, deg(-89.5)));
    assert!(close(f.scan.beam_angle_rad(179), deg(89.5)));
    assert!(close(one(181, options).scan.start_angle_rad, deg(-90.0)));
}

#[test]
fn max_range_override_and_default() {
    let text = flaser(181, "81.83", [0.0; 3], 0.0);
    let f = &read_text(&text).unwrap().frames[0];
    assert_eq!(f.scan.max_range_m, 80.0);
    assert!(f.scan.ranges_m.iter().all(|&r| !f.scan.is_return(r)));
    let options = LogOptions {
        max_range_m: Some(100.0),
        ..LogOptions::default()
    };
    let f = &read_bytes(text.as_bytes(), options).unwrap().frames[0];
    assert!(f.scan.ranges_m.iter().all(|&r| f.scan.is_return(r)));
}

#[test]
fn without_odom_lines_the_scan_lines_odometry_is_used() {
    let text = "FLASER 3 1 1 1 9 9 9 1.0 2.0 0.5 0.0 nohost 0.0\n";
    let log = read_text(text).unwrap();
    let f = &log.frames[0];
    assert_eq!((f.odom.x, f.odom.y, f.odom.theta), (1.0, 2.0, 0.5));
    assert_eq!(f.corrected.map(|p| (p.x, p.y)), Some((9.0, 9.0)));
    assert_eq!(PoseSource::Odometry.world_from_robot(f).x, 1.0);
    assert_eq!(PoseSource::Logged.world_from_robot(f).x, 9.0);
    // All timestamps zero: no duration, so no real-time factor to divide by zero.
    assert_eq!(log.summary.duration_s(), None);
}

/// The error for a log with one good scan and then `bad` on line 2.
fn error_on_line_2(bad: &str) -> CarmenError {
    let text = format!("{}{bad}\n", flaser(3, "1.0", [0.0; 3], 1.0));
    let err = read_text(&text).unwrap_err();
    assert_eq!(err.line(), Some(2), "{err}");
    assert!(err.to_string().starts_with("inline.log:2"), "{err}");
    err
}

#[test]
fn malformed_lines_name_their_line_and_what_was_expected() {
    // Too few readings for the count: the field count is off.
    let err = error_on_line_2("FLASER 3 1.0 1.0 0 0 0 0 0 0 1.0 nohost 1.0");
    assert!(
        matches!(
            err,
            CarmenError::FieldCount {
                kind: LineKind::Flaser,
                found: 13,
                expected: 14,
                ..
            }
        ),
        "{err}"
    );
    // More readings than the count.
    let err = error_on_line_2("FLASER 2 1.0 1.0 1.0 0 0 0 0 0 0 1.0 nohost 1.0");
    assert!(
        matches!(
            err,
            CarmenError::FieldCount {
                found: 14,
                expected: 13,
                ..
            }
        ),
        "{err}"
    );
    // A count that is not a number.
    let err = error_on_line_2("FLASER three 1.0 1.0 1.0 0 0 0 0 0 0 1.0 nohost 1.0");
    assert!(
        matches!(
            err,
            CarmenError::BadField {
                field: 2,
                name: "num_readings",
                problem: FieldProblem::NotANumber,
                ..
            }
        ),
        "{err}"
    );
    // A reading that is not a number, NaN, negative.
    for (reading, problem) in [
        ("1.0x", FieldProblem::NotANumber),
        ("nan", FieldProblem::NotFinite),
        ("-0.5", FieldProblem::NegativeRange),
    ] {
        let err = error_on_line_2(&format!(
            "FLASER 3 1.0 {reading} 1.0 0 0 0 0 0 0 1.0 nohost 1.0"
        ));
        match err {
            CarmenError::BadField {
                field,
                column,
                name,
                problem: p,
                ref found,
                ..
            } => {
                assert_eq!((field, column, name, p), (4, 14, "range", problem));
                assert_eq!(found, reading);
            }
            other => panic!("{other}"),
        }
    }
    // A pose field that is not a number, in each pose-carrying line type.
    for bad in [
        "ODOM 0 zero 0 0 0 0 1.0 nohost 1.0",
        "TRUEPOS 0 0 0 0 0 inf 1.0 nohost 1.0",
        "ROBOTLASER1 0 -1.57 3.14 1.57 8.1 0.01 0 2 1 1 0 0 0 x 0 0 0 0 0 0 0 0 1.0 nohost 1.0",
    ] {
        assert!(
            matches!(error_on_line_2(bad), CarmenError::BadField { .. }),
            "{bad}"
        );
    }
    // Missing fields in ODOM, a PARAM without a value, a used PARAM whose value is no number.
    assert!(matches!(
        error_on_line_2("ODOM 0 0 0 1.0 nohost 1.0"),
        CarmenError::FieldCount {
            kind: LineKind::Odom,
            ..
        }
    ));
    assert!(matches!(
        error_on_line_2("PARAM robot_frontlaser_offset"),
        CarmenError::FieldCount { .. }
    ));
    assert!(matches!(
        error_on_line_2("PARAM robot_front_laser_max -3"),
        CarmenError::BadField {
            problem: FieldProblem::OutOfRange,
            ..
        }
    ));
    // ROBOTLASER1: a remission count beyond the line.
    assert!(matches!(
        error_on_line_2(
            "ROBOTLASER1 0 -1.57 3.14 1.57 8.1 0.01 0 2 1 1 5 0 0 0 0 0 0 0 0 0 0 0 1.0 nohost 1.0"
        ),
        CarmenError::FieldCount {
            kind: LineKind::RobotLaser1,
            ..
        }
    ));
    // Not text.
    let mut bytes = flaser(3, "1.0", [0.0; 3], 1.0).into_bytes();
    bytes.extend(b"FLASER \xff\xfe\n");
    let err = read_bytes(&bytes, LogOptions::default()).unwrap_err();
    assert!(matches!(err, CarmenError::NotText { line: 2, .. }), "{err}");
}

#[test]
fn lenient_skips_and_counts_malformed_lines() {
    let good = flaser(3, "1.0", [0.0; 3], 1.0);
    let text = format!(
        "{good}FLASER 3 1.0 nan 1.0 0 0 0 0 0 0 1.0 nohost 1.0\nODOM 1 2\n{good}FLASER 2 1\n"
    );
    assert_eq!(read_text(&text).unwrap_err().line(), Some(2));
    let options = LogOptions {
        lenient: true,
        ..LogOptions::default()
    };
    let log = read_bytes(text.as_bytes(), options).unwrap();
    assert_eq!(log.frames.len(), 2);
    assert_eq!(log.summary.malformed_lines, 3);
    assert_eq!(log.summary.first_malformed_line, Some(2));
}

#[test]
fn a_log_without_scans_is_an_error() {
    let err = read_text("# nothing\nODOM 0 0 0 0 0 0 1.0 nohost 1.0\n").unwrap_err();
    assert!(
        matches!(err, CarmenError::NoScans { lines: 2, .. }),
        "{err}"
    );
    let options = LogOptions {
        lenient: true,
        ..LogOptions::default()
    };
    let err = read_bytes(b"FLASER 2 1\n", options).unwrap_err();
    assert!(matches!(err, CarmenError::NoScans { .. }), "{err}");
    let err = read_log(Path::new("/nonexistent/log.gz"), LogOptions::default()).unwrap_err();
    assert!(matches!(err, CarmenError::Io { .. }), "{err}");
}

// The real logs. In release each takes well under a second (debug: a few seconds).

#[test]
fn intel_corrected_log_has_910_scans() {
    let log = read_log(
        &shared_path("data/intel/intel-corrected.log.gz"),
        LogOptions::default(),
    )
    .unwrap();
    assert_eq!(log.frames.len(), 910);
    assert_eq!(log.summary.skipped.get("NEFF"), Some(&910));
    assert_eq!(log.summary.laser.front_offset_m, Some(0.0));
    let duration_s = log.summary.duration_s().unwrap();
    assert!((2650.0..2660.0).contains(&duration_s), "{duration_s}");
    for f in &log.frames {
        assert_eq!(f.scan.ranges_m.len(), 180);
        assert!(close(f.scan.start_angle_rad, -FRAC_PI_2));
        assert!(close(f.scan.angle_step_rad, 1f64.to_radians()));
        assert!(f.corrected.is_some_and(|p| p.is_finite()));
    }
    let no_returns = log
        .frames
        .iter()
        .flat_map(|f| f.scan.ranges_m.iter().map(move |&r| (f, r)));
    let (returns, misses): (Vec<_>, Vec<_>) = no_returns.partition(|(f, r)| f.scan.is_return(*r));
    assert!(
        misses.iter().all(|(_, r)| *r == 81.83),
        "every no-return is logged as 81.83"
    );
    assert!(returns.len() > 10 * misses.len());
}

#[test]
fn fr079_corrected_log_has_4791_scans_of_360_readings() {
    let log = read_log(
        &shared_path("data/fr079/freiburg-079-corrected.log.gz"),
        LogOptions::default(),
    )
    .unwrap();
    assert_eq!(log.frames.len(), 4791);
    let laser = log.summary.laser;
    assert_eq!(
        (
            laser.front_offset_m,
            laser.front_max_range_m,
            laser.front_resolution_deg
        ),
        (Some(-0.04), Some(80.99), Some(0.5))
    );
    let mut no_returns = 0;
    for f in &log.frames {
        assert_eq!(f.scan.ranges_m.len(), 360);
        assert!(close(f.scan.angle_step_rad, 0.5f64.to_radians()));
        assert_eq!(f.scan.robot_from_laser.x, -0.04);
        no_returns += f.scan.ranges_m.iter().filter(|&&r| r == 81.91).count();
        assert!(f
            .scan
            .ranges_m
            .iter()
            .all(|&r| f.scan.is_return(r) || r == 81.91));
    }
    assert!(no_returns > 0);
}

#[test]
fn raw_intel_log_has_13631_scans_with_odom_based_poses() {
    let options = LogOptions {
        poses: PoseSource::Odometry,
        ..LogOptions::default()
    };
    let log = read_log(&shared_path("data/intel/intel.clf.gz"), options).unwrap();
    assert_eq!(log.frames.len(), 13_631);
    assert_eq!(log.summary.odom_lines, 26_915);
    // In this log the scan line's pose is odometry at the scan's time, so the ODOM stream
    // interpolated at that time mostly agrees with it; exact agreement everywhere would mean the
    // ODOM stream was not used. The rebuilt log's two odometries do part at about 3% of the scans,
    // by up to 0.76 m (measured), so the law is on the bulk, not the worst.
    let mut gaps_m: Vec<f64> = log
        .frames
        .iter()
        .map(|f| {
            let logged = f.corrected.unwrap();
            (f.odom.x - logged.x).hypot(f.odom.y - logged.y)
        })
        .collect();
    gaps_m.sort_by(f64::total_cmp);
    let median_m = gaps_m[gaps_m.len() / 2];
    let p95_m = gaps_m[gaps_m.len() * 95 / 100];
    assert!(median_m < 0.005 && p95_m < 0.05, "{median_m} {p95_m}");
    let differ = gaps_m.iter().filter(|&&d| d > 1e-9).count();
    assert!(differ > 1000, "{differ}");
}

/// Distinct 5 cm cells hit by the returns (under 15 m) of every scan placed by its logged pose
/// and laser offset, the beams turned by `turn_deg` and the laser moved `ahead_m` further: the
/// sharper the map, the fewer cells.
fn map_cells(frames: &[SensorFrame], turn_deg: f64, ahead_m: f64) -> usize {
    let mut cells = std::collections::BTreeSet::new();
    let extra = thinmap::geom::Pose2::new(ahead_m, 0.0, turn_deg.to_radians());
    for f in frames {
        let world_from_laser = f
            .corrected
            .unwrap()
            .compose(&f.scan.robot_from_laser)
            .compose(&extra);
        for (i, &r) in f.scan.ranges_m.iter().enumerate() {
            if f.scan.is_return(r) && r < 15.0 {
                let a = f.scan.beam_angle_rad(i);
                let p = world_from_laser.transform_point([r * a.cos(), r * a.sin()]);
                cells.insert(((p[0] / 0.05).floor() as i64, (p[1] / 0.05).floor() as i64));
            }
        }
    }
    cells.len()
}

/// The first beam of a 180-reading FLASER line at −90° is what the Intel corrected poses fit:
/// the map is sharpest there (26,265 cells measured; 27,775 at −89.5°, 28,093 at −90.5°).
/// About 0.5 s in release.
#[test]
fn intel_corrected_poses_fit_the_first_beam_at_minus_90() {
    let intel = read_log(
        &shared_path("data/intel/intel-corrected.log.gz"),
        LogOptions::default(),
    )
    .unwrap();
    let at = |turn_deg| map_cells(&intel.frames, turn_deg, 0.0);
    let best = at(0.0);
    assert!(best < at(0.5) && best < at(-0.5) && best < at(0.1) && best < at(-0.1));
}

/// FLASER `x y theta` is the laser's pose: the Freiburg 079 corrected poses, with the laser put
/// exactly there, give the sharpest map (51,169 cells measured; 54,342 with PARAM's −0.04 m
/// offset applied once more on top, 54,294 with it undone, 51,321 and 51,332 a centimetre either
/// side). About 2.5 s in release.
#[test]
fn fr079_corrected_poses_are_laser_poses() {
    let fr = read_log(
        &shared_path("data/fr079/freiburg-079-corrected.log.gz"),
        LogOptions::default(),
    )
    .unwrap();
    assert!(fr.frames.iter().all(|f| f.scan.robot_from_laser.x == -0.04));
    let at = |ahead_m| map_cells(&fr.frames, 0.0, ahead_m);
    let best = at(0.0);
    let others = [at(0.01), at(-0.01), at(0.04), at(-0.04)];
    assert!(others.iter().all(|&n| best < n), "{best} {others:?}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]

    /// Any mix of the log's tokens, in any order, gives frames or an error: never a panic.
    #[test]
    fn scrambled_lines_never_panic(
        lines in proptest::collection::vec(
            proptest::collection::vec(
                proptest::sample::select(vec![
                    "FLASER", "ROBOTLASER1", "ODOM", "TRUEPOS", "PARAM", "NEFF", "#", "0", "1",
                    "2", "3", "-1", "1e400", "nan", "-0.5", "81.83", "nohost",
                    "robot_frontlaser_offset", "robot_front_laser_max", "18446744073709551616",
                ]),
                0..30,
            ),
            0..12,
        ),
        lenient in proptest::bool::ANY,
    ) {
        let text: String = lines.iter().map(|l| l.join(" ") + "\n").collect();
        let options = LogOptions { lenient, ..LogOptions::default() };
        if let Ok(log) = read_bytes(text.as_bytes(), options) {
            proptest::prop_assert!(!log.frames.is_empty());
            for f in &log.frames {
                proptest::prop_assert!(f.scan.ranges_m.iter().all(|r| r.is_finite() && *r >= 0.0));
            }
        }
    }
}

/// The raw Intel log's odometry poses (the ODOM stream at each scan's time) against the 2,984
/// ground-truth relations of Kümmerle et al. (2009): the data README gives 7.37 m / 39.2° mean
/// error for raw odometry; these poses give 7.378 m / 39.34° (measured; the scan lines' own
/// odometry fields give 7.370 m / 39.17°). About 0.4 s in release.
#[test]
fn raw_intel_odometry_matches_the_benchmark_relations() {
    let options = LogOptions {
        poses: PoseSource::Odometry,
        ..LogOptions::default()
    };
    let log = read_log(&shared_path("data/intel/intel.clf.gz"), options).unwrap();
    let micros = |t: f64| (t * 1e6).round() as i64;
    let by_time: std::collections::BTreeMap<i64, thinmap::geom::Pose2> = log
        .frames
        .iter()
        .map(|f| (micros(f.time_s), PoseSource::Odometry.world_from_robot(f)))
        .collect();
    let relations = std::fs::read_to_string(shared_path("data/intel/intel.relations")).unwrap();
    let (mut n, mut sum_m, mut sum_rad) = (0usize, 0.0, 0.0);
    for line in relations.lines() {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        let (a, b) = (by_time[&micros(v[0])], by_time[&micros(v[1])]);
        let moved = a.inverse().compose(&b);
        sum_m += (moved.x - v[2]).hypot(moved.y - v[3]);
        sum_rad += thinmap::geom::wrap_angle(moved.theta - v[7]).abs();
        n += 1;
    }
    assert_eq!(n, 2984);
    let (mean_m, mean_deg) = (sum_m / n as f64, (sum_rad / n as f64).to_degrees());
    assert!((7.2..7.6).contains(&mean_m), "{mean_m}");
    assert!((38.5..40.0).contains(&mean_deg), "{mean_deg}");
}

/// The raw Freiburg 079 log writes no PARAM lines: the laser's 0.04 m offset (data README) comes
/// from the setting. About 0.3 s in release.
#[test]
fn raw_fr079_log_takes_the_laser_offset_from_the_settings() {
    let settings = LogSettings {
        front_laser_offset_m: Some(0.04),
        ..LogSettings::default()
    };
    let options = LogOptions::try_from(settings).unwrap();
    let log = read_log(&shared_path("data/fr079/fr079.clf.gz"), options).unwrap();
    assert_eq!(log.frames.len(), 4934);
    assert_eq!(log.summary.param_lines, 0);
    let duration_s = log.summary.duration_s().unwrap();
    assert!((1050.0..1070.0).contains(&duration_s), "{duration_s}");
    for f in &log.frames {
        assert_eq!(f.scan.robot_from_laser.x, 0.04);
        assert_eq!(f.scan.ranges_m.len(), 360);
        assert_eq!(f.scan.max_range_m, 80.0);
    }
}
