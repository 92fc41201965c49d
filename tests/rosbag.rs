//! ROS 2 bags in: the fixtures under tests/fixtures/rosbag/bags were written by `rosbags` and
//! Foxglove's `mcap` package (make_bags.py, from the Intel corrected log), not by us. A bag of a
//! log's scans replays to the log's own graph, whatever its storage; broken bags are refused
//! with the topic and message index (the CLI rows are in tests/bad_input.rs); no corruption of
//! a bag makes the reader panic.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use thinmap::io::carmen_read::{LogOptions, PoseSource};
use thinmap::io::rosbag::{BagReader, BagTopics};
use thinmap::localization::LocalizationParams;
use thinmap::mapping::MappingConfig;
use thinmap::replay::{default_mapping_settings, replay_log, LogRead, ReplayOutput};

fn bag(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/rosbag/bags")
        .join(name)
}

fn replay(path: &Path, poses: PoseSource) -> ReplayOutput {
    let options = LogOptions {
        poses,
        ..LogOptions::default()
    };
    let mapping = MappingConfig::try_from(default_mapping_settings()).unwrap();
    replay_log(path, options, mapping, &LocalizationParams::default(), None).unwrap()
}

/// The Intel corrected log up to its `scans`-th scan, as a plain CARMEN log.
fn intel_head(scans: usize, dir: &Path) -> PathBuf {
    let gz = std::fs::File::open(crate::shared_path("data/intel/intel-corrected.log.gz")).unwrap();
    let path = dir.join(format!("intel-{scans}.log"));
    let mut out = std::fs::File::create(&path).unwrap();
    let mut seen = 0;
    for line in BufReader::new(flate2::read::GzDecoder::new(gz)).lines() {
        let line = line.unwrap();
        if line.starts_with("FLASER") {
            if seen == scans {
                break;
            }
            seen += 1;
        }
        writeln!(out, "{line}").unwrap();
    }
    path
}

fn graph_text(output: &ReplayOutput) -> String {
    serde_json::to_string(&output.graph_json).unwrap()
}

/// The law: a bag of the Intel log's first 300 scans (pose on /odom and /tf at each
/// scan's stamp) replayed with `--poses odometry` gives the graph the CARMEN replay of the same
/// scans gives, cell for cell, from MCAP with zstd chunks, MCAP with lz4 chunks, and sqlite3,
/// as a rosbag2 folder, its metadata.yaml or a single file, and under rosbag2's own zstd
/// compression of whole files (sqlite3) and of each message (MCAP).
#[test]
fn a_bag_of_a_logs_scans_gives_the_logs_graph_in_every_storage() {
    let dir = tempfile::tempdir().unwrap();
    let carmen = replay(&intel_head(300, dir.path()), PoseSource::Logged);
    let expected = graph_text(&carmen);
    for (name, storage, chunks, compression) in [
        ("intel-mcap", "mcap", Some(&b"zstd"[..]), "none"),
        ("intel-mcap/intel-mcap.mcap", "mcap", Some(b"zstd"), "none"),
        ("intel-lz4.mcap", "mcap", Some(b"lz4"), "none"),
        ("intel-db3", "sqlite3", None, "none"),
        ("intel-db3/metadata.yaml", "sqlite3", None, "none"),
        ("intel-db3/intel-db3.db3", "sqlite3", None, "none"),
        ("intel-db3-zstd-file", "sqlite3", None, "file"),
        (
            "intel-db3-zstd-file/intel-db3-zstd-file.db3.zstd",
            "sqlite3",
            None,
            "file",
        ),
        ("intel-mcap-zstd-message", "mcap", None, "message"),
    ] {
        let path = bag(name);
        if let (Some(codec), false) = (chunks, path.is_dir()) {
            let bytes = std::fs::read(&path).unwrap();
            assert!(
                bytes.windows(codec.len()).any(|w| w == codec),
                "{name}: chunks not {codec:?}"
            );
        }
        let output = replay(&path, PoseSource::Odometry);
        assert_eq!(output.report.timing.scans, 300, "{name}");
        assert!(
            graph_text(&output) == expected,
            "{name}: not the CARMEN replay's graph"
        );
        let LogRead::Bag(read) = &output.report.log.read else {
            panic!("{name}: not read as a bag");
        };
        let storage_json = serde_json::to_value(read.storage).unwrap();
        assert_eq!(storage_json, storage, "{name}");
        let compression_json = serde_json::to_value(read.compression).unwrap();
        assert_eq!(compression_json, compression, "{name}");
        assert_eq!(
            (read.scan_topic.as_str(), read.poses_from.as_str()),
            ("/scan", "/odom")
        );
        assert_eq!(read.readings_discarded, 0, "{name}");
        // The stamps as the log wrote them, the poses as it gave them (headings through a
        // quaternion: within 1e-12 rad).
        let (ours, theirs) = (
            output.localization.timed_poses(),
            carmen.localization.timed_poses(),
        );
        assert_eq!(ours.len(), theirs.len());
        for ((t, p), (u, q)) in ours.iter().zip(&theirs) {
            assert_eq!(t, u, "{name}: stamp");
            assert_eq!((p.x, p.y), (q.x, q.y), "{name} at {t}");
            assert!((p.theta - q.theta).abs() < 1e-12, "{name} at {t}");
        }
    }
}

