//! Any text as a scenario file, read as the command line reads it (`RonFile`), run in a fixed
//! world (rect_room): parsing (an error naming the file), validation and starting the
//! simulation return an error or a value, never panic.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use thinmap::ron_file::{implicit_some, RonFile};
use thinmap::scenario::{Scenario, ScenarioSpec};
use thinmap::world::{World, WorldSpec};

fn world() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| {
        let text = include_str!("../../worlds/rect_room.ron");
        let spec: WorldSpec = ron::from_str(text).expect("rect_room parses");
        World::from_spec(&spec, Path::new("rect_room.ron")).expect("rect_room is valid")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.scenario.ron");
    let spec = match RonFile::from_text(path, text).parse::<ScenarioSpec>(&implicit_some()) {
        Ok(spec) => spec,
        Err(e) => return assert!(e.to_string().contains("fuzz.scenario.ron"), "{e}"),
    };
    if let Ok(scenario) = Scenario::with_world(spec, path, world().clone()) {
        let _ = scenario.simulation();
    }
});
