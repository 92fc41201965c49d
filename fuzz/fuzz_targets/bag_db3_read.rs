//! Any bytes as a rosbag2 sqlite3 file (`.db3`): frames or one error naming the file, never a
//! panic (the same checks as bag_mcap_read).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| read_bytes("x.db3", data));

include!("bag_read.rs");
