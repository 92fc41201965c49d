//! Any text as a world file, read as the command line reads it (`RonFile`, whose errors locate
//! the token and name the field): an error naming the file or a world, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::ron_file::RonFile;
use thinmap::world::{World, WorldSpec};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.world.ron");
    match RonFile::from_text(path, text).parse::<WorldSpec>(&ron::Options::default()) {
        Ok(spec) => {
            let _ = World::from_spec(&spec, path);
        }
        Err(e) => assert!(e.to_string().contains("fuzz.world.ron"), "{e}"),
    }
});
