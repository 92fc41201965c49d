//! Sweeps: shards that add up to the whole sweep, their merge, resuming after an interruption,
//! spec edits that keep every default, and bad sweep files refused with file, line and field.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use thinmap::scenario::{Scenario, ScenarioSpec};
use thinmap::sweep::{read_results, Plan, Row};

fn thinmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .unwrap()
}

fn sweep(args: &[&str]) -> Output {
    let out = thinmap(args);
    assert!(
        out.status.success(),
        "thinmap {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn rows(dir: &Path) -> BTreeMap<String, Row> {
    read_results(&dir.join("results.jsonl"))
        .unwrap()
        .rows
        .into_iter()
        .map(|r| (r.key.clone(), r))
        .collect()
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/example.ron")
}

#[test]
fn two_shards_hold_the_rows_of_the_whole_sweep_and_merge_into_one_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |name: &str| tmp.path().join(name).to_string_lossy().into_owned();
    let example = example().to_string_lossy().into_owned();
    sweep(&["sweep", &example, "--jobs", "2", "--out", &dir("whole")]);
    sweep(&["sweep", &example, "--shard", "1/2", "--out", &dir("a")]);
    sweep(&[
        "sweep",
        &example,
        "--shard",
        "2/2",
        "--jobs",
        "1",
        "--out",
        &dir("b"),
    ]);

    let whole = rows(&tmp.path().join("whole"));
    let (a, b) = (rows(&tmp.path().join("a")), rows(&tmp.path().join("b")));
    assert_eq!(whole.len(), 2 * 2 * 2, "worlds × values × seeds");
    assert_eq!(a.len() + b.len(), whole.len());
    let mut shards = a.clone();
    shards.extend(b.clone());
    assert_eq!(
        shards.keys().collect::<Vec<_>>(),
        whole.keys().collect::<Vec<_>>()
    );
    for (key, row) in &whole {
        assert!(row.error.is_none(), "{key}: {:?}", row.error);
        assert!(row.metrics.contains_key("claims.pruned.indent_meet_points"));
        let recall = row.metrics["junctions.pruned.recall"];
        assert!(
            (0.0..=1.0).contains(&recall),
            "{key}: generated floors' junctions matched"
        );
        // Every floor here has indents on the tour; pruning only takes branches away.
        let (seen, thinning, pruned) = (
            row.metrics["indents.true_seen"],
            row.metrics["indents.thinning.branches"],
            row.metrics["indents.pruned.branches"],
        );
        assert!(seen >= 1.0, "{key}: no indent seen");
        assert!(
            pruned <= thinning && thinning <= seen,
            "{key}: {pruned} pruned, {thinning} thinning, {seen} seen"
        );
        // Another process, another thread count, another order: the same numbers.
        assert!(row.same_outcome(&shards[key]), "{key} differs between runs");
    }

    let branches: f64 = whole
        .values()
        .map(|row| row.metrics["indents.thinning.branches"])
        .sum();
    assert!(branches >= 1.0, "thinning grows a branch into some indent");

    let report = sweep(&[
        "sweep-report",
        &dir("a"),
        &dir("b"),
        "--out",
        &dir("report"),
        "--objective",
        "claims.pruned.indent_meet_points",
        "--minimize",
    ]);
    let csv = std::fs::read_to_string(tmp.path().join("report/results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + whole.len());
    assert!(lines[0].starts_with("key,world,seed,duration_s,claims.indent_tolerance_m,error,"));
    let keys: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(keys, whole.keys().map(String::as_str).collect::<Vec<_>>());
    let ranking = std::fs::read_to_string(tmp.path().join("report/ranking.csv")).unwrap();
    assert_eq!(ranking.lines().count(), 1 + 2, "a line per value of τ");
    assert!(
        ranking.lines().skip(1).all(|l| l.ends_with(",4,0")),
        "{ranking}"
    );
    for file in ["ranking.png", "ranking.svg"] {
        assert!(tmp.path().join("report").join(file).exists());
    }
    assert!(String::from_utf8_lossy(&report.stdout).contains("8 runs"));

    // The same shard twice merges; a row that disagrees is refused.
    sweep(&[
        "sweep-report",
        &dir("a"),
        &dir("a"),
        &dir("b"),
        "--out",
        &dir("again"),
    ]);
    let text = std::fs::read_to_string(tmp.path().join("a/results.jsonl")).unwrap();
    std::fs::create_dir(tmp.path().join("c")).unwrap();
    std::fs::write(tmp.path().join("c/results.jsonl"), tampered(&text)).unwrap();
    let out = thinmap(&["sweep-report", &dir("a"), &dir("c"), "--out", &dir("bad")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has different results"));
}

/// The first row with one more graph node.
fn tampered(results: &str) -> String {
    let first = results.lines().next().unwrap();
    let mut row: Row = serde_json::from_str(first).unwrap();
    *row.metrics.get_mut("graph.nodes").unwrap() += 1.0;
    serde_json::to_string(&row).unwrap() + "\n"
}

/// One short generated world, three seeds.
const SMALL: &str = r#"(
    worlds: [Generated(seed: 3, floor: (size_m: (14, 12), rooms: 2, furniture: false))],
    seeds: [1, 2, 3],
    duration_s: 4,
)"#;

#[test]
fn resume_runs_only_the_runs_missing_from_an_interrupted_results_file() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("small.ron");
    std::fs::write(&file, SMALL).unwrap();
    let file = file.to_string_lossy().into_owned();
    let full = tmp.path().join("full");
    sweep(&["sweep", &file, "--out", full.to_str().unwrap()]);
    let text = std::fs::read_to_string(full.join("results.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);

    // Killed while writing its second row: one whole line and half of the next.
    let cut = tmp.path().join("cut");
    std::fs::create_dir(&cut).unwrap();
    std::fs::write(cut.join(".thinmap-out"), "").unwrap();
    let half = &lines[1][..lines[1].len() / 2];
    std::fs::write(cut.join("results.jsonl"), format!("{}\n{half}", lines[0])).unwrap();
    let cut_dir = cut.to_str().unwrap();

    let refused = thinmap(&["sweep", &file, "--out", cut_dir]);
    assert_eq!(refused.status.code(), Some(2), "no --resume, no appending");
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));

    let resumed = sweep(&["sweep", &file, "--out", cut_dir, "--resume"]);
    let said = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        said.contains("1 already in") && said.contains("running 2"),
        "{said}"
    );
    let after = std::fs::read_to_string(cut.join("results.jsonl")).unwrap();
    assert!(
        after.starts_with(&format!("{}\n", lines[0])),
        "the finished row is kept as it was"
    );
    let (before, after) = (rows(&full), rows(&cut));
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    for (key, row) in &before {
        assert!(row.same_outcome(&after[key]), "{key}");
    }

    let again = sweep(&["sweep", &file, "--out", cut_dir, "--resume"]);
    assert!(String::from_utf8_lossy(&again.stdout).contains("running 0"));
}

#[test]
fn every_scenario_survives_the_spec_tree_that_parameters_edit() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for path in names {
        let spec = Scenario::load(&path).unwrap().spec;
        let tree = serde_json::to_value(&spec).unwrap();
        let back: ScenarioSpec = serde_json::from_value(tree.clone()).unwrap();
        assert_eq!(
            serde_json::to_value(&back).unwrap(),
            tree,
            "{}",
            path.display()
        );
    }
}

