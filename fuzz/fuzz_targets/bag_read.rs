// Included by bag_mcap_read.rs and bag_db3_read.rs: not a target of its own.

use std::sync::OnceLock;

use thinmap::io::carmen_read::LogOptions;
use thinmap::io::rosbag::{BagReader, BagTopics};

fn dir() -> &'static tempfile::TempDir {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary folder"))
}

/// Writes `data` as the bag `name` and reads it.
fn read_bytes(name: &str, data: &[u8]) {
    let path = dir().path().join(name);
    std::fs::write(&path, data).unwrap();
    read(&path);
}

/// Reads every frame of the bag at `path`; an error must name the file and end the frames.
fn read(path: &std::path::Path) {
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    let reader = match BagReader::open(path, LogOptions::default(), &BagTopics::default()) {
        Ok(reader) => reader,
        Err(e) => return assert!(e.to_string().contains(&name), "{e}"),
    };
    let mut failed = false;
    for frame in reader.take(100_000) {
        assert!(!failed, "a frame after an error");
        match frame {
            Ok(frame) => assert!(frame.odom.is_finite() && frame.scan.angle_step_rad != 0.0),
            Err(e) => {
                assert!(e.to_string().contains(&name), "{e}");
                failed = true;
            }
        }
    }
}
