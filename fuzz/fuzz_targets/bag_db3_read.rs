//! Any bytes as a rosbag2 sqlite3 file (`.db3`): frames or one error naming the file, never a
//! panic (the same checks as bag_mcap_read).
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use thinmap::io::carmen_read::LogOptions;
use thinmap::io::rosbag::{BagReader, BagTopics};

fn dir() -> &'static tempfile::TempDir {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary folder"))
}

fuzz_target!(|data: &[u8]| {
    let path = dir().path().join("x.db3");
    std::fs::write(&path, data).unwrap();
    read(&path);
});

include!("bag_read.rs");