#[test]
fn a_plan_expands_worlds_then_parameter_sets_then_seeds_with_readable_keys() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("s.ron");
    let t_junction = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/t_junction.ron");
    std::fs::write(
        &file,
        format!(
            r#"(
    worlds: [Scenario({t_junction:?})],
    parameters: List([
        {{"mapping.grid.cell_m": 0.1, "laser.noise.enabled": true}},
        {{"pose_source": "odometry"}},
    ]),
    seeds: [5, 6],
    duration_s: 3,
)"#
        ),
    )
    .unwrap();
    let plan = Plan::load(&file).unwrap();
    let keys: Vec<&str> = plan.runs.iter().map(|r| r.key.as_str()).collect();
    let w = t_junction.to_string_lossy();
    assert_eq!(
        keys,
        [
            format!("{w};laser.noise.enabled=true;mapping.grid.cell_m=0.1;seed=5;duration_s=3"),
            format!("{w};laser.noise.enabled=true;mapping.grid.cell_m=0.1;seed=6;duration_s=3"),
            format!("{w};pose_source=\"odometry\";seed=5;duration_s=3"),
            format!("{w};pose_source=\"odometry\";seed=6;duration_s=3"),
        ]
    );
    let scenario = plan.scenario(&plan.runs[2]).unwrap();
    assert_eq!(scenario.config.seed, 5);
    assert!(
        !scenario.spec.laser.noise.enabled,
        "the file's value where no parameter sets it"
    );
    assert_eq!(
        format!("{:?}", scenario.spec.pose_source),
        "Odometry",
        "an enum by its name"
    );
}

