//! Any bytes as a CARMEN log (plain or gzip), strict or lenient: the reader yields frames and
//! errors, never panics, and stops after an error in strict mode.
#![no_main]

use libfuzzer_sys::fuzz_target;
use thinmap::io::carmen_read::{CarmenReader, LogOptions, PoseSource};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, log)) = data.split_first() else {
        return;
    };
    let options = LogOptions {
        lenient: mode & 1 == 1,
        poses: if mode & 2 == 2 {
            PoseSource::Odometry
        } else {
            PoseSource::Logged
        },
        ..LogOptions::default()
    };
    let Ok(reader) = CarmenReader::from_reader(log, "fuzz.log", options) else {
        return;
    };
    let mut errors_seen = 0;
    for item in reader.take(100_000) {
        if item.is_err() {
            errors_seen += 1;
            if !options.lenient {
                assert_eq!(
                    errors_seen, 1,
                    "a strict reader yields nothing after an error"
                );
            }
        } else if !options.lenient {
            assert_eq!(
                errors_seen, 0,
                "a strict reader yields nothing after an error"
            );
        }
    }
});
