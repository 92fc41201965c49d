//! map_server maps: reading (modes, negate, thresholds, PGM and PNG), writing, bad input.

use std::path::{Path, PathBuf};

use thinmap::geom::CellState::{self, Free, Occupied, Unknown};
use thinmap::io::map_server::{load_map_server, save_map_server};

/// The TurtleBot3 sandbox map, `../shared/data/tb3_sandbox.yaml`.
pub fn tb3() -> PathBuf {
    crate::shared_path("data/tb3_sandbox.yaml")
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn count(cells: &[CellState], state: CellState) -> usize {
    cells.iter().filter(|&&c| c == state).count()
}

#[test]
fn reads_the_tb3_sandbox_and_round_trips_every_cell() {
    let map = load_map_server(&tb3()).unwrap();
    assert_eq!((map.frame.width, map.frame.height), (384, 384));
    assert_eq!(map.frame.resolution_m, 0.05);
    assert_eq!(map.frame.origin_m, [-10.0, -10.0]);
    // The image holds 7903 pixels of 254, 870 of 0 and the rest 205.
    assert_eq!(count(&map.cells, Free), 7903);
    assert_eq!(count(&map.cells, Occupied), 870);
    assert_eq!(count(&map.cells, Unknown), 384 * 384 - 7903 - 870);

    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("copy.yaml");
    save_map_server(&copy, &map).unwrap();
    assert!(dir.path().join("copy.pgm").exists());
    assert_eq!(load_map_server(&copy).unwrap(), map);

    let mut short = map.clone();
    short.cells.pop();
    let err = save_map_server(&dir.path().join("short.yaml"), &short).unwrap_err();
    assert!(err.to_string().contains("short.yaml"), "{err}");
}

#[test]
fn thresholds_negate_and_raw_mode() {
    let dir = tempfile::tempdir().unwrap();
    // Shades 0, 100, 200, 255: occupancy (255 − v)/255 = 1, 0.61, 0.22, 0.
    write(dir.path(), "m.pgm", b"P2 4 1 255\n0 100 200 255\n");
    let yaml = |extra: &str| {
        let text = format!("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n{extra}");
        load_map_server(&write(dir.path(), "m.yaml", text.as_bytes()))
            .unwrap()
            .cells
    };
    assert_eq!(yaml(""), [Occupied, Unknown, Unknown, Free]);
    assert_eq!(
        yaml("occupied_thresh: 0.5\nfree_thresh: 0.3\n"),
        [Occupied, Occupied, Free, Free]
    );
    assert_eq!(yaml("negate: 1\n"), [Free, Unknown, Occupied, Occupied]);
    // Raw: the value is the occupancy in percent; above 100 is unknown.
    assert_eq!(yaml("mode: raw\n"), [Free, Occupied, Unknown, Unknown]);
}

#[test]
fn reads_png_and_scale_mode_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, 3, 1);
        encoder.set_color(png::ColorType::GrayscaleAlpha);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().unwrap();
        writer
            .write_image_data(&[254, 255, 0, 255, 254, 0])
            .unwrap();
    }
    write(dir.path(), "m.png", &bytes);
    let load = |mode: &str| {
        let text = format!("image: m.png\nresolution: 1\norigin: [0, 0, 0]\nmode: {mode}\n");
        load_map_server(&write(dir.path(), "m.yaml", text.as_bytes()))
            .unwrap()
            .cells
    };
    assert_eq!(load("trinary"), [Free, Occupied, Free]);
    assert_eq!(load("scale"), [Free, Occupied, Unknown]);
}

#[test]
fn bad_maps_name_the_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "m.pgm", b"P2 1 1 255\n0\n");
    let error = |text: &str| {
        let path = write(dir.path(), "bad.yaml", text.as_bytes());
        load_map_server(&path).unwrap_err().to_string()
    };
    let has = |msg: String, parts: &[&str]| {
        assert!(
            parts.iter().all(|p| msg.contains(p)),
            "{msg:?} lacks {parts:?}"
        );
    };
    has(
        error("resolution: 1\norigin: [0, 0, 0]\n"),
        &["bad.yaml", "missing key `image`"],
    );
    has(
        error("image: m.pgm\norigin: [0, 0, 0]\n"),
        &["bad.yaml", "`resolution`"],
    );
    has(
        error("image: gone.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
        &["bad.yaml", "gone.pgm"],
    );
    has(
        error("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n"),
        &["bad.yaml:2", "`resolution`", "\"-1\""],
    );
    has(
        error("image: m.pgm\nresolution: 1\norigin: [0, 0]\n"),
        &["bad.yaml:3", "`origin`"],
    );
    has(
        error("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: fuzzy\n"),
        &["bad.yaml:4", "`mode`"],
    );
    has(
        error("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n"),
        &["bad.yaml", "free_thresh 0.9 is above occupied_thresh 0.65"],
    );
    write(dir.path(), "broken.pgm", b"P5 4 4 255\n\x00");
    has(
        error("image: broken.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
        &["bad.yaml", "broken.pgm", "truncated"],
    );
    has(
        load_map_server(&dir.path().join("absent.yaml"))
            .unwrap_err()
            .to_string(),
        &["absent.yaml", "cannot read"],
    );
}
