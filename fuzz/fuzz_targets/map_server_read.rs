//! A map_server YAML and its image from one input: the bytes before the first NUL are the YAML,
//! the rest is the image, written as `m.pgm` and `m.png` beside it (the YAML names one of them,
//! or neither). Loading returns an error or a map whose cell count matches its frame.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use thinmap::io::map_server::load_map_server;

fn dir() -> &'static tempfile::TempDir {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary folder"))
}

fuzz_target!(|data: &[u8]| {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let (yaml, image) = (&data[..split], data.get(split + 1..).unwrap_or(&[]));
    let dir = dir().path();
    let yaml_path = dir.join("m.yaml");
    std::fs::write(&yaml_path, yaml).unwrap();
    std::fs::write(dir.join("m.pgm"), image).unwrap();
    std::fs::write(dir.join("m.png"), image).unwrap();
    if let Ok(map) = load_map_server(&yaml_path) {
        assert_eq!(map.cells.len(), map.frame.width * map.frame.height);
    }
});
