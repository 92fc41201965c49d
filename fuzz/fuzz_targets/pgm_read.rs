//! Any bytes as a PGM: an error or an image whose pixel count matches its size, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::io::pgm::parse_pgm;

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = parse_pgm(data, Path::new("fuzz.pgm")) {
        let grid = image.threshold(128);
        assert_eq!((grid.width(), grid.height()), (image.width, image.height));
    }
});
