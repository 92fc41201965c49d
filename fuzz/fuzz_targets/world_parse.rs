//! Any text as a world file: parsing and validation return an error or a world, never panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::world::{World, WorldSpec};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(spec) = ron::from_str::<WorldSpec>(text) {
        let _ = World::from_spec(&spec, Path::new("fuzz.world.ron"));
    }
});
