//! Integration tests: `thinmap replay` end to end — a real log's first scans, determinism, the
//! equality with `thinmap run` on a simulated log, bad lines, settings and exit codes. (The
//! reader's line-by-line units are in `carmen`.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use thinmap::io::carmen_read::PoseSource;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The first 200 scans of `intel-corrected.log.gz` and every line before them (ODOM, PARAM,
/// NEFF), gzip-compressed.
fn intel_200() -> PathBuf {
    repo("tests/fixtures/carmen/intel_first_200.log.gz")
}

fn thinmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .expect("the thinmap binary runs")
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Replays `log` into `dir` with `extra` flags; exit code 0 or a panic-free failure.
fn replay(log: &Path, dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "replay",
        log.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = thinmap(&args);
    assert!(!text(&out).contains("panicked"), "{}", text(&out));
    out
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("output exists"))
        .expect("output is JSON")
}

/// A FLASER line of `n` readings of `range`, at `pose` (laser and odometry alike).
fn flaser(n: usize, range: &str, pose: [f64; 3], time_s: f64) -> String {
    let ranges = vec![range; n].join(" ");
    let [x, y, t] = pose;
    format!("FLASER {n} {ranges} {x} {y} {t} {x} {y} {t} {time_s} nohost {time_s}\n")
}

/// A small log of a robot in a 4 m wide room, turning in place, all timestamps `time_s`.
fn room_log(time_s: [f64; 3]) -> String {
    [0.0, 1.0, 2.0]
        .iter()
        .zip(time_s)
        .map(|(turn, t)| flaser(181, "2.0", [0.0, 0.0, *turn], t))
        .collect()
}

#[test]
fn the_first_200_intel_scans_map_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let out = replay(&intel_200(), &a, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert!(text(&out).contains("200 scans"), "{}", text(&out));
    assert!(replay(&intel_200(), &b, &[]).status.success());

    let report = read_json(&a.join("report.json"));
    assert_eq!(report["log"]["scans"], 200);
    // Each scan's NEFF line follows it: the fixture ends at the 200th scan.
    assert_eq!(report["log"]["skipped"]["NEFF"], 199);
    assert_eq!(report["log"]["skipped_malformed"], 0);
    assert_eq!(report["replay"]["poses"], "logged");
    assert_eq!(report["replay"]["first_beam_angle_deg"], -90.0);
    assert_eq!(report["replay"]["max_range_m"], 20.0);
    let timing = &report["timing"];
    assert_eq!(timing["scans"], 200);
    for key in ["per_scan_ms_p50", "per_scan_ms_p99", "wall_time_s"] {
        assert!(timing[key].is_number(), "timing.{key}");
    }
    // Relative timestamps from 32.9 s to 716.9 s.
    let duration_s = timing["log_duration_s"].as_f64().unwrap();
    assert!((duration_s - 684.0082).abs() < 1e-6, "{duration_s}");
    assert!(timing["real_time_factor"].as_f64().unwrap() > 0.0);

    // The lab's first rooms and corridor: a graph with junctions and loops, the same as
    // thinning the final grid once.
    let graph = &report["graph"];
    assert!(graph["nodes"].as_u64().unwrap() > 20, "{graph}");
    assert!(graph["junctions"].as_u64().unwrap() > 10, "{graph}");
    assert!(graph["cycles"].as_u64().unwrap() > 0, "{graph}");
    let vs_batch = &report["incremental_vs_batch"];
    assert_eq!(vs_batch["cycle_rank_equal"], true, "{vs_batch}");
    assert!(
        vs_batch["hausdorff_m"].as_f64().unwrap() <= 0.2,
        "{vs_batch}"
    );

    // graph.json: every edge joins two listed nodes, ids unique.
    let graph_json = read_json(&a.join("graph.json"));
    let ids: std::collections::BTreeSet<u64> = graph_json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_u64().unwrap())
        .collect();
    let features = graph_json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| n["kind"] == "feature")
        .count();
    // Topology nodes and the feature nodes of the corners confirmed on real data.
    assert_eq!(
        ids.len(),
        graph["nodes"].as_u64().unwrap() as usize + features
    );
    for edge in graph_json["edges"].as_array().unwrap() {
        for end in ["from", "to"] {
            assert!(ids.contains(&edge[end].as_u64().unwrap()), "{edge}");
        }
    }

    // Two replays: byte-identical graphs and maps, reports equal but for the wall clock.
    let read = |dir: &Path, name: &str| std::fs::read(dir.join(name)).unwrap();
    for name in ["graph.json", "map.yaml", "map.pgm"] {
        assert_eq!(read(&a, name), read(&b, name), "{name}");
    }
    let without_timing = |dir: &Path| {
        let mut report = read_json(&dir.join("report.json"));
        report.as_object_mut().unwrap().remove("timing");
        report.as_object_mut().unwrap().remove("features");
        report
    };
    assert_eq!(without_timing(&a), without_timing(&b));
}

