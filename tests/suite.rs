//! The scenario suite as a test: every `scenarios/*.ron` runs through the library, each check's
//! outcome is compared with what is expected, and the merge laws hold on every run.
//!
//! Timing checks (`per_scan_ms_p50`, `per_scan_ms_p99`) are printed but not asserted: their
//! values depend on the build profile and on what else runs on the machine, so a test would be
//! flaky or meaningless. They are measured by the benches and by `thinmap run` in release.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use thinmap::scenario::{mapping_metric, run_scenario, RunOptions, Scenario};

/// Every scenario: the number of its checks that are asserted (all but timing), and those of
/// them, with the merge laws (`law: …`), the paper's claims (`paper: …`, reported by the run
/// rather than checked) and the modes mapped beside the run (`beside …`, judged by the run's own
/// batch and memory checks), that are known to fail. Every other one must pass, and
/// a known failure that starts passing fails the test too, so this list stays true. A new
/// scenario file runs anyway and fails here until it is listed.
const EXPECTED: &[(&str, usize, &[&str])] = &[
    ("dynamic_door", 4, &[]),
    ("indents", 10, &[]),
    // The full tour, 3033 s of robot time, with evicted cells kept as states (a named stage):
    // about 60 s in release with the two modes mapped beside it, so it runs whole. Beside it,
    // forgetting (the paper's way) splits from the batch from the first revisit (75 cycles
    // against 78, Hausdorff 0.58 m), and the run-length copies keep a fifth of the full grid.
    // Furniture shadows grow boundary edges and their meet points, as in the office.
    (
        "large_floor",
        4,
        &[
            "beside forget: cycle_rank_equals_batch",
            "beside forget: hausdorff_to_batch_m",
            "beside run_length: kept_to_grid_ratio",
            "paper: no_boundary_edges",
            "paper: no_weak_meet_points",
            "paper, pruned: no_boundary_edges",
            "paper, pruned: no_weak_meet_points",
        ],
    ),
    // Maximal noise and odometry poses: branches into noise-made corners.
    ("noisy", 7, BOTH_CLAIMS_FAIL),
    ("occlusion", 10, &[]),
    // The paper claims no boundary edges and no weak meet points: office has 4 and 3 (occlusion
    // branches and noise, see the scenario's comments), the clean office 3 and 3.
    ("office", 21, BOTH_CLAIMS_FAIL),
    ("office_clean", 13, BOTH_CLAIMS_FAIL),
    ("rect_room", 8, &[]),
    ("t_junction", 12, &[]),
];

/// Both of the paper's claims fail, raw and pruned (the pruning stage removes indent branches,
/// not branches into occlusion shadows or noise).
const BOTH_CLAIMS_FAIL: &[&str] = &[
    "paper: no_boundary_edges",
    "paper: no_weak_meet_points",
    "paper, pruned: no_boundary_edges",
    "paper, pruned: no_weak_meet_points",
];

const TIMING_CHECKS: &[&str] = &["per_scan_ms_p50", "per_scan_ms_p99", "feature_scans_per_s"];

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenarios/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    files
}

fn stem(path: &Path) -> String {
    path.file_stem().unwrap().to_string_lossy().into_owned()
}

/// What one scenario showed: the asserted checks and broken laws that failed (by name), and a
/// line to print.
struct Outcome {
    asserted: usize,
    failed: BTreeSet<String>,
    summary: String,
}

