//! The bad-input audit, one row per (input kind × class): every input path refuses bad input
//! with exit code 2 and one message that names the file, says where (line and column for text,
//! the field for RON, the line for logs), what was wrong and what was expected; no panic, no
//! backtrace. Rows already covered elsewhere (tests/sim.rs, tests/run.rs, tests/carmen.rs,
//! tests/thinning.rs, tests/topology/cli.rs) are repeated here so the table is the whole audit.

use std::path::Path;
use std::process::Command;

const ROOM: &str = r#"(walls: [(points: [(0, 0), (10, 0), (10, 8), (0, 8)], thickness: 0.2, closed: true, name: "room")])"#;
const GOOD_PGM: &[u8] = b"P2 3 3 255\n0 0 0\n0 254 0\n0 0 0\n";
const YAML_M: &str = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";

/// One bad input: the files written into a fresh folder, the command (`@` stands for the
/// folder), and the substrings its error message must have.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    args: &'static [&'static str],
    needles: &'static [&'static str],
}

fn case(
    name: &'static str,
    files: &[(&'static str, &[u8])],
    args: &'static [&'static str],
    needles: &'static [&'static str],
) -> Case {
    Case {
        name,
        files: files.iter().map(|&(n, b)| (n, b.to_vec())).collect(),
        args,
        needles,
    }
}

const SIM: &[&str] = &["sim", "@/s.ron", "--log", "@/x.log"];
const THIN: &[&str] = &["thin", "@/m.pgm", "@/out.pgm"];
const GRAPH_YAML: &[&str] = &["graph", "@/m.yaml", "--json", "@/g.json"];
const REPLAY: &[&str] = &["replay", "@/x.log", "--out", "@/out"];
const REPLAY_RELATIONS: &[&str] = &[
    "replay",
    "@/x.log",
    "--out",
    "@/out",
    "--relations",
    "@/r.relations",
];
const REPLAY_LOCALIZATION: &[&str] = &[
    "replay",
    "@/x.log",
    "--out",
    "@/out",
    "--poses",
    "slam",
    "--localization",
    "@/l.ron",
];
const REPLAY_SETTINGS: &[&str] = &[
    "replay",
    "@/x.log",
    "--out",
    "@/out",
    "--settings",
    "@/m.ron",
];

fn scenario(body: &str) -> Vec<u8> {
    format!("(world: \"w.ron\", {body})").into_bytes()
}

/// The header of a PNG of `width` × `height` gray pixels, without its data.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Grayscale);
    drop(encoder.write_header().unwrap());
    bytes
}

fn png_of(width: u32, height: u32) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Grayscale);
    let mut writer = encoder.write_header().unwrap();
    writer
        .write_image_data(&vec![254; (width * height) as usize])
        .unwrap();
    drop(writer);
    bytes
}

fn flaser(range: &str) -> String {
    format!("FLASER 3 {range} 1.0 1.0 0 0 0 0 0 0 1.0 nohost 1.0\n")
}

