//! `report.json`: what a run measured, deterministic for a scenario and seed except `timing` and
//! `features` (the extractors' scans per second).

use serde::Serialize;

use super::check::CheckOutcome;
use super::graphs::{Claims, GraphMeasures};
use crate::features::FeatureReport;
use crate::grid::EvictedCells;
use crate::localization::LocalizationReport;
use crate::mapping::{
    GraphSummary, GrowthCounts, IncrementalVsBatch, MemoryReport, TopologyReport,
};
use crate::truth::ClaimCounts;

/// The whole report, in the order it is written.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub scenario: String,
    pub seed: u64,
    /// Whether every check passed (true when there are none).
    pub passed: bool,
    pub checks: Vec<CheckOutcome>,
    /// Wall-clock figures: the only part that differs between two runs of one scenario and seed.
    pub timing: Timing,
    pub memory: MemoryReport,
    pub incremental_vs_batch: IncrementalVsBatch,
    /// How often the adaptive zone and margin grew.
    pub growth: GrowthCounts,
    pub graph: GraphSummary,
    /// The holes of the free space thinned (raw and after the stages that clean it).
    pub topology: TopologyReport,
    /// The same frames mapped with each of the scenario's `evicted_cells_beside`, against the
    /// same batch thinning (empty when it lists none).
    pub evicted_cells_beside: Vec<BesideRun>,
    /// Claim counts of the thinning graph, the pruned one and both baselines (null when nothing
    /// was mapped).
    pub claims: Option<Claims>,
    /// The paper's two claims about its graph, judged on those counts (null when nothing was
    /// mapped). Not checks: a claim that fails here is reported, and the run's checks state
    /// what is measured instead.
    pub paper_claims: Option<PaperClaims>,
    /// What each graph measures beside the counts: its smallest clearance, and against the GVG
    /// of the true walls its junction precision and recall and the Hausdorff distance (null
    /// when nothing was mapped).
    pub graph_measures: Option<GraphMeasures>,
    pub stability: StabilityReport,
    /// `corners`, `lines` and `features`: both extractors scored against the truth each scan
    /// sees, and the landmarks. `features` (scans per second) is wall-clock, like `timing`.
    #[serde(flatten)]
    pub features: FeatureReport,
    /// The poses the scans were inserted at: the estimator's record and the error against the
    /// truth (`ate_m`, `ate_deg`).
    pub localization: LocalizationReport,
    pub run: RunFacts,
}

/// The paper's claims that its thinning graph, unlike the GVG, has no boundary edges and no weak
/// meet points, as this run measures them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PaperClaims {
    pub no_boundary_edges: ClaimVerdict,
    pub no_weak_meet_points: ClaimVerdict,
}

/// One claim of "none" on one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ClaimVerdict {
    /// Whether the thinning graph, raw (the paper's method), has none.
    pub holds: bool,
    /// Whether it has none after the optional pruning stage.
    pub holds_pruned: bool,
    pub thinning: usize,
    pub pruned: usize,
    /// The GVG's count, which the paper says is not none (null without a GVG).
    pub gvg: Option<usize>,
}

impl PaperClaims {
    pub fn of(claims: &Claims) -> Self {
        let verdict = |count: fn(&ClaimCounts) -> usize| ClaimVerdict {
            holds: count(&claims.thinning) == 0,
            holds_pruned: count(&claims.pruned) == 0,
            thinning: count(&claims.thinning),
            pruned: count(&claims.pruned),
            gvg: claims.gvg.as_ref().map(count),
        };
        Self {
            no_boundary_edges: verdict(|c| c.boundary_edges),
            no_weak_meet_points: verdict(|c| c.weak_meet_points),
        }
    }

    /// The claims in a line: `no boundary edges: FAILS raw (4), FAILS pruned (4); GVG 25; ...`.
    pub fn summary(&self) -> String {
        let one = |name: &str, v: &ClaimVerdict| {
            let word = |holds: bool| if holds { "holds" } else { "FAILS" };
            let gvg = v.gvg.map_or_else(String::new, |g| format!("; GVG {g}"));
            format!(
                "{name}: {} raw ({}), {} pruned ({}){gvg}",
                word(v.holds),
                v.thinning,
                word(v.holds_pruned),
                v.pruned
            )
        };
        format!(
            "{}; {}",
            one("no boundary edges", &self.no_boundary_edges),
            one("no weak meet points", &self.no_weak_meet_points)
        )
    }
}

/// The run's frames mapped again beside it, evicted windows keeping their cells another way.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BesideRun {
    pub evicted_cells: EvictedCells,
    pub memory: MemoryReport,
    pub incremental_vs_batch: IncrementalVsBatch,
    pub graph: GraphSummary,
}

/// Topological stability: node appearances and disappearances in space already known, between
/// snapshots of the global graph taken every `snapshot_every_scans` scans; and, with the
/// scenario's `shift_beside`, how the graph moved with a shifted world.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StabilityReport {
    pub snapshot_every_scans: usize,
    pub snapshots: usize,
    /// Of the thinning graph, raw.
    pub appearances: usize,
    pub disappearances: usize,
    /// Of each snapshot after the pruning stage.
    pub pruned_appearances: usize,
    pub pruned_disappearances: usize,
    pub shift: Option<ShiftStability>,
    /// The same comparison on the batch graphs of the two runs' final grids, to weigh a
    /// free-space stage that the run has off.
    pub shift_batch: Option<BatchShift>,
}