#[test]
fn a_plain_copy_of_a_gzip_log_replays_the_same() {
    use std::io::Read as _;
    let dir = tempfile::tempdir().unwrap();
    let mut plain = Vec::new();
    flate2::read::GzDecoder::new(std::fs::File::open(intel_200()).unwrap())
        .read_to_end(&mut plain)
        .unwrap();
    // A 50-scan prefix keeps this quick; the name says nothing about the compression.
    let cut = plain
        .split_inclusive(|&b| b == b'\n')
        .scan(0, |scans, line| {
            *scans += usize::from(line.starts_with(b"FLASER"));
            (*scans <= 50).then_some(line.len())
        })
        .sum::<usize>();
    let plain_log = dir.path().join("prefix.log.gz");
    std::fs::write(&plain_log, &plain[..cut]).unwrap();
    let gz_log = dir.path().join("prefix.log");
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, &plain[..cut]).unwrap();
    std::fs::write(&gz_log, gz.finish().unwrap()).unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert!(replay(&plain_log, &a, &[]).status.success());
    assert!(replay(&gz_log, &b, &[]).status.success());
    assert_eq!(read_json(&a.join("report.json"))["log"]["scans"], 50);
    assert_eq!(
        std::fs::read(a.join("graph.json")).unwrap(),
        std::fs::read(b.join("graph.json")).unwrap()
    );
}

#[test]
fn a_simulated_log_replays_to_the_graph_run_maps() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = repo("scenarios/office.ron");
    let scenario = scenario.to_str().unwrap();
    let log = dir.path().join("office.log");
    let duration = ["--duration", "30"];
    let sim = thinmap(
        &[
            &["sim", scenario, "--log", log.to_str().unwrap()],
            &duration[..],
        ]
        .concat(),
    );
    assert!(sim.status.success(), "{}", text(&sim));
    let run_dir = dir.path().join("run");
    let run = thinmap(
        &[
            &["run", scenario, "--out", run_dir.to_str().unwrap()],
            &duration[..],
        ]
        .concat(),
    );
    // 30 s of the tour fails the office checks (they are about the whole tour): exit 1, not 2.
    assert!(matches!(run.status.code(), Some(0 | 1)), "{}", text(&run));
    // The scenario's mapping settings are the defaults, with the simulated laser's 8 m range
    // (a settings file that leaves it out maps at the replay's 20 m).
    let settings = dir.path().join("mapping.ron");
    std::fs::write(&settings, "(grid: (max_range_m: 8.0))\n").unwrap();
    let replay_dir = dir.path().join("replay");
    let out = replay(
        &log,
        &replay_dir,
        &["--settings", settings.to_str().unwrap()],
    );
    assert!(out.status.success(), "{}", text(&out));

    // Logged poses of a simulated log are its TRUEPOS lines, as `run` maps by the truth; the log
    // holds every number exactly, so the frames are the simulation's.
    let run_report = read_json(&run_dir.join("report.json"));
    let replay_report = read_json(&replay_dir.join("report.json"));
    assert_eq!(
        replay_report["log"]["truepos_lines"],
        replay_report["log"]["scans"]
    );
    assert_eq!(
        run_report["timing"]["scans"],
        replay_report["timing"]["scans"]
    );
    for key in ["graph", "incremental_vs_batch", "memory"] {
        assert_eq!(run_report[key], replay_report[key], "{key}");
    }
    assert!(run_report["graph"]["nodes"].as_u64().unwrap() > 5);
    assert_eq!(
        std::fs::read(run_dir.join("graph.json")).unwrap(),
        std::fs::read(replay_dir.join("graph.json")).unwrap()
    );
}