fn cases() -> Vec<Case> {
    let room = ROOM.as_bytes();
    let s = |body: &str| scenario(body);
    let good_log = flaser("1.0");
    let intel = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/carmen/intel_first_200.log.gz"
    ))
    .unwrap();
    let mut rows = vec![
        // Scenario RON (through `thinmap sim`).
        case(
            "scenario syntax",
            &[
                ("w.ron", room),
                ("s.ron", &s("\n  duration_s: 5\n  seed: 3")),
            ],
            SIM,
            // The missing comma's place: the token after it, with the field before it.
            &["s.ron:3:3: `duration_s`: Expected comma (at `seed`)"],
        ),
        case(
            "scenario unknown field",
            &[("w.ron", room), ("s.ron", &s("speed: 3"))],
            SIM,
            &["s.ron:1:18: `speed`: Unexpected field named `speed`", "(at `speed`)"],
        ),
        case(
            "scenario wrong type",
            &[("w.ron", room), ("s.ron", &s(r#"duration_s: "long""#))],
            SIM,
            &["s.ron:1:30: `duration_s`: Expected float (at `\"long\"`)"],
        ),
        case(
            "scenario missing field",
            &[
                ("w.ron", room),
                ("s.ron", &s("start: (x: 5, y: 4), checks: [(metric: cycles)]")),
            ],
            SIM,
            &["s.ron:1:63: `checks[0].bound`: Unexpected missing field named `bound`"],
        ),
        case(
            "scenario NaN",
            &[("w.ron", room), ("s.ron", &s("start: (x: NaN)"))],
            SIM,
            &["s.ron:1: start.x = NaN: expected a number in [-1000, 1000]"],
        ),
        case(
            "scenario infinite",
            &[("w.ron", room), ("s.ron", &s("duration_s: inf"))],
            SIM,
            &["s.ron:1: duration_s = inf: expected a number in [0, 1000000]"],
        ),
        case(
            "scenario out of range",
            &[
                ("w.ron", room),
                ("s.ron", &s("start: (x: 5, y: 4),\n laser: (beams: 0)")),
            ],
            SIM,
            &["s.ron:2: laser.beams = 0: expected a number in [2, 4000]"],
        ),
        case(
            "scenario threshold on the clamp once quantized",
            &[
                ("w.ron", room),
                (
                    "s.ron",
                    &s("start: (x: 5, y: 4), mapping: (grid: (free_below: 0.1200001))"),
                ),
            ],
            SIM,
            &["s.ron:1: mapping.grid.free_below = 0.1200001: expected a probability", "clamp_min_probability"],
        ),
        case(
            "scenario unknown eviction mode beside",
            &[
                ("w.ron", room),
                ("s.ron", &s("start: (x: 5, y: 4), evicted_cells_beside: [states, keep_all]")),
            ],
            SIM,
            &["s.ron:1:", "keep_all", "forget"],
        ),
        case(
            "scenario reference on a metric that compares nothing",
            &[
                ("w.ron", room),
                (
                    "s.ron",
                    &s("start: (x: 5, y: 4), checks: [(metric: cycles, reference: gvg, bound: Equal(1))]"),
                ),
            ],
            SIM,
            &["s.ron", "check 0", "reference"],
        ),
        case(
            "scenario junction tolerance of zero",
            &[
                ("w.ron", room),
                ("s.ron", &s("start: (x: 5, y: 4), claims: (junction_tolerance_m: 0)")),
            ],
            SIM,
            &["s.ron:1: claims.junction_tolerance_m = 0: expected a finite number > 0"],
        ),
        case(
            "scenario bound out of order",
            &[
                ("w.ron", room),
                (
                    "s.ron",
                    &s("start: (x: 5, y: 4), checks: [\n (metric: cycles, bound: Between(2, 1))]"),
                ),
            ],
            SIM,
            &["s.ron:2: checks[0].bound.1 = 1: expected a number ≥ lo = 2"],
        ),
        case(
            "settings out of range",
            &[
                ("x.log", good_log.as_bytes()),
                ("m.ron", b"(margin_m: 0)"),
            ],
            REPLAY_SETTINGS,
            &["margin_m = 0: expected a length in [0.2, 102.4] metres"],
        ),
        case(
            "room settings out of range",
            &[
                ("x.log", good_log.as_bytes()),
                ("m.ron", b"(rooms: true,\n  room_settings: (door_max_m: 0.5))"),
            ],
            REPLAY_SETTINGS,
            &["m.ron:2:", "room_settings.door_max_m = 0.5: expected a width in [door_min_m, 10] metres"],
        ),
        case(
            "an opening of one cell, which opens nothing",
            &[
                ("x.log", good_log.as_bytes()),
                ("m.ron", b"(holes: (\n  open_free_space_m: Some(0.2)))"),
            ],
            REPLAY_SETTINGS,
            &["m.ron:2:", "holes.open_free_space_m = 0.2: expected a width in [0.3, 10] metres"],
        ),
        case(
            "scenario missing world",
            &[("s.ron", &s(""))],
            SIM,
            &["s.ron", "w.ron"],
        ),
        case(
            "scenario empty",
            &[("s.ron", b"")],
            SIM,
            &["s.ron", "empty file"],
        ),
        case(
            "scenario start in a wall",
            &[("w.ron", room), ("s.ron", &s("start: (x: 0.1, y: 4)"))],
            SIM,
            &["s.ron", "start", "room"],
        ),
        case("scenario missing file", &[], SIM, &["s.ron"]),
        // World RON.
        case(
            "world syntax",
            &[
                (
                    "w.ron",
                    b"(walls: [(points: [(0, 0), (1, 0)] thickness: 0.1)])",
                ),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1:36: `walls[0].points`: Expected comma (at `thickness`)"],
        ),
        case(
            "world unknown field",
            &[
                (
                    "w.ron",
                    br#"(boxes: [(center: (1, 1), size: (1, 1), colour: "red")])"#,
                ),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1:41: `boxes[0].colour`: Unexpected field named `colour`"],
        ),
        case(
            "world wrong type",
            &[
                ("w.ron", br#"(boxes: [(center: (1, 1), size: "big")])"#),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1:33: `boxes[0].size`:", "(at `\"big\"`)"],
        ),
        case(
            "world NaN",
            &[
                ("w.ron", b"(boxes: [(center: (NaN, 1), size: (1, 1))])"),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1: boxes[0].center.0 = NaN: expected a finite number in [-1000, 1000]"],
        ),
        case(
            "world infinite",
            &[
                ("w.ron", b"(circles: [(center: (1, 1), radius: inf)])"),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1: circles[0].radius = inf: expected a size in (0, 1000]"],
        ),
        case(
            "world negative size",
            &[
                ("w.ron", b"(boxes: [(center: (1, 1),\n  size: (-1, 1))])"),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:2: boxes[0].size.0 = -1: expected a size in (0, 1000]"],
        ),
        case(
            "world 10^6 m",
            &[
                ("w.ron", b"(boxes: [(center: (1, 1), size: (1e6, 1))])"),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron:1: boxes[0].size.0 = 1000000: expected a size in (0, 1000]"],
        ),
        case(
            "world empty",
            &[("w.ron", b"// nothing yet\n"), ("s.ron", &s(""))],
            SIM,
            &["w.ron", "empty file"],
        ),
        case(
            "world self-intersecting",
            &[
                (
                    "w.ron",
                    b"(polygons: [(points: [(0, 0), (1, 1), (1, 0), (0, 1)])])",
                ),
                ("s.ron", &s("")),
            ],
            SIM,
            &["w.ron", "polygons[0].points", "intersects itself"],
        ),
        // Mapping settings RON (through `thinmap replay --settings`).
        case(
            "settings wrong type",
            &[
                ("x.log", good_log.as_bytes()),
                ("m.ron", b"(grid: (cell_m: 0.1,\n  max_range_m: \"far\"))"),
            ],
            REPLAY_SETTINGS,
            &["m.ron:2:16: `grid.max_range_m`: Expected float (at `\"far\"`)"],
        ),
        case(
            "settings syntax",
            &[
                ("x.log", good_log.as_bytes()),
                ("m.ron", b"(grid: (cell_m: 0.1\n  max_range_m: 8))"),
            ],
            REPLAY_SETTINGS,
            &["m.ron:2:3: `grid.cell_m`: Expected comma (at `max_range_m`)"],
        ),
        // Sweep RON (through `thinmap sweep`).
        case(
            "sweep syntax",
            &[("sw.ron", b"(worlds: [Scenario(\"a.ron\")]\n  seeds: [1])")],
            &["sweep", "@/sw.ron", "--out", "@/out"],
            &["sw.ron:2:3: `worlds`: Expected comma (at `seeds`)"],
        ),
        // PGM (through `thinmap thin`).
        case(
            "pgm bad magic",
            &[("m.pgm", b"P7 1 1 255\n\0")],
            THIN,
            &["m.pgm", "magic number"],
        ),
        case(
            "pgm wrong type",
            &[("m.pgm", b"P2 a 1 255\n0\n")],
            THIN,
            &["m.pgm", "width"],
        ),
        case(
            "pgm maxval out of range",
            &[("m.pgm", b"P2 1 1 70000\n0\n")],
            THIN,
            &["m.pgm", "maxval"],
        ),
        case(
            "pgm pixel above maxval",
            &[("m.pgm", b"P2 2 1 100\n0 200\n")],
            THIN,
            &["m.pgm", "200"],
        ),
        case("pgm empty", &[("m.pgm", b"")], THIN, &["m.pgm", "empty"]),
        case(
            "pgm truncated",
            &[("m.pgm", b"P5\n4 4\n255\n\x00\x00")],
            THIN,
            &["m.pgm", "16"],
        ),
        case(
            "pgm 10^9 cells",
            &[("m.pgm", b"P5 40000 25000 255\n\x00")],
            THIN,
            &["m.pgm", "100000000"],
        ),
        case("pgm missing", &[], THIN, &["m.pgm"]),
        // map_server YAML and image (through `thinmap graph`).
        case(
            "yaml syntax",
            &[
                ("m.pgm", GOOD_PGM),
                ("m.yaml", b"image: m.pgm\nresolution 0.05\n"),
            ],
            GRAPH_YAML,
            &["m.yaml:2:", "key: value"],
        ),
        case(
            "yaml wrong type",
            &[
                ("m.pgm", GOOD_PGM),
                (
                    "m.yaml",
                    b"image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n",
                ),
            ],
            GRAPH_YAML,
            &["m.yaml:2:", "`resolution`", "positive number"],
        ),
        case(
            "yaml NaN",
            &[
                ("m.pgm", GOOD_PGM),
                (
                    "m.yaml",
                    b"image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n",
                ),
            ],
            GRAPH_YAML,
            &["m.yaml", "`resolution`"],
        ),
        case(
            "yaml infinite origin",
            &[
                ("m.pgm", GOOD_PGM),
                (
                    "m.yaml",
                    b"image: m.pgm\nresolution: 0.05\norigin: [inf, 0, 0]\n",
                ),
            ],
            GRAPH_YAML,
            &["m.yaml", "`origin`"],
        ),
        case(
            "yaml out of range",
            &[
                ("m.pgm", GOOD_PGM),
                (
                    "m.yaml",
                    b"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 2\n",
                ),
            ],
            GRAPH_YAML,
            &["m.yaml", "`occupied_thresh`", "0 to 1"],
        ),
        case(
            "yaml missing image",
            &[("m.yaml", YAML_M.as_bytes())],
            GRAPH_YAML,
            &["m.yaml", "m.pgm"],
        ),
        case(
            "yaml empty",
            &[("m.yaml", b"")],
            GRAPH_YAML,
            &["m.yaml", "`image`"],
        ),
        case(
            "yaml empty image",
            &[("m.pgm", b""), ("m.yaml", YAML_M.as_bytes())],
            GRAPH_YAML,
            &["m.yaml", "m.pgm", "empty"],
        ),
        case(
            "yaml truncated pgm",
            &[
                ("m.pgm", b"P5 4 4 255\n\x00"),
                ("m.yaml", YAML_M.as_bytes()),
            ],
            GRAPH_YAML,
            &["m.yaml", "m.pgm"],
        ),
        case(
            "yaml 10^9-cell pgm",
            &[
                ("m.pgm", b"P5 40000 25000 255\n\x00"),
                ("m.yaml", YAML_M.as_bytes()),
            ],
            GRAPH_YAML,
            &["m.yaml", "m.pgm", "100000000"],
        ),
        case("yaml missing file", &[], GRAPH_YAML, &["m.yaml"]),
        // Relations files (through `thinmap replay --relations`), read before the replay.
        case(
            "relations not a number",
            &[
                ("x.log", good_log.as_bytes()),
                ("r.relations", b"1.0 2.0 0 0 0 0 0 0\n1.0 2.0 abc 0 0 0 0 0\n"),
            ],
            REPLAY_RELATIONS,
            &["r.relations:2:", "field 3 (x)", "abc"],
        ),
        case(
            "relations short line",
            &[("x.log", good_log.as_bytes()), ("r.relations", b"1.0 2.0 0 0\n")],
            REPLAY_RELATIONS,
            &["r.relations:1:", "4 fields, expected 8"],
        ),
        case("relations missing file", &[("x.log", good_log.as_bytes())], REPLAY_RELATIONS, &["r.relations"]),
        // The estimator's settings (through `thinmap replay --localization`).
        case(
            "localization out of range",
            &[("x.log", good_log.as_bytes()), ("l.ron", b"(\n  loops: (\n    max_ambiguity: 2,\n  ),\n)\n")],
            REPLAY_LOCALIZATION,
            &["l.ron:3", "loops.max_ambiguity = 2", "[0, 1]"],
        ),
        case(
            "localization unknown field",
            &[("x.log", good_log.as_bytes()), ("l.ron", b"(\n  loop_closure: true,\n  loopz: (),\n)\n")],
            REPLAY_LOCALIZATION,
            &["l.ron:3", "loopz"],
        ),
        case("localization missing file", &[("x.log", good_log.as_bytes())], REPLAY_LOCALIZATION, &["l.ron"]),
        // CARMEN logs (through `thinmap replay`).
        case(
            "log syntax",
            &[("x.log", format!("{good_log}FLASER x\n").as_bytes())],
            REPLAY,
            &["x.log:2:"],
        ),
        case(
            "log wrong type",
            &[("x.log", format!("{good_log}{}", flaser("far")).as_bytes())],
            REPLAY,
            &["x.log:2:"],
        ),
        case(
            "log NaN",
            &[("x.log", format!("{good_log}{}", flaser("nan")).as_bytes())],
            REPLAY,
            &["x.log:2:"],
        ),
        case(
            "log infinite",
            &[("x.log", format!("{good_log}{}", flaser("inf")).as_bytes())],
            REPLAY,
            &["x.log:2:"],
        ),
        case(
            "log absurd count",
            &[(
                "x.log",
                format!("{good_log}FLASER 1000000000 1\n").as_bytes(),
            )],
            REPLAY,
            &["x.log:2:"],
        ),
        case(
            "log empty",
            &[("x.log", b"")],
            REPLAY,
            &["x.log", "empty file"],
        ),
        case("log missing", &[], REPLAY, &["x.log"]),
        // CLI arguments.
        case(
            "cli unknown command",
            &[],
            &["frobnicate"],
            &["Usage", "frobnicate"],
        ),
        case("cli missing argument", &[], &["thin"], &["Usage"]),
        case(
            "cli bad number",
            &[("m.pgm", GOOD_PGM)],
            &[
                "graph",
                "@/m.pgm",
                "--resolution",
                "fine",
                "--json",
                "@/g.json",
            ],
            &["--resolution", "fine"],
        ),
        case(
            "cli NaN",
            &[("m.pgm", GOOD_PGM)],
            &[
                "graph",
                "@/m.pgm",
                "--resolution",
                "NaN",
                "--json",
                "@/g.json",
            ],
            &["resolution"],
        ),
    ];
    // Files that need building.
    rows.push(Case {
        name: "yaml 10^9-cell png",
        files: vec![
            ("m.png", png_header(40_000, 25_000)),
            ("m.yaml", YAML_M.replace("m.pgm", "m.png").into_bytes()),
        ],
        args: GRAPH_YAML,
        needles: &["m.yaml", "m.png", "100000000"],
    });
    let mut cut_png = png_of(8, 8);
    cut_png.truncate(cut_png.len() - 20);
    rows.push(Case {
        name: "yaml truncated png",
        files: vec![
            ("m.png", cut_png),
            ("m.yaml", YAML_M.replace("m.pgm", "m.png").into_bytes()),
        ],
        args: GRAPH_YAML,
        needles: &["m.yaml", "m.png"],
    });
    rows.extend(route_cases());
    let black = b"P2 3 3 255\n0 0 0\n0 0 0\n0 0 0\n".to_vec();
    rows.push(Case {
        name: "score: a GeoJSON node without an id",
        files: vec![(
            "g.geojson",
            br#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"frame": "map"}, "geometry": {"type": "Point", "coordinates": [1, 2]}}]}"#.to_vec(),
        )],
        args: &["score", "@/g.geojson", "--scenario", "scenarios/occlusion.ron", "--out", "@/out"],
        needles: &["g.geojson", "features[0].properties.id", "unsigned"],
    });
    rows.push(Case {
        name: "score: a graph file that is not JSON",
        files: vec![("g.json", b"{ nodes: [".to_vec())],
        args: &[
            "score",
            "@/g.json",
            "--scenario",
            "scenarios/occlusion.ron",
            "--out",
            "@/out",
        ],
        needles: &["g.json:1:"],
    });
    rows.push(Case {
        name: "rooms of a map with no free cell",
        files: vec![("m.pgm", black)],
        args: &["rooms", "@/m.pgm", "--out", "@/out"],
        needles: &["m.pgm", "no free pixel"],
    });
    rows.push(Case {
        name: "rooms with a door range upside down",
        files: vec![("m.pgm", room_pgm())],
        args: &["rooms", "@/m.pgm", "--door-min", "2", "--out", "@/out"],
        needles: &[
            "--door-max",
            "door_max_m = 1.6: expected a width in [door_min_m, 10] metres",
        ],
    });
    rows.push(Case {
        name: "thin a PGM image with a map_server stage",
        files: vec![("m.pgm", room_pgm())],
        args: &["thin", "@/m.pgm", "@/out.pgm", "--open-free-space", "0.3"],
        needles: &[
            "m.pgm",
            "--open-free-space",
            "a PGM image is thinned as it is",
        ],
    });
    rows.push(Case {
        name: "an opening under three cells of the map",
        files: vec![
            ("m.pgm", GOOD_PGM.to_vec()),
            ("m.yaml", YAML_M.as_bytes().to_vec()),
        ],
        args: &[
            "graph",
            "@/m.yaml",
            "--json",
            "@/g.json",
            "--open-free-space",
            "0.1",
        ],
        needles: &["--open-free-space 0.1", "three cells of this map (0.15 m)"],
    });
    rows.push(Case {
        name: "graph with a negative opening",
        files: vec![],
        args: &[
            "graph",
            "@/m.yaml",
            "--json",
            "@/g.json",
            "--open-free-space=-1",
        ],
        needles: &[
            "--open-free-space",
            "-1",
            "expected a width in (0, 10] metres",
        ],
    });
    rows.push(Case {
        name: "rooms study with a ratio out of range",
        files: vec![],
        args: &["study", "rooms", "@", "--narrower-ratio", "1.5"],
        needles: &[
            "--narrower-ratio",
            "narrower_ratio = 1.5: expected a ratio in (0, 1]",
        ],
    });
    rows.push(Case {
        name: "rooms study: a plan the size of no ground truth",
        files: vec![
            (
                "x.png",
                b"P2 4 3 255\n255 255 255 255\n255 255 255 255\n255 255 255 255\n".to_vec(),
            ),
            ("x_gt_segmentation.png", GOOD_PGM.to_vec()),
        ],
        args: &["study", "rooms", "@", "--out", "@/out"],
        needles: &["x.png", "4 × 3", "x_gt_segmentation.png", "3 × 3"],
    });
    rows.extend(bag_cases());
    // settings_parse found it: the comment walk sliced text inside the 'ɐ'.
    rows.push(Case {
        name: "settings with an unclosed comment round a two-byte character",
        files: vec![
            ("x.log", b"FLASER 1 1.0 0 0 0 0 0 0 0.0 h 0.0\n".to_vec()),
            ("m.ron", "(grid: /*(cell_m: (cE\u{250}l".as_bytes().to_vec()),
        ],
        args: REPLAY_SETTINGS,
        needles: &["m.ron:1:", "Unclosed block comment"],
    });
    rows.push(Case {
        name: "log truncated gzip",
        files: vec![("x.log", intel[..intel.len() / 2].to_vec())],
        args: REPLAY,
        needles: &["x.log:", "truncated"],
    });
    rows
}

/// Bad ROS 2 bags, from tests/fixtures/rosbag/bags (made by make_bags.py).
fn bag_cases() -> Vec<Case> {
    let fixture = |name: &str| {
        std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/fixtures/rosbag/bags")
                .join(name),
        )
        .unwrap()
    };
    let replay_bag: &'static [&'static str] = &["replay", "@/x.mcap", "--out", "@/out"];
    let row = |name, file: &str, needles| Case {
        name,
        files: vec![("x.mcap", fixture(file))],
        args: replay_bag,
        needles,
    };
    vec![
        row(
            "bag with a truncated chunk",
            "bad-truncated.mcap",
            &[
                "x.mcap",
                "ended in the middle of a record",
                "after topic /scan, message index 16",
            ],
        ),
        row(
            "bag with an unknown chunk compression",
            "bad-compression.mcap",
            &[
                "x.mcap",
                "compression format `lzo`",
                "after topic /scan, message index 16",
            ],
        ),
        row(
            "bag scan with angle_increment 0",
            "bad-zero-increment.mcap",
            &[
                "x.mcap",
                "topic /scan, message index 3",
                "angle_increment = 0",
            ],
        ),
        row(
            "bag with a point cloud and no laser scan",
            "bad-no-scan.mcap",
            &[
                "x.mcap",
                "no sensor_msgs/msg/LaserScan topic",
                "/points (sensor_msgs/msg/PointCloud2)",
            ],
        ),
        Case {
            name: "bag scan topic of another type",
            files: vec![("x.mcap", fixture("intel-lz4.mcap"))],
            args: &[
                "replay",
                "@/x.mcap",
                "--scan-topic",
                "/tf",
                "--out",
                "@/out",
            ],
            needles: &["x.mcap", "--scan-topic /tf: of type tf2_msgs/msg/TFMessage"],
        },
        Case {
            name: "bag db3 that is not a database",
            files: vec![("x.db3", b"SQLite format 3\0 but not really".repeat(40))],
            args: &["replay", "@/x.db3", "--out", "@/out"],
            needles: &["x.db3", "not a database"],
        },
        Case {
            name: "bag folder with broken metadata.yaml",
            files: vec![(
                "metadata.yaml",
                b"rosbag2_bagfile_information:\n  storage_identifier: [mcap\n".to_vec(),
            )],
            args: &["replay", "@", "--out", "@/out"],
            needles: &["metadata.yaml:"],
        },
        Case {
            name: "bag with a message whose zstd is cut short",
            files: vec![
                ("metadata.yaml", fixture("bad-message-zstd/metadata.yaml")),
                (
                    "bad-message-zstd.db3",
                    fixture("bad-message-zstd/bad-message-zstd.db3"),
                ),
            ],
            args: &["replay", "@", "--out", "@/out"],
            needles: &[
                "bad-message-zstd.db3",
                "topic /scan, message index 3",
                "zstd",
            ],
        },
        Case {
            name: "bag folder compressed other than with zstd",
            files: vec![(
                "metadata.yaml",
                b"rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  \
                  relative_file_paths: [x.db3]\n  compression_mode: MESSAGE\n  \
                  compression_format: lz4\n"
                    .to_vec(),
            )],
            args: &["replay", "@", "--out", "@/out"],
            needles: &["metadata.yaml", "compression_format = \"lz4\"", "zstd only"],
        },
        Case {
            name: "bag file named .zstd that is not zstd",
            files: vec![("x.db3.zstd", b"SQLite format 3\0".repeat(40))],
            args: &["replay", "@/x.db3.zstd", "--out", "@/out"],
            needles: &["x.db3.zstd", "zstd"],
        },
    ]
}

/// A 2 m square room at 5 cm: a one-cell wall round free cells, as a map_server P2 image.
fn room_pgm() -> Vec<u8> {
    let side = 40;
    let mut text = format!("P2 {side} {side} 255\n");
    for row in 0..side {
        let line: Vec<&str> = (0..side)
            .map(
                |col| match row == 0 || col == 0 || row == side - 1 || col == side - 1 {
                    true => "0",
                    false => "254",
                },
            )
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    text.into_bytes()
}

/// Bad starts and goals of `thinmap route` on a map.yaml.
fn route_cases() -> Vec<Case> {
    let yaml = b"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n".to_vec();
    let files = || vec![("m.yaml", yaml.clone()), ("m.pgm", room_pgm())];
    let row = |name, args, needles| Case {
        name,
        files: files(),
        args,
        needles,
    };
    vec![
        row(
            "route start inside a wall",
            &[
                "route", "@/m.yaml", "--from", "0.02,1", "--to", "1,1", "--out", "@/out",
            ],
            &["--from", "the start (0.02, 1)", "cannot stand", "m.yaml"],
        ),
        row(
            "route goal outside the map",
            &[
                "route", "@/m.yaml", "--from", "1,1", "--to", "5,-3", "--out", "@/out",
            ],
            &["--to", "the goal (5, -3) lies outside the map", "m.yaml"],
        ),
        row(
            "route start too near a wall for the robot",
            &[
                "route", "@/m.yaml", "--from", "0.2,1", "--to", "1,1", "--out", "@/out",
            ],
            &["--from", "radius 0.25 m", "0.20 m from it"],
        ),
        row(
            "route point not X,Y",
            &[
                "route", "@/m.yaml", "--from", "1;1", "--to", "1,1", "--out", "@/out",
            ],
            &["--from", "expected X,Y in metres"],
        ),
        row(
            "route folder without map.yaml",
            &[
                "route", "@", "--from", "1,1", "--to", "1,1", "--out", "@/out",
            ],
            &["the folder has no map.yaml"],
        ),
        row(
            "route zero radius",
            &[
                "route",
                "@/m.yaml",
                "--from",
                "1,1",
                "--to",
                "1,1",
                "--robot-radius",
                "0",
            ],
            &["--robot-radius", "expected a positive number of metres"],
        ),
    ]
}

fn run(dir: &Path, args: &[&str]) -> std::process::Output {
    let folder = dir.to_str().unwrap();
    let args: Vec<String> = args.iter().map(|a| a.replacen('@', folder, 1)).collect();
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(&args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the thinmap binary runs")
}

#[test]
fn every_bad_input_exits_2_with_a_located_message() {
    let mut failures = Vec::new();
    for case in cases() {
        let dir = tempfile::tempdir().unwrap();
        for (name, bytes) in &case.files {
            std::fs::write(dir.path().join(name), bytes).unwrap();
        }
        let out = run(dir.path(), case.args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let missing: Vec<_> = case
            .needles
            .iter()
            .filter(|n| !stderr.contains(*n))
            .collect();
        let panicked = stderr.contains("panicked") || stderr.contains("stack backtrace");
        if out.status.code() != Some(2) || !missing.is_empty() || panicked {
            failures.push(format!(
                "{}: exit {:?}, missing {missing:?}:\n{stderr}",
                case.name,
                out.status.code()
            ));
        }
        for output in ["out.pgm", "g.json", "out", "x.log"] {
            let wrote = dir.path().join(output);
            let ours = case.files.iter().any(|(n, _)| *n == output);
            // An output folder may be made (with its `.thinmap-out` marker) before the input is
            // read; it must hold nothing else.
            let written = match std::fs::read_dir(&wrote) {
                Ok(mut entries) => {
                    entries.any(|e| !e.unwrap().file_name().to_string_lossy().starts_with('.'))
                }
                Err(_) => wrote.exists(),
            };
            if !ours && written {
                failures.push(format!("{}: wrote {output}", case.name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
