//! Any text as a Kümmerle relations file: relations or an error naming the file and a line, never
//! a panic; scoring poses against what was read never panics either.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::geom::Pose2;
use thinmap::localization::Relations;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match Relations::parse(&text, Path::new("fuzz.relations")) {
        Ok(relations) => {
            let poses: Vec<(f64, Pose2)> = (0..20)
                .map(|i| (f64::from(i) * 0.5, Pose2::new(f64::from(i), 0.0, 0.1)))
                .collect();
            let _ = relations.score(&poses);
        }
        Err(e) => assert!(e.to_string().contains("fuzz.relations"), "{e}"),
    }
});