/// `stability.shift_batch`: the two final grids thinned once each, with the run's own
/// free-space stages (`as_run`, the peer: the run's `shift` as far as incremental equals batch)
/// and with `open_free_space` on as well (at the run's width, or 0.3 m where it is off).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BatchShift {
    pub as_run: ShiftStability,
    pub open_free_space: ShiftStability,
}

/// The run's graph against the same scenario's with the world moved by `shift_m`, moved back:
/// each pair is (this run, the shifted one).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShiftStability {
    pub shift_m: [f64; 2],
    pub nodes: [usize; 2],
    pub edges: [usize; 2],
    pub junctions: [usize; 2],
    pub cycles: [usize; 2],
    /// Junctions matched one to one within `tolerance_m`, over each run's junctions.
    pub junctions_matched: [f64; 2],
    pub tolerance_m: f64,
    /// The largest distance from a junction of either run to the nearest of the other's, m.
    pub farthest_junction_m: f64,
}

impl ShiftStability {
    /// The larger relative change of the node and the edge counts (0 when both are equal).
    pub fn count_change(&self) -> f64 {
        let change = |[a, b]: [usize; 2]| a.abs_diff(b) as f64 / a.max(1) as f64;
        change(self.nodes).max(change(self.edges))
    }

    /// The smaller of the two matched shares.
    pub fn junctions_matched_both_ways(&self) -> f64 {
        self.junctions_matched[0].min(self.junctions_matched[1])
    }
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Timing {
    /// Scans mapped.
    pub scans: usize,
    /// Median insert + thin + graph + merge time of one scan, milliseconds.
    pub per_scan_ms_p50: f64,
    /// 99th percentile of the same, milliseconds.
    pub per_scan_ms_p99: f64,
    /// The median over the first and over the last tenth of the scans, milliseconds: whether the
    /// per-scan cost stays flat as the map grows.
    pub per_scan_ms_p50_first_tenth: f64,
    pub per_scan_ms_p50_last_tenth: f64,
    /// Robot time simulated, seconds.
    pub sim_time_s: f64,
    /// Wall time of simulation and mapping together, seconds.
    pub wall_time_s: f64,
    /// The process's peak resident memory so far, MiB (Linux's VmHWM; null elsewhere).
    pub peak_rss_mib: Option<f64>,
}

/// The medians of the first and the last tenth of `scan_ms` (at least one scan each; 0 for none).
pub fn tenths_p50(scan_ms: &[f64]) -> (f64, f64) {
    let tenth = scan_ms.len().div_ceil(10);
    let median = |part: &[f64]| {
        let mut v = part.to_vec();
        v.sort_unstable_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    };
    (
        median(&scan_ms[..tenth]),
        median(&scan_ms[scan_ms.len() - tenth..]),
    )
}

/// The process's peak resident set size (VmHWM in /proc/self/status), MiB.
pub fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// What happened in the run, apart from the map.
#[derive(Clone, Debug, Serialize)]
pub struct RunFacts {
    /// The pose scans were mapped by: "truth" or "odometry".
    pub pose_source: &'static str,
    /// The world's offset from its file (`--shift`), metres.
    pub shift_m: [f64; 2],
    pub collisions: u64,
    pub distance_m: f64,
}

#[cfg(test)]
mod tests {
    use super::{tenths_p50, PaperClaims};
    use crate::scenario::graphs::Claims;
    use crate::truth::ClaimCounts;

    #[test]
    fn a_claim_of_none_fails_on_one_and_names_the_graph_it_fails_on() {
        let counts = |boundary_edges, weak_meet_points| ClaimCounts {
            boundary_edges,
            weak_meet_points,
            ..ClaimCounts::default()
        };
        let claims = Claims {
            thinning: counts(1, 0),
            pruned: counts(0, 0),
            gvg: None,
            grid_gvd: counts(9, 9),
        };
        let paper = PaperClaims::of(&claims);
        let edges = paper.no_boundary_edges;
        assert!(!edges.holds && edges.holds_pruned && edges.thinning == 1 && edges.gvg.is_none());
        assert!(paper.no_weak_meet_points.holds && paper.no_weak_meet_points.holds_pruned);
        assert_eq!(
            paper.summary(),
            "no boundary edges: FAILS raw (1), holds pruned (0); \
             no weak meet points: holds raw (0), holds pruned (0)"
        );
    }

    #[test]
    fn tenths_take_the_median_of_each_end() {
        let ms: Vec<f64> = (0..100).map(f64::from).collect();
        assert_eq!(tenths_p50(&ms), (5.0, 95.0));
        assert_eq!(tenths_p50(&[2.0]), (2.0, 2.0));
        assert_eq!(tenths_p50(&[]), (0.0, 0.0));
    }
}
