//! Localization scores against the ground-truth relations of Kümmerle et al. (2009): the data
//! README's figures for the corrected poses and the raw odometry of the Intel and Freiburg 079
//! logs are the oracle.

use thinmap::geom::Pose2;
use thinmap::io::carmen_read::{CarmenReader, LogOptions};
use thinmap::localization::{read_poses_txt, Relations, RelationsScore};

use crate::shared_path;

/// (timestamp, `world_from_robot`) per scan.
type Poses = Vec<(f64, Pose2)>;

fn score(relations: &str, poses: &[(f64, Pose2)]) -> RelationsScore {
    let relations = Relations::read(&shared_path(relations)).unwrap();
    let s = relations.score(poses);
    println!(
        "{} poses against {} relations: {s:?}",
        poses.len(),
        relations.relations().len()
    );
    s
}

fn assert_means(s: &RelationsScore, metres: f64, tol_m: f64, degrees: f64, tol_deg: f64) {
    let mean_m = s.translation_m_mean.unwrap();
    let mean_deg = s.rotation_deg_mean.unwrap();
    assert!(
        (mean_m - metres).abs() <= tol_m,
        "{mean_m} m, expected {metres}"
    );
    assert!(
        (mean_deg - degrees).abs() <= tol_deg,
        "{mean_deg}°, expected {degrees}"
    );
}

/// The README's 0.036 m / 0.42°: 90 of the 2,984 relations have both scans among the 910
/// corrected ones (0.0363 m / 0.417°, measured).
#[test]
fn intel_corrected_poses_score_as_the_readme_says() {
    let poses = read_poses_txt(&shared_path(
        "data/intel/intel-corrected.poses_at_raw_timestamps.txt",
    ))
    .unwrap();
    assert_eq!(poses.len(), 910);
    let s = score("data/intel/intel.relations", &poses);
    assert_eq!((s.used, s.missing), (90, 2894));
    assert_means(&s, 0.036, 0.0015, 0.42, 0.015);
}

/// The README's 0.058 m / 0.70°: 1,672 of the 1,685 relations used (0.0582 m / 0.703°).
#[test]
fn fr079_corrected_poses_score_as_the_readme_says() {
    let poses = read_poses_txt(&shared_path(
        "data/fr079/freiburg-079-corrected.poses_at_raw_timestamps.txt",
    ))
    .unwrap();
    let s = score("data/fr079/fr079.relations", &poses);
    assert_eq!((s.used, s.missing), (1672, 13));
    assert_means(&s, 0.058, 0.0015, 0.70, 0.015);
}

/// Per scan of a raw log, (time, the scan line's own pose) and (time, the ODOM stream at the
/// scan's time). In a raw log the scan line's `x y theta` is odometry (data README), and the
/// reader gives it as the logged pose (no PARAM offset in these logs, none set).
fn odometry(log: &str) -> (Poses, Poses) {
    let reader = CarmenReader::open(&shared_path(log), LogOptions::default()).unwrap();
    let mut scan_lines = Vec::new();
    let mut odom_stream = Vec::new();
    for frame in reader {
        let frame = frame.unwrap();
        scan_lines.push((frame.time_s, frame.corrected.unwrap()));
        odom_stream.push((frame.time_s, frame.odom));
    }
    (scan_lines, odom_stream)
}

/// The README's raw odometry error, 7.37 m / 39.2° over all 2,984 relations, is the scan lines'
/// odometry (7.370 m / 39.17°, measured). The ODOM stream interpolated at the scans' times
/// (`SensorFrame::odom`) gives 7.378 m / 39.34°: it parts from the scan lines' at about 3% of
/// the scans (tests/carmen.rs). About 0.1 s, in a debug build.
#[test]
fn raw_intel_odometry_scores_as_the_readme_says() {
    let (scan_lines, odom_stream) = odometry("data/intel/intel.clf.gz");
    let s = score("data/intel/intel.relations", &scan_lines);
    assert_eq!((s.used, s.missing), (2984, 0));
    assert_means(&s, 7.37, 0.005, 39.2, 0.05);
    let s = score("data/intel/intel.relations", &odom_stream);
    assert_eq!((s.used, s.missing), (2984, 0));
    // Why a pose matches a relation only at the same microsecond: scans this close.
    let mut times_s: Vec<f64> = scan_lines.iter().map(|&(t, _)| t).collect();
    times_s.sort_by(f64::total_cmp);
    let close = times_s.windows(2).filter(|w| w[1] - w[0] < 1e-3).count();
    assert_eq!(close, 1479);
}

/// The README's 6.50 m / 30.3° over all 1,685 relations is the scan lines' odometry too
/// (6.504 m / 30.29°, measured; the ODOM stream gives 6.504 m / 30.25°). About 0.05 s, in a
/// debug build.
#[test]
fn raw_fr079_odometry_scores_as_the_readme_says() {
    let (scan_lines, odom_stream) = odometry("data/fr079/fr079.clf.gz");
    let s = score("data/fr079/fr079.relations", &scan_lines);
    assert_eq!((s.used, s.missing), (1685, 0));
    assert_means(&s, 6.50, 0.005, 30.3, 0.05);
    let s = score("data/fr079/fr079.relations", &odom_stream);
    assert_eq!((s.used, s.missing), (1685, 0));
}