#[test]
fn all_zero_timestamps_give_no_real_time_factor() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("zeros.log");
    std::fs::write(&log, room_log([0.0; 3])).unwrap();
    let out_dir = dir.path().join("o");
    let out = replay(&log, &out_dir, &[]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("real-time factor unknown"),
        "{}",
        text(&out)
    );
    // The law, in a line (no scan of a room this small stops at a growth cap).
    assert!(
        text(&out)
            .contains("incremental = batch: holds (cycle rank equal: true, Hausdorff 0.00 m)\n"),
        "{}",
        text(&out)
    );
    let report = read_json(&out_dir.join("report.json"));
    assert_eq!(report["timing"]["log_duration_s"], Value::Null);
    assert_eq!(report["timing"]["real_time_factor"], Value::Null);
    assert_eq!(report["timing"]["scans"], 3);

    std::fs::write(&log, room_log([10.0, 11.0, 12.5])).unwrap();
    assert!(replay(&log, &out_dir, &[]).status.success());
    let report = read_json(&out_dir.join("report.json"));
    assert_eq!(report["timing"]["log_duration_s"], 2.5);
}

#[test]
fn malformed_lines_exit_2_naming_the_line_or_are_skipped_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let good = flaser(181, "2.0", [0.0; 3], 1.0);
    let cases = [
        (
            "too few readings",
            "FLASER 181 1.0 2.0 0 0 0 0 0 0 1.0 nohost 1.0".to_owned(),
        ),
        ("not a number", flaser(181, "two", [0.0; 3], 2.0)),
        ("NaN", flaser(181, "nan", [0.0; 3], 2.0)),
        ("negative", flaser(181, "-1.5", [0.0; 3], 2.0)),
        ("bad ODOM", "ODOM 1 2 x 0 0 0 2.0 nohost 2.0".to_owned()),
    ];
    for (what, bad) in cases {
        let log = dir.path().join("bad.log");
        std::fs::write(&log, format!("{good}{}\n{good}", bad.trim_end())).unwrap();
        let out = replay(&log, &dir.path().join("strict"), &[]);
        let message = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{what}: {}", text(&out));
        assert!(
            message.contains(&format!("{}:2", log.display())),
            "{what}: {message}"
        );

        let lenient_dir = dir.path().join("lenient");
        let out = replay(&log, &lenient_dir, &["--lenient"]);
        assert!(out.status.success(), "{what}: {}", text(&out));
        assert!(text(&out).contains("skipped 1 malformed"), "{what}");
        let report = read_json(&lenient_dir.join("report.json"));
        assert_eq!(report["log"]["skipped_malformed"], 1, "{what}");
        assert_eq!(report["log"]["first_malformed_line"], 2, "{what}");
        assert_eq!(report["timing"]["scans"], 2, "{what}");
    }
}

