//! Any bytes as a rosbag2 MCAP file: the reader yields frames or one error naming the file, never
//! panics, and nothing after its error.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| read_bytes("x.mcap", data));

include!("bag_read.rs");