/// Without an odometry topic the pose is /tf's odom → base_footprint, and the laser is found
/// two static links up (base_footprint → base_link → laser, both straight up): the graph is
/// the CARMEN replay's again.
#[test]
fn without_odometry_the_pose_comes_from_tf_and_the_mount_from_the_chain() {
    let dir = tempfile::tempdir().unwrap();
    let carmen = replay(&intel_head(100, dir.path()), PoseSource::Logged);
    let output = replay(&bag("intel-tf-only.mcap"), PoseSource::Odometry);
    assert!(graph_text(&output) == graph_text(&carmen));
    let LogRead::Bag(read) = &output.report.log.read else {
        panic!("not read as a bag");
    };
    assert_eq!(read.poses_from, "/tf odom → base_footprint");
    assert_eq!(read.base_frame, "base_footprint");
    assert_eq!(read.laser_frame, "laser");
    let m = read.laser_mount;
    assert_eq!(
        (m.x_m, m.y_m, m.yaw_deg, m.upside_down),
        (0.0, 0.0, 0.0, false)
    );
}

/// A robot that ran SLAM publishes `/tf map → odom`: `--poses logged` places each scan at
/// that composed with its odometry, the map-frame pose, as a corrected CARMEN log's. In the
/// fixture the odometry drifts from the Intel corrected log's pose by a growing offset and
/// map → odom undoes it for 98 of 100 scans: the two after the last correction are skipped and
/// the rest give the CARMEN replay's graph; `--poses odometry` gives the drifted one.
#[test]
fn with_map_to_odom_on_tf_logged_poses_are_in_the_map_frame() {
    let dir = tempfile::tempdir().unwrap();
    let carmen = replay(&intel_head(98, dir.path()), PoseSource::Logged);
    let logged = replay(&bag("intel-map-odom.mcap"), PoseSource::Logged);
    let LogRead::Bag(read) = &logged.report.log.read else {
        panic!("not read as a bag");
    };
    assert_eq!(read.poses_from, "/tf map → odom ∘ /odom");
    assert_eq!((read.scans, read.scans_without_pose), (98, 2));
    let (ours, theirs) = (
        logged.localization.timed_poses(),
        carmen.localization.timed_poses(),
    );
    assert_eq!(ours.len(), theirs.len());
    for ((t, p), (u, q)) in ours.iter().zip(&theirs) {
        assert_eq!(t, u);
        let off = (p.x - q.x).hypot(p.y - q.y);
        assert!(
            off < 1e-9 && (p.theta - q.theta).abs() < 1e-9,
            "at {t}: {off} m"
        );
    }
    assert!(graph_text(&logged) == graph_text(&carmen));
    let odometry = replay(&bag("intel-map-odom.mcap"), PoseSource::Odometry);
    let LogRead::Bag(read) = &odometry.report.log.read else {
        panic!("not read as a bag");
    };
    assert_eq!((read.poses_from.as_str(), read.scans), ("/odom", 100));
    assert!(graph_text(&odometry) != graph_text(&carmen));
}

