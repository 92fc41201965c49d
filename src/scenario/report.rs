//! `report.json`: what a run measured, deterministic for a scenario and seed except `timing` and
//! `features` (the extractors' scans per second).

use serde::Serialize;

use super::check::CheckOutcome;
use super::graphs::Claims;
use crate::features::FeatureReport;
use crate::grid::EvictedCells;
use crate::mapping::{GraphSummary, IncrementalVsBatch, MemoryReport};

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
    pub graph: GraphSummary,
    /// The same frames mapped with each of the scenario's `evicted_cells_beside`, against the
    /// same batch thinning (empty when it lists none).
    pub evicted_cells_beside: Vec<BesideRun>,
    /// Claim counts of the thinning graph, the pruned one and both baselines (null when nothing
    /// was mapped).
    pub claims: Option<Claims>,
    pub stability: StabilityReport,
    /// `corners`, `lines` and `features`: both extractors scored against the truth each scan
    /// sees, and the landmarks. `features` (scans per second) is wall-clock, like `timing`.
    #[serde(flatten)]
    pub features: FeatureReport,
    pub run: RunFacts,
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
/// snapshots of the global graph taken every `snapshot_every_scans` scans.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StabilityReport {
    pub snapshot_every_scans: usize,
    pub snapshots: usize,
    pub appearances: usize,
    pub disappearances: usize,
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
    use super::tenths_p50;

    #[test]
    fn tenths_take_the_median_of_each_end() {
        let ms: Vec<f64> = (0..100).map(f64::from).collect();
        assert_eq!(tenths_p50(&ms), (5.0, 95.0));
        assert_eq!(tenths_p50(&[2.0]), (2.0, 2.0));
        assert_eq!(tenths_p50(&[]), (0.0, 0.0));
    }
}