fn run_one(path: &Path) -> Outcome {
    let name = stem(path);
    let scenario = Scenario::load(path).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let started = Instant::now();
    let output =
        run_scenario(&scenario, &RunOptions::default()).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let report = &output.report;
    let mut failed = BTreeSet::new();
    let mut asserted = 0;
    let mut timing = Vec::new();
    for check in &report.checks {
        let label = format!(
            "{} on {} = {:?} (bound {})",
            check.name,
            check.graph.unwrap_or("-"),
            check.measured,
            check.bound
        );
        if TIMING_CHECKS.contains(&check.name.as_str()) {
            timing.push(label);
            continue;
        }
        asserted += 1;
        if !check.passed {
            failed.insert(check.name.clone());
            println!("{name}: failed {label}");
        }
    }
    // Merge laws: the incremental graph has the batch thinning's cycles, and no node twice.
    if !report.incremental_vs_batch.cycle_rank_equal {
        failed.insert("law: cycle_rank_equal".into());
    }
    let mut seen_cells = BTreeSet::new();
    let shared_cell = (output.graph.nodes.iter())
        .flat_map(|n| &n.cells)
        .any(|c| !seen_cells.insert(*c));
    if shared_cell {
        failed.insert("law: no cell in two nodes".into());
    }
    let ids: BTreeSet<u32> = output.node_ids.iter().copied().collect();
    if ids.len() != output.node_ids.len() {
        failed.insert("law: stable ids unique".into());
    }
    // The modes mapped beside the run, judged by the run's own batch and memory checks.
    for other in &report.evicted_cells_beside {
        for check in &scenario.checks {
            let Some(measured) =
                mapping_metric(check.metric, &other.incremental_vs_batch, &other.memory)
            else {
                continue;
            };
            if !check.judge(Some(measured)).passed {
                let mode = ron::to_string(&other.evicted_cells).unwrap();
                failed.insert(format!("beside {mode}: {}", check.name()));
            }
        }
    }
    // The paper's claims are reported, not checked: their verdicts are listed here all the same.
    if let Some(paper) = &report.paper_claims {
        for (claim, verdict) in [
            ("no_boundary_edges", paper.no_boundary_edges),
            ("no_weak_meet_points", paper.no_weak_meet_points),
        ] {
            if !verdict.holds {
                failed.insert(format!("paper: {claim}"));
            }
            if !verdict.holds_pruned {
                failed.insert(format!("paper, pruned: {claim}"));
            }
        }
    }
    let summary = format!(
        "{name}: {} scans in {:.2} s, {asserted} checks asserted{}; the paper's claims: {}",
        report.timing.scans,
        started.elapsed().as_secs_f64(),
        if timing.is_empty() {
            String::new()
        } else {
            format!("; timing (not asserted): {}", timing.join(", "))
        },
        (report.paper_claims.as_ref()).map_or_else(|| "not measured".into(), |p| p.summary())
    );
    Outcome {
        asserted,
        failed,
        summary,
    }
}

#[test]
fn every_scenario_meets_its_checks_and_the_merge_laws() {
    let files = scenario_files();
    assert!(!files.is_empty(), "no scenarios found");
    // Two workers pull from one queue (CI has two cores), longest scenario first.
    let queue = Mutex::new(files.clone());
    queue
        .lock()
        .unwrap()
        .sort_by_key(|p| stem(p) == "large_floor");
    let results = Mutex::new(BTreeMap::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let Some(path) = queue.lock().unwrap().pop() else {
                    break;
                };
                let outcome = run_one(&path);
                results.lock().unwrap().insert(stem(&path), outcome);
            });
        }
    });
    let results = results.into_inner().unwrap();
    let mut problems = Vec::new();
    for (name, outcome) in &results {
        println!("{}", outcome.summary);
        let Some(&(_, n, known)) = EXPECTED.iter().find(|(s, _, _)| s == name) else {
            problems.push(format!(
                "{name}: not in EXPECTED; add it with its {} asserted checks",
                outcome.asserted
            ));
            continue;
        };
        if n != outcome.asserted {
            problems.push(format!(
                "{name}: {} asserted checks, EXPECTED says {n}",
                outcome.asserted
            ));
        }
        let known: BTreeSet<String> = known.iter().map(|k| k.to_string()).collect();
        for unexpected in outcome.failed.difference(&known) {
            problems.push(format!("{name}: `{unexpected}` failed"));
        }
        for fixed in known.difference(&outcome.failed) {
            problems.push(format!(
                "{name}: `{fixed}` passes now; remove it from the known failures"
            ));
        }
    }
    for (name, _, _) in EXPECTED {
        if !results.contains_key(*name) {
            problems.push(format!("{name}: listed in EXPECTED but no scenario file"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