#[test]
fn a_log_without_a_usable_scan_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("odom_only.log");
    std::fs::write(&log, "ODOM 0 0 0 0 0 0 1.0 nohost 1.0\nNEFF 3\n").unwrap();
    let out = replay(&log, &dir.path().join("o"), &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("no usable laser scan"),
        "{}",
        text(&out)
    );
    // Lenient, a log whose only scan is malformed has none either.
    std::fs::write(&log, flaser(181, "x", [0.0; 3], 1.0)).unwrap();
    let out = replay(&log, &dir.path().join("o"), &["--lenient"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let missing = dir.path().join("missing.log");
    assert_eq!(
        replay(&missing, &dir.path().join("o"), &[]).status.code(),
        Some(2)
    );
}

#[test]
fn flags_and_settings_files_reach_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("room.log");
    // 180 readings leave the first beam open: the flag sets it.
    let lines: String = (0..3)
        .map(|i| flaser(180, "2.0", [0.0, 0.0, f64::from(i)], f64::from(i)))
        .collect();
    std::fs::write(&log, lines).unwrap();
    let out_dir = dir.path().join("o");
    let out = replay(
        &log,
        &out_dir,
        &[
            "--first-beam-angle",
            "-89.5",
            "--max-range",
            "30",
            "--cell-size",
            "0.05",
            "--poses",
            "odometry",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let report = read_json(&out_dir.join("report.json"));
    assert_eq!(report["replay"]["first_beam_angle_deg"], -89.5);
    assert_eq!(report["replay"]["poses"], "odometry");
    assert_eq!(report["replay"]["max_range_m"], 30.0);
    let grid = &report["settings"]["grid"];
    assert_eq!(grid["cell_m"], 0.05);
    // The keep radius grows to cover the region thinned around a 30 m scan.
    let keep_m = grid["keep_radius_m"].as_f64().unwrap();
    assert!(
        keep_m >= std::f64::consts::SQRT_2 * (30.0 + 1.0 + 2.5) - 1e-9,
        "{keep_m}"
    );

    // A settings file: its values, and the flags over them.
    let settings = dir.path().join("s.ron");
    std::fs::write(
        &settings,
        "(influence_m: 1.5, grid: (max_range_m: 6.0, cell_m: 0.2))",
    )
    .unwrap();
    let out = replay(
        &log,
        &out_dir,
        &[
            "--settings",
            settings.to_str().unwrap(),
            "--cell-size",
            "0.1",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let report = read_json(&out_dir.join("report.json"));
    assert_eq!(report["settings"]["influence_m"], 1.5);
    assert_eq!(report["settings"]["grid"]["max_range_m"], 6.0);
    assert_eq!(report["settings"]["grid"]["cell_m"], 0.1);

    // Bad values and files: exit 2 with the field, or the file, line and column.
    std::fs::write(&settings, "(influence_m: 1.5,\n grid: (cell: 0.2))").unwrap();
    let bad = [
        (
            vec!["--first-beam-angle", "200"],
            "first_beam_angle_deg".to_owned(),
        ),
        (vec!["--max-range=-1"], "max_range_m".to_owned()),
        (vec!["--cell-size", "0"], "cell_m".to_owned()),
        (
            vec!["--settings", settings.to_str().unwrap()],
            format!("{}:2:", settings.display()),
        ),
        (vec!["--poses", "truth"], "odometry".to_owned()),
    ];
    for (flags, needle) in bad {
        let out = replay(&log, &out_dir, &flags);
        assert_eq!(out.status.code(), Some(2), "{flags:?}: {}", text(&out));
        assert!(text(&out).contains(&needle), "{flags:?}: {}", text(&out));
    }
}

/// The whole corrected Intel log: the graph's cycles include the building's loops, the two
/// corridor rings around its inner blocks (points inside those blocks, read off the map; the
/// graph encloses 249 m² and 77 m² there).
#[test]
fn the_intel_graph_loops_around_the_buildings_inner_blocks() {
    use thinmap::io::carmen_read::LogOptions;
    use thinmap::localization::LocalizationParams;
    use thinmap::mapping::MappingConfig;
    use thinmap::replay::{default_mapping_settings, replay_log};

    let log = crate::shared_path("data/intel/intel-corrected.log.gz");
    let mapping = MappingConfig::try_from(default_mapping_settings()).unwrap();
    let output = replay_log(
        &log,
        LogOptions::default(),
        mapping,
        &LocalizationParams::default(),
        None,
    )
    .unwrap();
    assert_eq!(output.report.timing.scans, 910, "every scan is used");
    for block in [[5.3, -10.0], [-3.8, -8.9]] {
        assert!(
            thinmap::truth::loop_around(&output.map.graph, block).is_some(),
            "no cycle around the inner block at {block:?}"
        );
    }
    // And not around a point outside the building.
    assert!(thinmap::truth::loop_around(&output.map.graph, [30.0, 30.0]).is_none());
}

/// Whether incremental = batch is expected to hold on a log yet.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Law {
    Holds,
    /// Known to fail with default settings (issue 19); the test fails the day it holds, so the
    /// list is kept true.
    FailsYet,
}

/// Incremental = batch on a whole shared log with default settings and the poses of `poses`:
/// equal cycle rank and a junction Hausdorff distance of at most 0.2 m; and no artefact hole
/// left in the free space thinned (issue 19: the default stages close them), `artefacts` where
/// known to fail. With `Slam` the map follows every loop closure's solve, and the law is held at
/// the end (issue 21).
fn incremental_equals_batch_on(log: &str, poses: PoseSource, expected: Law, artefacts: Law) {
    use thinmap::io::carmen_read::LogOptions;
    use thinmap::localization::LocalizationParams;
    use thinmap::mapping::MappingConfig;
    use thinmap::replay::{default_mapping_settings, replay_log};

    let path = crate::shared_path(log);
    let mapping = MappingConfig::try_from(default_mapping_settings()).unwrap();
    let options = LogOptions {
        poses,
        ..LogOptions::default()
    };
    let output = replay_log(
        &path,
        options,
        mapping,
        &LocalizationParams::default(),
        None,
    )
    .unwrap();
    let versus = output.report.incremental_vs_batch;
    // The default eviction changes memory only, so a difference is the mapper's own.
    assert_eq!(versus.why_not_exact, None, "{log}");
    let holds = versus.holds();
    match expected {
        Law::Holds => assert!(holds, "{log}: {versus:?}"),
        Law::FailsYet => assert!(
            !holds,
            "{log}: incremental = batch holds now ({versus:?}); mark it Law::Holds"
        ),
    }
    let topology = &output.report.topology;
    let none_left = topology.holes.unknown_only == 0;
    match artefacts {
        Law::Holds => assert!(none_left, "{log}: artefact holes left: {topology:?}"),
        Law::FailsYet => assert!(
            !none_left,
            "{log}: no artefact hole is left now ({topology:?}); mark it Law::Holds"
        ),
    }
    // Each stage's effect adds up to what all of them did.
    let removed: i64 = topology.stages.iter().map(|s| s.loops_removed).sum();
    assert_eq!(
        removed,
        topology.holes_raw.total as i64 - topology.holes.total as i64,
        "{log}"
    );
}

/// One test per shared log, so CI names each log where the law breaks.
macro_rules! law_on_shared_logs {
    ($($name:ident: $log:literal, $poses:ident, $expected:ident, $artefacts:ident;)*) => {
        $(
            #[test]
            fn $name() {
                incremental_equals_batch_on(
                    $log,
                    PoseSource::$poses,
                    Law::$expected,
                    Law::$artefacts,
                );
            }
        )*
    };
}

mod incremental_equals_batch {
    use super::*;

    law_on_shared_logs! {
        intel_corrected: "data/intel/intel-corrected.log.gz", Logged, Holds, Holds;
        fr079_corrected: "data/fr079/freiburg-079-corrected.log.gz", Logged, Holds, Holds;
        // The raw logs' logged poses are their odometry: Intel's smear leaves one unknown
        // stripe longer than the 3 m the stage closes (docs/findings.md).
        intel_raw: "data/intel/intel.clf.gz", Logged, Holds, FailsYet;
        fr079_raw: "data/fr079/fr079.clf.gz", Logged, Holds, Holds;
        // Mapped as a user maps a raw log: poses estimated online, loops closed.
        intel_raw_slam: "data/intel/intel.clf.gz", Slam, Holds, Holds;
        fr079_raw_slam: "data/fr079/fr079.clf.gz", Slam, Holds, Holds;
        // Both fail under forget, which revisits forgotten windows from seeds (2.2 and 2.4 m):
        // the default keeps evicted cells run-length coded.
        belgioioso_corrected: "data/belgioioso/belgioioso-corrected.log.gz", Logged, Holds, Holds;
        edmonton_corrected: "data/edmonton/edmonton-corrected.log.gz", Logged, Holds, Holds;
        fhw_corrected: "data/fhw-museum/fhw-corrected.log.gz", Logged, Holds, Holds;
    }
}

/// The default eviction keeps what it drops, so the report names no reason for the law to
/// break; a settings file asking for the paper's way gets one in report.json.
#[test]
fn a_mode_that_cannot_hold_the_law_says_why_in_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let settings = dir.path().join("forget.ron");
    std::fs::write(&settings, "(grid: (evicted_cells: forget))").unwrap();
    let (plain, forgetting) = (dir.path().join("plain"), dir.path().join("forget"));
    let settings_arg = settings.to_str().unwrap();
    for (out, extra) in [
        (&plain, vec![]),
        (&forgetting, vec!["--settings", settings_arg]),
    ] {
        let run = replay(&intel_200(), out, &extra);
        assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    }
    let why = |out: &Path| {
        read_json(&out.join("report.json"))["incremental_vs_batch"]["why_not_exact"].clone()
    };
    assert_eq!(why(&plain), Value::Null);
    let reason = why(&forgetting);
    assert!(
        reason.as_str().is_some_and(|r| r.starts_with("forget: ")),
        "{reason}"
    );
}

/// `--bench` maps the log with each eviction mode and keeping every window, twice each (in
/// order, then in reverse), prints each one's per-scan figures and law from its faster round
/// with both rounds' p50, and writes nothing.
#[test]
fn replay_bench_times_every_eviction_mode_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let run = replay(&intel_200(), &out, &["--bench"]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    assert!(!out.exists(), "--bench writes no outputs");
    let printed = String::from_utf8_lossy(&run.stdout).into_owned();
    for mode in ["forget", "run_length", "states", "keep_all"] {
        let line = (printed.lines())
            .find(|l| l.starts_with(&format!("replay_bench evicted_cells={mode} ")))
            .unwrap_or_else(|| panic!("no line for {mode} in {printed}"));
        assert!(line.contains("scans=200 "), "{line}");
        assert!(line.contains("per_scan_ms_p50="), "{line}");
        assert!(line.contains("cycle_rank_equal="), "{line}");
        let p50 = |field: &str| -> Vec<f64> {
            let value = (line.split(' ').find_map(|kv| kv.strip_prefix(field))).unwrap();
            value.split('/').map(|v| v.parse().unwrap()).collect()
        };
        let (best, rounds) = (p50("per_scan_ms_p50=")[0], p50("rounds_p50="));
        assert_eq!(rounds.len(), 2, "{line}");
        assert!(rounds.iter().all(|&r| best <= r), "{line}");
    }
    assert!(
        printed.contains("replay_bench p50_over_states evicted_cells=states ratio=1.00"),
        "{printed}"
    );
}

/// A settings file that turns every stage off maps at the replay's own range (it leaves
/// `max_range_m` out) and thins the raw grid: its holes are the `holes_raw` that the default
/// replay reports, and its stages are listed off.
#[test]
fn a_settings_file_without_stages_thins_what_the_default_reports_as_raw() {
    use thinmap::io::carmen_read::LogOptions;
    use thinmap::mapping::MappingConfig;
    use thinmap::replay::{
        default_mapping_settings, load_mapping_settings, replay_log, with_overrides,
        DEFAULT_MAX_RANGE_M,
    };

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("raw.ron");
    std::fs::write(
        &file,
        "(grid: (free_wedge: false), holes: (unknown_only_max_m: None, small_obstacle_max_m: None))",
    )
    .unwrap();
    let raw_settings = with_overrides(load_mapping_settings(&file).unwrap(), None, None);
    assert_eq!(raw_settings.grid.max_range_m, DEFAULT_MAX_RANGE_M);
    let log = crate::shared_path("data/belgioioso/belgioioso-corrected.log.gz");
    let replay = |settings| {
        let mapping = MappingConfig::try_from(settings).unwrap();
        replay_log(
            &log,
            LogOptions::default(),
            mapping,
            &thinmap::localization::LocalizationParams::default(),
            None,
        )
        .unwrap()
        .report
        .topology
    };
    let (raw, staged) = (replay(raw_settings), replay(default_mapping_settings()));
    assert_eq!(raw.holes, staged.holes_raw);
    assert_eq!(raw.holes, raw.holes_raw);
    assert!(raw.stages.iter().all(|s| !s.on));
    assert!(staged.holes.total < staged.holes_raw.total);
}