/// Runs `thinmap sweep` on a sweep file and returns its stderr, which must be exit code 2.
fn refused(tmp: &Path, text: &str, extra: &[&str]) -> String {
    let file = tmp.join("bad.ron");
    std::fs::write(&file, text).unwrap();
    let out_dir = tmp.join("out");
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ];
    args.extend(extra);
    let out = thinmap(&args);
    assert_eq!(out.status.code(), Some(2), "{text}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn bad_sweep_files_and_shards_are_refused_naming_file_line_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let world = r#"Generated(seed: 3, floor: (size_m: (14, 12), rooms: 2, furniture: false))"#;
    let err = refused(
        tmp.path(),
        &format!("(\n  worlds: [{world}],\n  parameters: Grid([\n    (path: \"mapping.grid.cel_m\", values: [0.1]),\n  ]),\n)"),
        &[],
    );
    assert!(err.contains("bad.ron:4:"), "{err}");
    assert!(
        err.contains("`mapping.grid.cel_m`") && err.contains("no `cel_m` there"),
        "{err}"
    );
    assert!(err.contains("cell_m"), "the fields there are listed: {err}");

    let err = refused(
        tmp.path(),
        &format!("(\n  worlds: [{world}],\n  parameters: Grid([\n    (path: \"claims.indent_tolerance_m\", values: []),\n  ]),\n)"),
        &[],
    );
    assert!(
        err.contains("bad.ron:4:") && err.contains("values of claims.indent_tolerance_m` is empty"),
        "{err}"
    );

    let err = refused(
        tmp.path(),
        &format!("(\n  worlds: [{world}],\n  sedes: [1],\n)"),
        &[],
    );
    assert!(err.contains("bad.ron:3:") && err.contains("sedes"), "{err}");

    let err = refused(tmp.path(), "(\n  worlds: [],\n)", &[]);
    assert!(
        err.contains("bad.ron:2:") && err.contains("`worlds` is empty"),
        "{err}"
    );

    let err = refused(
        tmp.path(),
        &format!("(\n  worlds: [{world}],\n  parameters: Grid([\n    (path: \"claims.indent_tolerance_m\", values: [\"wide\"]),\n  ]),\n)"),
        &[],
    );
    assert!(
        err.contains("bad.ron:4:") && err.contains("\"wide\""),
        "{err}"
    );

    let err = refused(
        tmp.path(),
        &format!("(\n  worlds: [{world}],\n  parameters: Grid([\n    (path: \"mapping.grid.cell_m\", values: [-1]),\n  ]),\n)"),
        &[],
    );
    assert!(
        err.contains("bad.ron:4:") && err.contains("cell_m"),
        "{err}"
    );

    for shard in ["0/2", "3/2", "1/0", "two"] {
        let err = refused(
            tmp.path(),
            &format!("(worlds: [{world}])"),
            &["--shard", shard],
        );
        assert!(
            err.contains("--shard") && err.contains("1 ≤ K ≤ N"),
            "{shard}: {err}"
        );
    }
    assert!(
        !tmp.path().join("out").exists(),
        "nothing was written for bad input"
    );
}
