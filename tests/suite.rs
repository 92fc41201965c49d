//! The scenario suite as tests: one `#[test]` per `scenarios/*.ron` (so a failing scenario is
//! named and hides no other), each running the scenario through the library and comparing every
//! check's outcome, the merge laws and the paper's claims with what is expected.
//!
//! Timing checks (`per_scan_ms_p50`, `per_scan_ms_p99`, `feature_scans_per_s`) are printed but
//! not asserted: their values depend on the build profile and on what else runs on the machine,
//! so a test would be flaky or meaningless. They are measured by the benches and by
//! `thinmap run` in release.

use std::path::{Path, PathBuf};
use std::time::Instant;

use thinmap::grid::EvictedCells;
use thinmap::scenario::check::Metric;
use thinmap::scenario::{mapping_metric, run_scenario, GraphKind, RunOptions, Scenario};

/// What a run can show that fails, as a type: a misspelt known failure does not compile.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Failure {
    /// A check of the scenario file: its metric, on its graph (none for run metrics).
    Check(Metric, Option<GraphKind>),
    /// A merge law of the incremental graph.
    Law(Law),
    /// One of the paper's claims (reported by the run, not checked), on the raw thinning graph
    /// or after the pruning stage.
    Paper(Claim, Stage),
    /// A batch or memory check of the scenario, judged on a mode mapped beside the run.
    Beside(EvictedCells, Metric),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Law {
    /// The incremental graph has the batch thinning's cycle rank.
    CycleRankEqual,
    NoCellInTwoNodes,
    StableIdsUnique,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Claim {
    NoBoundaryEdges,
    NoWeakMeetPoints,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    Raw,
    Pruned,
}

use Claim::{NoBoundaryEdges, NoWeakMeetPoints};
use Failure::{Beside, Paper};
use Stage::{Pruned, Raw};

/// Both of the paper's claims fail, raw and pruned (the pruning stage removes indent branches,
/// not branches into occlusion shadows or noise).
const BOTH_CLAIMS_FAIL: &[Failure] = &[
    Paper(NoBoundaryEdges, Raw),
    Paper(NoWeakMeetPoints, Raw),
    Paper(NoBoundaryEdges, Pruned),
    Paper(NoWeakMeetPoints, Pruned),
];

const TIMING_METRICS: &[Metric] = &[
    Metric::PerScanMsP50,
    Metric::PerScanMsP99,
    Metric::FeatureScansPerS,
];

/// One test per scenario: `name: asserted checks (all but timing), known failures;`. Every other
/// check, law and claim must pass, and a known failure that starts passing fails the test too,
/// so the lists stay true. `every_scenario_file_has_its_test` fails on a scenario file not
/// listed here.
macro_rules! scenarios {
    ($($(#[doc = $doc:literal])* $name:ident: $asserted:expr, $known:expr;)*) => {
        mod scenarios {
            use super::*;
            $(
                $(#[doc = $doc])*
                #[test]
                fn $name() {
                    meets_its_checks(stringify!($name), $asserted, $known);
                }
            )*
        }

        const LISTED: &[&str] = &[$(stringify!($name)),*];
    };
}

scenarios! {
    dynamic_door: 4, &[];
    indents: 10, &[];
    /// The full tour, 3033 s of robot time, with evicted cells kept as states (a named stage):
    /// about 60 s in release with the two modes mapped beside it, so it runs whole. Beside it,
    /// forgetting (the paper's way) splits from the batch from the first revisit (75 cycles
    /// against 78, Hausdorff 0.58 m), and the run-length copies keep a fifth of the full grid.
    /// Furniture shadows grow boundary edges and their meet points, as in the office.
    large_floor: 8, &[
        // Not stable under a sub-cell shift yet (issue 19).
        Failure::Check(Metric::ShiftJunctionsMatched, None),
        Failure::Check(Metric::ShiftCountChange, None),
        // Nor with the optional open_free_space stage: closer (0.966 matched), short of 0.98.
        Failure::Check(Metric::ShiftOpenedJunctionsMatched, None),
        Beside(EvictedCells::Forget, Metric::CycleRankEqualsBatch),
        Beside(EvictedCells::Forget, Metric::HausdorffToBatchM),
        Beside(EvictedCells::RunLength, Metric::KeptToGridRatio),
        Paper(NoBoundaryEdges, Raw),
        Paper(NoWeakMeetPoints, Raw),
        Paper(NoBoundaryEdges, Pruned),
        Paper(NoWeakMeetPoints, Pruned),
    ];
    /// Maximal noise and odometry poses: branches into noise-made corners.
    noisy: 7, BOTH_CLAIMS_FAIL;
    occlusion: 11, &[];
    /// The paper claims no boundary edges and no weak meet points: office has 4 and 3
    /// (occlusion branches and noise, see the scenario's comments), the clean office 3 and 3.
    office: 22, BOTH_CLAIMS_FAIL;
    office_clean: 13, BOTH_CLAIMS_FAIL;
    rect_room: 8, &[];
    t_junction: 12, &[];
}

fn scenario_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

fn scenario_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(scenario_dir())
        .expect("scenarios/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn every_scenario_file_has_its_test() {
    let names = scenario_names();
    assert!(!names.is_empty(), "no scenarios found");
    let mut problems = Vec::new();
    for name in &names {
        if !LISTED.contains(&name.as_str()) {
            problems.push(format!(
                "scenarios/{name}.ron has no test: add `{name}: <asserted checks>, &[];` to \
                 `scenarios!` in tests/suite.rs"
            ));
        }
    }
    for name in LISTED {
        if !names.iter().any(|n| n == name) {
            problems.push(format!(
                "`{name}` is listed in tests/suite.rs but scenarios/{name}.ron does not exist"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// What one run of a scenario showed: how many checks were asserted, and what failed.
struct Outcome {
    asserted: usize,
    failed: Vec<Failure>,
}

fn run_one(name: &str) -> Outcome {
    let path = scenario_dir().join(format!("{name}.ron"));
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let started = Instant::now();
    let output =
        run_scenario(&scenario, &RunOptions::default()).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let report = &output.report;
    let mut failed = Vec::new();
    let mut fail = |failure: Failure| {
        if !failed.contains(&failure) {
            failed.push(failure);
        }
    };
    let mut asserted = 0;
    let mut timing = Vec::new();
    for check in &report.checks {
        let label = format!(
            "{} on {} = {:?} (bound {})",
            check.name(),
            check.graph.map_or("-", GraphKind::name),
            check.measured,
            check.bound
        );
        if TIMING_METRICS.contains(&check.metric) {
            timing.push(label);
            continue;
        }
        asserted += 1;
        if !check.passed {
            fail(Failure::Check(check.metric, check.graph));
            println!("{name}: failed {label}");
        }
    }
    // Merge laws: the incremental graph has the batch thinning's cycles, and no node twice.
    if !report.incremental_vs_batch.cycle_rank_equal {
        fail(Failure::Law(Law::CycleRankEqual));
    }
    let mut seen_cells = std::collections::BTreeSet::new();
    let shared_cell = (output.graph.nodes.iter())
        .flat_map(|n| &n.cells)
        .any(|c| !seen_cells.insert(*c));
    if shared_cell {
        fail(Failure::Law(Law::NoCellInTwoNodes));
    }
    let ids: std::collections::BTreeSet<u32> = output.node_ids.iter().copied().collect();
    if ids.len() != output.node_ids.len() {
        fail(Failure::Law(Law::StableIdsUnique));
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
                fail(Beside(other.evicted_cells, check.metric));
            }
        }
    }
    // The paper's claims are reported, not checked: their verdicts are listed here all the same.
    if let Some(paper) = &report.paper_claims {
        for (claim, verdict) in [
            (NoBoundaryEdges, paper.no_boundary_edges),
            (NoWeakMeetPoints, paper.no_weak_meet_points),
        ] {
            if !verdict.holds {
                fail(Paper(claim, Raw));
            }
            if !verdict.holds_pruned {
                fail(Paper(claim, Pruned));
            }
        }
    }
    println!(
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
    Outcome { asserted, failed }
}

fn meets_its_checks(name: &str, asserted: usize, known: &[Failure]) {
    let outcome = run_one(name);
    let mut problems = Vec::new();
    if asserted != outcome.asserted {
        problems.push(format!(
            "{name}: {} asserted checks, tests/suite.rs says {asserted}",
            outcome.asserted
        ));
    }
    for unexpected in outcome.failed.iter().filter(|f| !known.contains(f)) {
        problems.push(format!("{name}: {unexpected:?} failed"));
    }
    for fixed in known.iter().filter(|k| !outcome.failed.contains(k)) {
        problems.push(format!(
            "{name}: {fixed:?} passes now; remove it from the known failures"
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
