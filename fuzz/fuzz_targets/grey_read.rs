//! Any bytes as a plan image (PNG of any colour type, or PGM): an error, or a grey image whose
//! pixel count matches its size, never a panic.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use thinmap::io::grey::read_grey;

fn dir() -> &'static tempfile::TempDir {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary folder"))
}

fuzz_target!(|data: &[u8]| {
    let path = dir().path().join("plan.png");
    std::fs::write(&path, data).unwrap();
    if let Ok(image) = read_grey(&path) {
        assert_eq!(image.pixels.len(), image.width * image.height);
    }
});
