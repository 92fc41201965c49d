//! Integration tests: `thinmap run` end to end — report, graph, checks, exit codes, shifts.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use thinmap::scenario::{run_scenario, RunOptions, Scenario};
use thinmap::topology::NodeKind;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn thinmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .expect("the thinmap binary runs")
}

fn clean_scenario() -> PathBuf {
    repo("tests/fixtures/scenarios/occlusion_clean.ron")
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("output exists"))
        .expect("output is JSON")
}

#[test]
fn run_writes_a_report_and_a_graph_and_passes_its_checks() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let result = thinmap(&[
        "run",
        clean_scenario().to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert_eq!(
        result.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert!(
        stdout.contains("cycle_rank") && stdout.contains("pass"),
        "{stdout}"
    );
    let report = read_json(&dir.join("report.json"));
    for key in [
        "passed",
        "checks",
        "timing",
        "memory",
        "incremental_vs_batch",
        "graph",
    ] {
        assert!(report.get(key).is_some(), "report.json lacks `{key}`");
    }
    for key in [
        "scans",
        "per_scan_ms_p50",
        "per_scan_ms_p99",
        "sim_time_s",
        "wall_time_s",
    ] {
        assert!(report["timing"][key].is_number(), "timing.{key}");
    }
    for key in [
        "windows_total",
        "windows_with_grid_max",
        "grid_bytes_peak",
        "grid_bytes_full",
        "topology_bytes",
        "evicted_bytes_peak",
        "kept_bytes",
    ] {
        assert!(report["memory"][key].is_u64(), "memory.{key}");
    }
    let memory = &report["memory"];
    assert_eq!(
        memory["kept_bytes"].as_u64(),
        Some(
            memory["topology_bytes"].as_u64().unwrap()
                + memory["evicted_bytes_peak"].as_u64().unwrap()
        )
    );
    assert_eq!(report["evicted_cells_beside"], Value::Array(Vec::new()));
    // The clean occlusion world holds both of the paper's claims; the GVG has boundary edges.
    let paper = &report["paper_claims"];
    assert_eq!(paper["no_boundary_edges"]["holds"], true);
    assert_eq!(paper["no_weak_meet_points"]["holds_pruned"], true);
    assert!(paper["no_boundary_edges"]["gvg"].as_u64() >= Some(4));
    assert_eq!(report["passed"], Value::Bool(true));
    assert_eq!(report["graph"]["cycles"], 1, "the loop around O");
    assert_eq!(report["incremental_vs_batch"]["cycle_rank_equal"], true);
    for graph in ["thinning", "pruned", "gvg", "grid_gvd"] {
        for key in [
            "boundary_edges",
            "weak_meet_points",
            "indent_meet_points",
            "frontier_end_points",
            "junctions",
            "cycles",
        ] {
            assert!(
                report["claims"][graph][key].is_u64(),
                "claims.{graph}.{key}"
            );
        }
    }
    // The GVG of the room around "O": a bisector into each of the room's four corners.
    assert!(report["claims"]["gvg"]["boundary_edges"].as_u64() >= Some(4));
    assert_eq!(report["claims"]["gvg"]["cycles"], 1);
    let graph = read_json(&dir.join("graph.json"));
    let ids: Vec<u64> = graph["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_u64().unwrap())
        .collect();
    for edge in graph["edges"].as_array().unwrap() {
        assert!(
            ids.contains(&edge["from"].as_u64().unwrap())
                && ids.contains(&edge["to"].as_u64().unwrap())
        );
    }
}

#[test]
fn same_scenario_and_seed_give_identical_outputs_but_timing() {
    let out = tempfile::tempdir().unwrap();
    let runs: Vec<PathBuf> = (0..2).map(|i| out.path().join(format!("run{i}"))).collect();
    for dir in &runs {
        let result = thinmap(&[
            "run",
            "scenarios/occlusion.ron",
            "--duration",
            "8",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(result.status.code().is_some_and(|c| c <= 1));
    }
    let graph = |d: &PathBuf| std::fs::read(d.join("graph.json")).unwrap();
    assert_eq!(
        graph(&runs[0]),
        graph(&runs[1]),
        "graph.json differs between two runs"
    );
    let report = |d: &PathBuf| {
        let mut r = read_json(&d.join("report.json"));
        r.as_object_mut().unwrap().remove("timing");
        r.as_object_mut().unwrap().remove("features");
        r
    };
    assert_eq!(report(&runs[0]), report(&runs[1]));
}

#[test]
fn a_failing_check_exits_one_after_running_every_check() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("fail.ron");
    let text = std::fs::read_to_string(clean_scenario()).unwrap()
        .replace("\"../../../worlds/occlusion.ron\"", &format!("{:?}", repo("worlds/occlusion.ron")))
        .replace("(metric: cycle_rank, bound: Equal(1)),", "(metric: junctions, bound: AtLeast(1000)), (metric: cycle_rank, bound: Equal(1)), (metric: boundary_edges, graph: gvg, bound: AtLeast(4)), (metric: scans_to_follow_change, object: \"O\", bound: AtMost(10)), (metric: loop_around, graph: pruned, object: \"O\", bound: Equal(1)),");
    std::fs::write(&scenario, text).unwrap();
    let out = dir.path().join("o");
    let result = thinmap(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert_eq!(result.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("FAIL"), "{stdout}");
    let report = read_json(&out.join("report.json"));
    let checks = report["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 6, "every check runs");
    assert_eq!(report["passed"], false);
    let passed: Vec<bool> = checks
        .iter()
        .map(|c| c["passed"].as_bool().unwrap())
        .collect();
    assert_eq!(passed, [false, true, true, false, true, true]);
    assert_eq!(checks[2]["graph"], "gvg");
    assert_eq!(checks[2]["measured"], 4.0, "the room's four corners");
    assert_eq!(
        checks[3]["measured"],
        Value::Null,
        "a metric the run cannot measure (O never moves) fails, unmeasured"
    );
    assert_eq!(checks[4]["name"], "loop_around(O)");
}

#[test]
fn out_never_overwrites_what_the_user_had() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("precious.txt");
    std::fs::write(&file, "mine").unwrap();
    let result = thinmap(&[
        "run",
        clean_scenario().to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("precious.txt"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    let result = thinmap(&[
        "run",
        clean_scenario().to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        result.status.code(),
        Some(2),
        "a foreign non-empty folder is refused"
    );
    assert!(!dir.path().join("report.json").exists());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
}

#[test]
fn bad_shift_and_bad_checks_exit_two() {
    let result = thinmap(&["run", clean_scenario().to_str().unwrap(), "--shift", "1,x"]);
    assert_eq!(result.status.code(), Some(2));
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("bad.ron");
    std::fs::write(
        &scenario,
        "(world: \"w.ron\", checks: [(metric: loop_around, bound: Equal(1))])",
    )
    .unwrap();
    std::fs::write(dir.path().join("w.ron"), "()").unwrap();
    let result = thinmap(&["run", scenario.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("bad.ron") && stderr.contains("`object` is required"),
        "{stderr}"
    );
    for (text, expected) in [
        (
            "(world: \"w.ron\", checks: [(metric: loop_around, object: \"P\", bound: Equal(1))])",
            "names object \"P\", which the world does not have",
        ),
        (
            "(world: \"w.ron\", claims: (indent_tolerance_m: -1))",
            "indent_tolerance_m",
        ),
        (
            "(world: \"w.ron\", gvg: (arc_tolerance_m: 0))",
            "arc_tolerance_m",
        ),
    ] {
        std::fs::write(&scenario, text).unwrap();
        let result = thinmap(&["run", scenario.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("bad.ron") && stderr.contains(expected),
            "{text}: {stderr}"
        );
    }
}

/// Shifting the world moves the graph with it: same counts, junctions within 0.3 m.
#[test]
fn shifted_worlds_give_the_same_graph_moved() {
    let scenario = Scenario::load(&clean_scenario()).unwrap();
    let base = run_scenario(&scenario, &RunOptions::default()).unwrap();
    for shift in [[3.37, -7.91], [0.05, 0.05], [-12.34, 5.67], [10.0, 10.0]] {
        let moved = shifted_run(&scenario, shift);
        assert_eq!(
            base.graph.edges.len(),
            moved.graph.edges.len(),
            "edges at shift {shift:?}"
        );
        assert_eq!(
            base.graph.cycle_rank(),
            moved.graph.cycle_rank(),
            "cycles at shift {shift:?}"
        );
        let a = junctions_moved_back(&base.graph, [0.0, 0.0]);
        let b = junctions_moved_back(&moved.graph, shift);
        assert_eq!(a.len(), b.len(), "junctions at shift {shift:?}");
        for (p, nearest) in a.iter().zip(nearest_m(&a, &b)) {
            assert!(
                nearest <= 0.3,
                "junction {p:?} moved by {nearest} m at shift {shift:?}"
            );
        }
    }
}

/// The scenario run with its world and start moved by `shift_m`.
fn shifted_run(scenario: &Scenario, shift_m: [f64; 2]) -> thinmap::scenario::RunOutput {
    let options = RunOptions {
        shift_m,
        ..RunOptions::default()
    };
    run_scenario(scenario, &options).unwrap()
}

/// The graph's junctions, moved back by `shift_m`.
fn junctions_moved_back(graph: &thinmap::topology::Graph, shift_m: [f64; 2]) -> Vec<[f64; 2]> {
    (graph.nodes.iter())
        .filter(|n| n.kind == NodeKind::Junction)
        .map(|n| [n.position_m[0] - shift_m[0], n.position_m[1] - shift_m[1]])
        .collect()
}

/// For each of `these` points, its distance to the nearest of `those`.
fn nearest_m(these: &[[f64; 2]], those: &[[f64; 2]]) -> Vec<f64> {
    (these.iter())
        .map(|p| {
            (those.iter())
                .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// `--frames 10` on the occlusion scenario: map.png shows the walls and the skeleton in their
/// colours, map.svg is XML, build.gif has a frame every 10 scans and the final map, run.mcap
/// holds the four topics.
#[test]
fn a_run_draws_its_map_animates_its_build_and_records_for_foxglove() {
    use crate::render::{count_gif_frames, decode_png, pixel_at};
    use thinmap::render::{colour, FigureLimits};

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let result = thinmap(&[
        "run",
        clean_scenario().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "10",
        "--overlay",
        "gvg",
    ]);
    assert_eq!(result.status.code(), Some(0), "{result:?}");

    // The same run through the library gives the figure's geometry, to find pixels by metres.
    let scenario = Scenario::load(&clean_scenario()).unwrap();
    let options = RunOptions {
        record: Some(thinmap::record::RecordOptions {
            overlay: Some(thinmap::scenario::GraphKind::Gvg),
            ..Default::default()
        }),
        ..RunOptions::default()
    };
    let run = run_scenario(&scenario, &options).unwrap();
    let figure = run.recorded.expect("recorded").figure;
    let png = std::fs::read(out.join("map.png")).unwrap();
    assert!(
        png == figure.to_png(&FigureLimits::default()).unwrap(),
        "the CLI draws the library's figure"
    );
    let image = decode_png(&png);
    assert!(image.0 >= 200 && image.1 >= 200, "{}×{}", image.0, image.1);
    let view = figure.view(&FigureLimits::default());
    // The room's south wall (occlusion.ron) and the middle of the longest edge.
    let wall = figure
        .walls_m
        .iter()
        .find(|w| w[0][1] == w[1][1] && w[0][1] < 0.5)
        .unwrap();
    let wall_mid = [(wall[0][0] + wall[1][0]) / 2.0, wall[0][1]];
    assert_eq!(pixel_at(&image, view.to_px(wall_mid)), colour::WALL);
    let edge = run
        .graph
        .edges
        .iter()
        .max_by(|a, b| a.length_m.total_cmp(&b.length_m))
        .unwrap();
    let on_edge = edge.polyline_m[edge.polyline_m.len() / 2];
    assert_eq!(pixel_at(&image, view.to_px(on_edge)), colour::EDGE);

    let timing = decode_png(&std::fs::read(out.join("timing.png")).unwrap());
    assert!(
        timing.0 >= 200 && timing.1 >= 200,
        "the per-scan timing plot"
    );
    let timing_svg = std::fs::read_to_string(out.join("timing.svg")).unwrap();
    roxmltree::Document::parse(&timing_svg).expect("timing.svg is well-formed XML");
    let svg = std::fs::read_to_string(out.join("map.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("map.svg is well-formed XML");
    assert!(svg.contains("gvg"), "the overlay is in the legend");

    let scans = read_json(&out.join("report.json"))["timing"]["scans"]
        .as_u64()
        .unwrap() as usize;
    let (_, _, frames) = count_gif_frames(&std::fs::read(out.join("build.gif")).unwrap());
    assert_eq!(
        frames,
        scans.div_ceil(10) + 1,
        "a frame every 10 scans, then the final map"
    );

    let mcap = std::fs::read(out.join("run.mcap")).unwrap();
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    for message in mcap::MessageStream::new(&mcap).unwrap() {
        *counts
            .entry(message.unwrap().channel.topic.clone())
            .or_default() += 1;
    }
    assert_eq!(counts["/scan"], scans);
    assert_eq!(
        counts["/tf"],
        2 * scans,
        "odometry-or-truth pose and the true pose"
    );
    assert_eq!(counts["/map"], scans.div_ceil(25) + 1);
    assert_eq!(counts["/topology"], scans.div_ceil(25) + 1);
}

/// The dynamic-door check can fail: a door that closes in the shadow of "O" is never seen, the
/// loop stays, and `scans_to_follow_change` is not measured.
#[test]
fn a_change_in_the_shadow_of_an_object_is_not_followed() {
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::read_to_string(repo("worlds/dynamic_door.ron"))
        .unwrap()
        .replace(
            "Box(center: (11.95, 4), size: (3.9, 0.2))",
            "Box(center: (5, 9.85), size: (0.2, 3.3))",
        )
        .replace("Slide(offset: (-4.0, 0)", "Slide(offset: (0, -3.6)");
    std::fs::write(dir.path().join("north_door.ron"), world).unwrap();
    let scenario = std::fs::read_to_string(repo("scenarios/dynamic_door.ron"))
        .unwrap()
        .replace("../worlds/dynamic_door.ron", "north_door.ron");
    let path = dir.path().join("north.ron");
    std::fs::write(&path, scenario).unwrap();
    let run = run_scenario(&Scenario::load(&path).unwrap(), &RunOptions::default()).unwrap();
    let follow = &run.report.checks[0];
    assert_eq!(follow.name(), "scans_to_follow_change(door)");
    assert_eq!((follow.measured, follow.passed), (None, false));
    assert_eq!(run.report.graph.cycles, 1, "the loop around O stays");
}

/// FNV-1a, 64 bits: a fixed, dependency-free hash for the golden below.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The same scenario and seed give the same bytes on every machine: graph.json of a run and the
/// CARMEN log of `thinmap sim` hash to recorded values.
///
/// When this fails after a change that is meant to alter the map or the simulation (a new noise
/// term, a mapping fix), check that the change explains the difference, then update the values
/// to the `got` ones printed. When it fails after a change that should not (a refactor, a
/// dependency bump, another platform), something made the output depend on more than the
/// scenario and seed: HashMap order, an unseeded random stream, a float formatted by locale.
#[test]
fn a_fixed_scenario_and_seed_hash_to_recorded_values() {
    const GRAPH_JSON: u64 = 0xc347_82b5_673b_36f9;
    const SIM_LOG: u64 = 0xc9ef_cef9_431b_8814;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    // A path relative to the repository: the log's header names the scenario as given.
    let scenario = "tests/fixtures/scenarios/occlusion_clean.ron";
    let thinmap_in_repo = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_thinmap"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .output()
            .expect("the thinmap binary runs")
    };
    let run = thinmap_in_repo(&["run", scenario, "--out", out.to_str().unwrap(), "--no-mcap"]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let log = dir.path().join("clean.log");
    let sim = thinmap_in_repo(&["sim", scenario, "--log", log.to_str().unwrap()]);
    assert_eq!(sim.status.code(), Some(0), "{sim:?}");
    let got = (
        fnv1a(&std::fs::read(out.join("graph.json")).unwrap()),
        fnv1a(&std::fs::read(&log).unwrap()),
    );
    assert_eq!(
        got,
        (GRAPH_JSON, SIM_LOG),
        "graph.json and the sim log of {scenario} (seed 11) changed: got (GRAPH_JSON, SIM_LOG) \
         = ({:#x}, {:#x}); see this test's doc for when to update them",
        got.0,
        got.1
    );
}

#[test]
fn a_mode_mapped_beside_the_run_reports_what_a_run_of_its_own_gives() {
    // The large floor's first 700 s with windows dropped beyond 17.2 m (about the least the
    // thinned region allows), so that the tour comes
    // back to some: forgetting, mapped beside a run that keeps states, reports the graph, the
    // batch comparison and the memory that a run forgetting on its own does.
    use thinmap::grid::EvictedCells::{Forget, States};
    let path = repo("scenarios/large_floor.ron");
    let base = Scenario::load(&path).unwrap();
    let run = |own, beside| {
        let mut spec = base.spec.clone();
        spec.duration_s = 700.0;
        spec.mapping.grid.keep_radius_m = 17.2;
        spec.mapping.grid.evicted_cells = own;
        spec.evicted_cells_beside = beside;
        spec.checks.clear();
        let scenario = Scenario::from_spec(spec, &path).unwrap();
        run_scenario(&scenario, &RunOptions::default())
            .unwrap()
            .report
    };
    let together = run(States, vec![Forget]);
    let alone = run(Forget, Vec::new());
    let [beside] = &together.evicted_cells_beside[..] else {
        panic!("one mode beside: {:?}", together.evicted_cells_beside);
    };
    assert_eq!(beside.evicted_cells, Forget);
    assert_eq!(beside.graph, alone.graph);
    assert_eq!(beside.incremental_vs_batch, alone.incremental_vs_batch);
    assert_eq!(beside.memory, alone.memory);
    assert!(alone.evicted_cells_beside.is_empty());
    // Two mappers, not one reported twice: the run's own keeps states, and only the one
    // beside keeps the free radii that forgetting seeds revisits from.
    assert!(together.memory.evicted_bytes_peak > 0 && beside.memory.evicted_bytes_peak == 0);
    assert!(together.memory.topology_bytes < beside.memory.topology_bytes);
}

/// Every metric a check can name, each once. The exhaustive match below stops compiling when a
/// variant is added: a reminder to list it here too (Rust cannot list an enum's variants).
fn every_metric() -> Vec<thinmap::scenario::check::Metric> {
    use thinmap::scenario::check::Metric::{self, *};
    let all = vec![
        BoundaryEdges,
        WeakMeetPoints,
        IndentMeetPoints,
        FrontierEndPoints,
        Junctions,
        EndPoints,
        Cycles,
        CycleRank,
        LoopAround,
        MinClearanceM,
        JunctionPrecision,
        JunctionRecall,
        HausdorffM,
        HausdorffToBatchM,
        CycleRankEqualsBatch,
        CornerPrecision,
        CornerRecall,
        LandmarkDuplicates,
        LandmarkPositionErrorM,
        LandmarkOrientationErrorDeg,
        FeatureNodes,
        FeatureScansPerS,
        PerScanMsP50,
        PerScanMsP99,
        TopologyToGridRatio,
        KeptToGridRatio,
        ArtefactHoles,
        ShiftJunctionsMatched,
        ShiftCountChange,
        ShiftOpenedJunctionsMatched,
        ShiftOpenedCountChange,
        Flicker,
        ScansToFollowChange,
        AteM,
        AteDeg,
    ];
    let _reminder = |m: Metric| match m {
        BoundaryEdges
        | WeakMeetPoints
        | IndentMeetPoints
        | FrontierEndPoints
        | Junctions
        | EndPoints
        | Cycles
        | CycleRank
        | LoopAround
        | MinClearanceM
        | JunctionPrecision
        | JunctionRecall
        | HausdorffM
        | HausdorffToBatchM
        | CycleRankEqualsBatch
        | CornerPrecision
        | CornerRecall
        | LandmarkDuplicates
        | LandmarkPositionErrorM
        | LandmarkOrientationErrorDeg
        | FeatureNodes
        | FeatureScansPerS
        | PerScanMsP50
        | PerScanMsP99
        | TopologyToGridRatio
        | KeptToGridRatio
        | ArtefactHoles
        | ShiftJunctionsMatched
        | ShiftCountChange
        | ShiftOpenedJunctionsMatched
        | ShiftOpenedCountChange
        | Flicker
        | ScansToFollowChange
        | AteM
        | AteDeg => {}
    };
    all
}

#[test]
fn every_metric_a_check_can_name_is_measured_on_a_run_and_judged_by_its_bound() {
    // The clean occlusion run, one check of each metric that its bound cannot fail, then the
    // same measurements against a bound just past each: a check is wired to a measurement, and
    // its bound decides. Only `scans_to_follow_change` is unmeasured here: O never moves.
    use thinmap::scenario::check::{Bound, Check, CheckSpec, GraphKind, Metric};
    let path = clean_scenario();
    let base = Scenario::load(&path).unwrap();
    let mut spec = base.spec.clone();
    // The shift metrics read a second run in a moved world.
    spec.shift_beside = Some([0.5, 0.5]);
    spec.checks = every_metric()
        .into_iter()
        .map(|metric| CheckSpec {
            metric,
            graph: metric.is_graph_metric().then_some(GraphKind::Thinning),
            object: matches!(metric, Metric::LoopAround | Metric::ScansToFollowChange)
                .then(|| "O".to_owned()),
            reference: metric.takes_reference().then_some(GraphKind::GridGvd),
            bound: Bound::AtLeast(-1e9),
        })
        .collect();
    let scenario = Scenario::from_spec(spec.clone(), &path).unwrap();
    let report = run_scenario(&scenario, &RunOptions::default())
        .unwrap()
        .report;
    assert_eq!(report.checks.len(), spec.checks.len());
    for (outcome, check) in report.checks.iter().zip(&spec.checks) {
        if check.metric == Metric::ScansToFollowChange {
            assert!(outcome.measured.is_none() && !outcome.passed, "{outcome:?}");
            continue;
        }
        let measured = outcome
            .measured
            .unwrap_or_else(|| panic!("{} is not measured", outcome.name()));
        assert!(outcome.passed, "{outcome:?}");
        let past = Check::validate(
            0,
            &CheckSpec {
                bound: Bound::AtLeast(measured + 1e-6),
                ..check.clone()
            },
        )
        .unwrap();
        assert!(!past.judge(Some(measured)).passed, "{}", outcome.name());
    }
    let names: Vec<String> = report.checks.iter().map(|c| c.name()).collect();
    assert!(
        names.iter().any(|n| n == "junction_recall(grid_gvd)"),
        "{names:?}"
    );
}

#[test]
fn the_hybrid_maps_checks_fail_where_maximal_noise_breaks_its_corners() {
    // The office's corner checks on the noisy run (maximal LMS200 noise, dropouts, odometry
    // poses): scans lose most corners (recall about 0.3) and landmarks drift (about 5 cm).
    use thinmap::scenario::check::CheckSpec;
    let path = repo("scenarios/noisy.ron");
    let mut spec = Scenario::load(&path).unwrap().spec;
    spec.checks = [
        "(metric: corner_recall, bound: AtLeast(0.85))",
        "(metric: landmark_position_error_m, bound: AtMost(0.03))",
    ]
    .iter()
    .map(|text| ron::from_str::<CheckSpec>(text).unwrap())
    .collect();
    let report = run_scenario(
        &Scenario::from_spec(spec, &path).unwrap(),
        &RunOptions::default(),
    )
    .unwrap()
    .report;
    let failed: Vec<(String, Option<f64>)> = (report.checks.iter())
        .filter(|c| !c.passed)
        .map(|c| (c.name(), c.measured))
        .collect();
    assert_eq!(failed.len(), 2, "{failed:?}");
    assert!(
        failed.iter().all(|(_, m)| m.is_some()),
        "measured, and out of bounds"
    );
}

#[test]
fn the_hybrid_maps_checks_fail_on_maps_that_break_them() {
    // The office's hybrid-map checks on office runs whose settings break each: every corner seen
    // once is its own landmark (duplicates), none is ever confirmed (no feature nodes), and a
    // loose extractor takes bends of noise for corners (precision). The unchanged office passes
    // all three (the suite runs it).
    use thinmap::scenario::check::CheckSpec;
    use thinmap::scenario::ScenarioSpec;
    let path = repo("scenarios/office.ron");
    let base = Scenario::load(&path).unwrap().spec;
    let duplicates = |s: &mut ScenarioSpec| {
        s.landmarks.association_distance_m = 0.001;
        s.landmarks.confirm_observations = 1;
    };
    let unconfirmed = |s: &mut ScenarioSpec| s.landmarks.confirm_observations = 100_000;
    let loose = |s: &mut ScenarioSpec| {
        let f = &mut s.features;
        (f.corner_angle_tolerance_deg, f.corner_gap_m) = (44.0, 1.5);
        (
            f.min_line_points,
            f.min_line_length_m,
            f.slope_tolerance_deg,
        ) = (2, 0.0, 80.0);
    };
    type Change<'a> = &'a dyn Fn(&mut ScenarioSpec);
    let cases: [(&str, Change, &str); 3] = [
        (
            "duplicates",
            &duplicates,
            "(metric: landmark_duplicates, bound: Equal(0))",
        ),
        (
            "feature nodes",
            &unconfirmed,
            "(metric: feature_nodes, bound: AtLeast(4))",
        ),
        (
            "precision",
            &loose,
            "(metric: corner_precision, bound: AtLeast(0.95))",
        ),
    ];
    for (name, change, check) in cases {
        let mut spec = base.clone();
        change(&mut spec);
        spec.checks = vec![ron::from_str::<CheckSpec>(check).unwrap()];
        let report = run_scenario(
            &Scenario::from_spec(spec, &path).unwrap(),
            &RunOptions::default(),
        )
        .unwrap()
        .report;
        let outcome = &report.checks[0];
        assert!(
            !outcome.passed && outcome.measured.is_some(),
            "{name}: {outcome:?}"
        );
    }
}

/// Each hole of the free space that was thinned is one cycle of the batch graph thinned from it
/// (Zhang-Suen and the link rule keep the topology), the stages' effects add up, and the loop
/// around the occluding box is a hole the laser saw, not an artefact of the sensor model.
#[test]
fn the_holes_of_the_thinned_grid_are_the_batch_graphs_cycles() {
    for (scenario, seen) in [
        ("tests/fixtures/scenarios/occlusion_clean.ron", 1),
        ("scenarios/rect_room.ron", 0),
    ] {
        let run = run_scenario(
            &Scenario::load(&repo(scenario)).unwrap(),
            &RunOptions::default(),
        )
        .unwrap();
        let topology = &run.report.topology;
        let holes = topology.holes;
        assert_eq!(holes.total, run.batch.cycle_rank(), "{scenario}");
        assert_eq!(holes.with_occupied, seen, "{scenario}");
        assert_eq!(holes.unknown_only, 0, "{scenario}");
        let names: Vec<_> = topology.stages.iter().map(|s| s.stage).collect();
        assert_eq!(
            names,
            [
                "free_wedge",
                "open_free_space",
                "close_unknown_holes",
                "small_obstacles"
            ]
        );
        assert_eq!(topology.stages.last().unwrap().holes_after, holes);
        let removed: i64 = topology.stages.iter().map(|s| s.loops_removed).sum();
        assert_eq!(
            removed,
            topology.holes_raw.total as i64 - holes.total as i64
        );
    }
}

/// The office without the stages (rays alone, no hole closed) is the paper's pipeline: the
/// hole where the person stood at 0 s is a loop there, one cycle and one junction more than the
/// default graph (scenarios/office.ron), and the report says which stage took it.
#[test]
fn the_office_without_stages_keeps_the_loop_where_the_person_stood() {
    let path = repo("scenarios/office.ron");
    let base = Scenario::load(&path).unwrap();
    let mut spec = base.spec.clone();
    spec.mapping.grid.free_wedge = false;
    spec.mapping.holes = thinmap::mapping::HoleSettings::none();
    let raw = run_scenario(
        &Scenario::from_spec(spec, &path).unwrap(),
        &RunOptions::default(),
    )
    .unwrap()
    .report;
    let staged = run_scenario(&base, &RunOptions::default()).unwrap().report;
    let measured = |report: &thinmap::scenario::Report, name: &str| {
        let check = report.checks.iter().find(|c| c.name() == name).unwrap();
        check.measured
    };
    assert_eq!(measured(&raw, "loop_around(person_d)"), Some(1.0));
    assert_eq!(measured(&staged, "loop_around(person_d)"), Some(0.0));
    assert_eq!(raw.graph.cycles, staged.graph.cycles + 1);
    assert_eq!(raw.graph.junctions, staged.graph.junctions + 1);
    assert!(raw
        .topology
        .stages
        .iter()
        .all(|s| !s.on && s.loops_removed == 0));
    let stage = |name: &str| {
        staged
            .topology
            .stages
            .iter()
            .find(|s| s.stage == name)
            .unwrap()
    };
    assert_eq!(stage("small_obstacles").loops_removed, 1);
    assert!(
        !stage("open_free_space").on,
        "an optional stage, off by default"
    );
}

/// The optional `open_free_space` stage on the office: the incremental graph still equals the
/// batch, the report names the stage on, and `thinmap graph map.yaml --open-free-space 0.3` of
/// the run's grid gives the run's batch graph, which thinning the grid without it does not.
#[test]
fn the_office_with_its_free_space_opened_maps_like_batch_and_thins_again_from_map_yaml() {
    use thinmap::io::graph_json::GraphJson;
    use thinmap::io::map_server::{save_map_server, MapServerMap};
    let path = repo("scenarios/office.ron");
    let mut spec = Scenario::load(&path).unwrap().spec;
    spec.mapping.holes.open_free_space_m = Some(0.3);
    spec.checks.clear();
    let run = run_scenario(
        &Scenario::from_spec(spec, &path).unwrap(),
        &RunOptions::default(),
    )
    .unwrap();
    let report = &run.report;
    assert!(report.incremental_vs_batch.cycle_rank_equal);
    assert_eq!(report.incremental_vs_batch.hausdorff_m, 0.0);
    let opened = (report.topology.stages.iter())
        .find(|s| s.stage == "open_free_space")
        .unwrap();
    assert!(opened.on);

    let dir = tempfile::tempdir().unwrap();
    let yaml = dir.path().join("map.yaml");
    let raster = run.raster.as_ref().unwrap();
    let map = MapServerMap {
        frame: raster.frame,
        cells: raster.states(),
        origin_yaw_rad: 0.0,
    };
    save_map_server(&yaml, &map).unwrap();
    let batch = GraphJson::from_graph(&run.batch).to_json_string();
    let graph_of = |extra: &[&str]| {
        let json = dir.path().join("g.json");
        let mut args = vec![
            "graph",
            yaml.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = thinmap(&args);
        assert!(out.status.success(), "{out:?}");
        std::fs::read_to_string(&json).unwrap()
    };
    assert_eq!(graph_of(&["--open-free-space", "0.3"]), batch);
    assert_ne!(graph_of(&[]), batch, "the stage changes the office's graph");
}

/// A run writes the grid its batch graph is thinned from for map_server (trinary, the origin at
/// the lower-left cell's corner), and thinning that file again gives the batch's skeleton and
/// graph: other tools see the map the graph was made from.
#[test]
fn a_run_writes_its_grid_for_map_server_and_thinning_it_gives_the_batch_graph() {
    use thinmap::io::{graph_json::GraphJson, map_server::load_map_server, pgm};
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let out = path("o");
    let scenario = clean_scenario();
    let run = thinmap(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-mcap",
    ]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let yaml = std::fs::read_to_string(out.join("map.yaml")).unwrap();
    for line in [
        "image: map.pgm",
        "mode: trinary",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.196",
    ] {
        assert!(yaml.lines().any(|l| l == line), "{line:?} in {yaml}");
    }

    let library =
        run_scenario(&Scenario::load(&scenario).unwrap(), &RunOptions::default()).unwrap();
    let raster = library.raster.as_ref().unwrap();
    let map = load_map_server(&out.join("map.yaml")).unwrap();
    assert_eq!(map.frame, raster.frame);
    assert_eq!(map.cells, raster.states());

    let map_yaml = out.join("map.yaml");
    let (json, skeleton) = (path("g.json"), path("s.pgm"));
    let graph = thinmap(&[
        "graph",
        map_yaml.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(graph.status.success(), "{graph:?}");
    assert_eq!(
        std::fs::read_to_string(&json).unwrap(),
        GraphJson::from_graph(&library.batch).to_json_string()
    );
    let thin = thinmap(&[
        "thin",
        map_yaml.to_str().unwrap(),
        skeleton.to_str().unwrap(),
    ]);
    assert!(thin.status.success(), "{thin:?}");
    assert_eq!(
        std::fs::read(&skeleton).unwrap(),
        pgm::encode_bitgrid(&thinmap::thinning::thin(&raster.free))
    );
}

/// The whole-cell law on the office (issue 19): shifted by a whole number of cells, so the
/// grid's cells keep their place and only the window seams move, the graph is the same one
/// moved: the same counts, at least 99 % of junctions within a cell of one moved, all within
/// 0.3 m, both ways.
#[test]
fn a_whole_cell_shift_of_the_office_moves_its_graph_and_nothing_else() {
    let scenario = Scenario::load(&repo("scenarios/office.ron")).unwrap();
    let shift = [3.4, -7.9];
    let base = run_scenario(&scenario, &RunOptions::default()).unwrap();
    let moved = shifted_run(&scenario, shift);
    let (a, b) = (&base.report.graph, &moved.report.graph);
    assert_eq!((a.nodes, a.edges, a.cycles), (b.nodes, b.edges, b.cycles));
    let (from, to) = (
        junctions_moved_back(&base.graph, [0.0, 0.0]),
        junctions_moved_back(&moved.graph, shift),
    );
    assert!(!from.is_empty());
    let cell_m = scenario.mapping.grid.geometry.cell_m();
    for (these, those) in [(&from, &to), (&to, &from)] {
        let nearest = nearest_m(these, those);
        let within_a_cell = nearest.iter().filter(|&&d| d <= cell_m + 1e-9).count();
        assert!(
            within_a_cell as f64 >= 0.99 * these.len() as f64,
            "{within_a_cell} of {} junctions within a cell",
            these.len()
        );
        assert!(nearest.iter().all(|&d| d <= 0.3), "{nearest:?}");
    }
}

/// `shift_beside` maps the scenario again in a moved world and reports in `stability.shift` how
/// the graph moved with it: a whole-cell shift of the T junction moves every junction exactly,
/// in the run's graphs and in the batch graphs beside them with and without `open_free_space`,
/// and the four shift metrics read the report.
#[test]
fn a_shift_beside_reports_how_the_graph_moved_with_the_world() {
    use thinmap::scenario::check::{Bound, CheckSpec, Metric};
    let path = repo("scenarios/t_junction.ron");
    let mut spec = Scenario::load(&path).unwrap().spec;
    spec.shift_beside = Some([1.3, -0.7]);
    spec.checks = [
        Metric::ShiftJunctionsMatched,
        Metric::ShiftCountChange,
        Metric::ShiftOpenedJunctionsMatched,
        Metric::ShiftOpenedCountChange,
    ]
    .map(|metric| CheckSpec {
        metric,
        graph: None,
        object: None,
        reference: None,
        bound: Bound::AtLeast(0.0),
    })
    .to_vec();
    let report = run_scenario(
        &Scenario::from_spec(spec, &path).unwrap(),
        &RunOptions::default(),
    )
    .unwrap()
    .report;
    let shift = report.stability.shift.expect("stability.shift");
    assert_eq!(shift.shift_m, [1.3, -0.7]);
    assert_eq!(shift.junctions, [1, 1]);
    assert_eq!(shift.nodes[0], shift.nodes[1]);
    assert_eq!(shift.junctions_matched, [1.0, 1.0]);
    assert!(shift.farthest_junction_m < 1e-9, "{shift:?}");
    let batch = report.stability.shift_batch.expect("stability.shift_batch");
    for beside in [batch.as_run, batch.open_free_space] {
        assert_eq!(beside.junctions, [1, 1], "{beside:?}");
        assert_eq!(beside.junctions_matched, [1.0, 1.0]);
    }
    assert_eq!(
        (batch.as_run.nodes, batch.as_run.edges),
        (shift.nodes, shift.edges),
        "the T junction's batch graph is its incremental one"
    );
    let measured: Vec<_> = report.checks.iter().map(|c| c.measured).collect();
    assert_eq!(measured, [Some(1.0), Some(0.0), Some(1.0), Some(0.0)]);
}
