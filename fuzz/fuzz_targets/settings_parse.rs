//! Any text as a settings file (`replay --settings`, `--localization`): parsed and validated, or
//! an error naming the file and a line, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use thinmap::localization::{LocalizationParams, LocalizationSettings};
use thinmap::mapping::{MappingConfig, MappingSettings};
use thinmap::ron_file::{implicit_some, RonFile};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = RonFile::from_text(Path::new("fuzz.ron"), text);
    let options = implicit_some();
    match file.parse::<MappingSettings>(&options) {
        Ok(settings) => {
            let _ = MappingConfig::try_from(settings);
        }
        Err(e) => assert!(e.to_string().contains("fuzz.ron"), "{e}"),
    }
    if let Ok(settings) = file.parse::<LocalizationSettings>(&options) {
        if let Err(e) = LocalizationParams::try_from(&settings) {
            let _ = file.line_of(&e.field);
        }
    }
});