/// A topic picked by name must exist and be of the type; one that is not names what it is.
#[test]
fn topics_picked_by_name_are_checked() {
    let open = |scan: Option<&str>, odom: Option<&str>| {
        let topics = BagTopics {
            scan: scan.map(str::to_owned),
            odom: odom.map(str::to_owned),
        };
        BagReader::open(&bag("intel-lz4.mcap"), LogOptions::default(), &topics)
    };
    assert!(open(Some("/scan"), Some("/odom")).is_ok());
    let wrong_type = open(Some("/odom"), None).err().unwrap().to_string();
    assert!(
        wrong_type.contains("--scan-topic /odom: of type nav_msgs/msg/Odometry"),
        "{wrong_type}"
    );
    let missing = open(None, Some("/wheel_odom")).err().unwrap().to_string();
    assert!(
        missing.contains("--odom-topic /wheel_odom: no such topic"),
        "{missing}"
    );
}

/// Reads every frame of a bag, as a replay does.
fn read_all(path: &Path) -> Result<usize, String> {
    let reader = BagReader::open(path, LogOptions::default(), &BagTopics::default())
        .map_err(|e| e.to_string())?;
    let mut frames = 0;
    for frame in reader {
        frame.map_err(|e| e.to_string())?;
        frames += 1;
    }
    Ok(frames)
}

/// Inputs the fuzzers found (fuzz/README.md), kept as fixtures: each reads as an error naming
/// the file. fuzz-oom-string-length.mcap made the `mcap` crate's record parser allocate 3.5 GB
/// for a Metadata record's string; fuzz-chunk-record-overrun.mcap made its chunk reader
/// subtract past zero (a record longer than its uncompressed chunk).
#[test]
fn inputs_the_fuzzers_found_are_errors() {
    for name in [
        "fuzz-oom-string-length.mcap",
        "fuzz-chunk-record-overrun.mcap",
    ] {
        let message = read_all(&bag(name)).err().unwrap_or_default();
        assert!(message.contains(name), "{name}: {message}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// No corruption of a bag's bytes (overwritten bytes anywhere, or the file cut short)
    /// makes the reader panic: it reads frames or stops with an error naming the bag. The
    /// bags: sqlite3, MCAP, sqlite3 compressed whole, MCAP of compressed messages (in its
    /// folder, whose metadata.yaml says so).
    #[test]
    fn a_corrupt_bag_is_an_error_not_a_panic(
        cut in proptest::option::of(0.0..1.0f64),
        flips in proptest::collection::vec((0.0..1.0f64, any::<u8>()), 0..6),
        which in 0..4usize,
    ) {
        let (name, written) = [
            ("intel-db3/intel-db3.db3", "x.db3"),
            ("intel-tf-only.mcap", "x.mcap"),
            ("intel-db3-zstd-file/intel-db3-zstd-file.db3.zstd", "x.db3.zstd"),
            ("intel-mcap-zstd-message/intel-mcap-zstd-message.mcap", "intel-mcap-zstd-message.mcap"),
        ][which];
        let mut bytes = std::fs::read(bag(name)).unwrap();
        for (at, byte) in flips {
            let i = (at * bytes.len() as f64) as usize % bytes.len();
            bytes[i] = byte;
        }
        if let Some(cut) = cut {
            bytes.truncate((cut * bytes.len() as f64) as usize);
        }
        let dir = tempfile::tempdir().unwrap();
        let mut path = dir.path().join(written);
        std::fs::write(&path, &bytes).unwrap();
        if which == 3 {
            let metadata = bag("intel-mcap-zstd-message/metadata.yaml");
            std::fs::copy(metadata, dir.path().join("metadata.yaml")).unwrap();
            path = dir.path().to_owned();
        }
        if let Err(message) = read_all(&path) {
            let named = path.to_string_lossy();
            prop_assert!(message.contains(&*named), "{}", message);
        }
    }
}
