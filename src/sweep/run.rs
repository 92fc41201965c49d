//! Running a selection of a plan's runs on a thread pool, one results row per run.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{Plan, PlannedRun, SweepError};
use crate::gen::Indent;
use crate::grid::LocalRaster;
use crate::scenario::{run_scenario, Report, RunOptions, RunOutput};
use crate::truth::{greedy_match, junctions};

/// A graph junction within this of a true junction is that junction (m): a quarter of the
/// generator's narrowest corridor (1.5 m) would miss the door junctions, which the skeleton puts
/// where the door's branch meets the centre line, up to about half a door away.
const JUNCTION_TOLERANCE_M: f64 = 0.5;

/// One line of `results.jsonl`. Everything but `timing` is the same whenever the run is run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    pub key: String,
    /// The run's position in its sweep.
    pub index: usize,
    pub world: String,
    pub parameters: BTreeMap<String, Value>,
    pub seed: u64,
    pub duration_s: f64,
    /// The report's numbers by dotted path (`claims.pruned.indent_meet_points`,
    /// `graph.junctions`, `corners.landmarks.confirmed`…; booleans as 0 and 1), with
    /// `checks.passed`, `checks.total`, `run.scans` and `run.sim_time_s`, and for generated floors
    /// `junctions.*` (graph junctions matched to the floor's); wall-clock figures are in `timing`.
    pub metrics: BTreeMap<String, f64>,
    /// Why the run did not finish (no metrics then).
    pub error: Option<String>,
    pub timing: RowTiming,
}

/// A run's wall-clock figures: the part of a row that differs between two runs of it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RowTiming {
    pub wall_time_s: f64,
    pub per_scan_ms_p50: f64,
    pub per_scan_ms_p99: f64,
    /// The sweep process's peak RSS when the run ended, MiB: shared by all jobs.
    pub peak_rss_mib: Option<f64>,
    /// Feature extraction speed.
    pub feature_scans_per_s: Option<f64>,
}

impl Row {
    /// Whether two rows of one run agree on everything a run determines (timing aside).
    pub fn same_outcome(&self, other: &Row) -> bool {
        Row {
            timing: RowTiming::default(),
            ..self.clone()
        } == Row {
            timing: RowTiming::default(),
            ..other.clone()
        }
    }
}

/// Report sections that are not metrics: names, the seed (a row field), wall-clock figures and
/// the check list (counted instead).
const NOT_METRICS: [&str; 5] = ["scenario", "seed", "timing", "checks", "features"];

/// Runs `plan.runs[i]` for each `i` in `selection` on `jobs` threads, handing each row to
/// `on_row` as its run ends (from the worker thread). Stops at the first error `on_row` returns.
pub fn run_parallel<E>(
    plan: &Plan,
    selection: &[usize],
    jobs: usize,
    on_row: impl Fn(Row) -> Result<(), E> + Sync,
) -> Result<(), E>
where
    E: Send + From<SweepError>,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|source| SweepError::Threads { jobs, source })?;
    pool.install(|| {
        selection
            .par_iter()
            .with_max_len(1)
            .try_for_each(|&i| on_row(run_one(plan, &plan.runs[i])))
    })
}

/// One run, never failing: a scenario error becomes the row's `error`.
fn run_one(plan: &Plan, run: &PlannedRun) -> Row {
    let mut row = Row {
        key: run.key.clone(),
        index: run.index,
        world: plan.worlds[run.world].label.clone(),
        parameters: run.parameters.clone(),
        seed: run.seed,
        duration_s: run.duration_s,
        metrics: BTreeMap::new(),
        error: None,
        timing: RowTiming::default(),
    };
    let output = plan
        .scenario(run)
        .and_then(|scenario| run_scenario(&scenario, &RunOptions::default()));
    match output {
        Ok(output) => {
            row.metrics = metrics(&output.report);
            let world = &plan.worlds[run.world];
            true_junctions(&output, &world.junctions_m, &mut row.metrics);
            true_indents(&output, &world.indents, &mut row.metrics);
            let t = &output.report.timing;
            row.timing = RowTiming {
                wall_time_s: t.wall_time_s,
                per_scan_ms_p50: t.per_scan_ms_p50,
                per_scan_ms_p99: t.per_scan_ms_p99,
                peak_rss_mib: t.peak_rss_mib,
                feature_scans_per_s: output.report.features.features.scans_per_s,
            };
        }
        Err(e) => row.error = Some(error_chain(&e)),
    }
    row
}

/// For generated floors: `junctions.true_seen`, the corridor junctions on mapped free cells, and
/// for the thinning and pruned graphs `junctions.<graph>.matched` (one-to-one within
/// [`JUNCTION_TOLERANCE_M`]) and `junctions.<graph>.recall` (matched / seen; 1 when none is seen).
fn true_junctions(output: &RunOutput, truth_m: &[[f64; 2]], out: &mut BTreeMap<String, f64>) {
    let (Some(graphs), Some(raster)) = (&output.graphs, &output.raster) else {
        return;
    };
    if truth_m.is_empty() {
        return;
    }
    let seen: Vec<[f64; 2]> = truth_m
        .iter()
        .copied()
        .filter(|&p| mapped_free(raster, p))
        .collect();
    out.insert("junctions.true_seen".into(), seen.len() as f64);
    for (name, graph) in [("thinning", &graphs.thinning), ("pruned", &graphs.pruned)] {
        let ours: Vec<[f64; 2]> = junctions(graph)
            .iter()
            .map(|n| graph.nodes[n.0 as usize].position_m)
            .collect();
        let Ok(pairs) = greedy_match(&ours, &seen, JUNCTION_TOLERANCE_M) else {
            continue;
        };
        let recall = if seen.is_empty() {
            1.0
        } else {
            pairs.len() as f64 / seen.len() as f64
        };
        out.insert(format!("junctions.{name}.matched"), pairs.len() as f64);
        out.insert(format!("junctions.{name}.recall"), recall);
    }
}

/// For generated floors: `indents.true_seen`, the indents whose recess is mapped free (its
/// middle on a free cell), and for the thinning and pruned graphs `indents.<graph>.branches`, how
/// many of those hold an end point of the graph: a branch grown into the recess. The floor's
/// truth decides what an indent is, so this counts indent branches without the indent tolerance
/// τ that `claims.*.indent_meet_points` counts with (and that a sweep may be tuning).
fn true_indents(output: &RunOutput, indents: &[Indent], out: &mut BTreeMap<String, f64>) {
    let (Some(graphs), Some(raster)) = (&output.graphs, &output.raster) else {
        return;
    };
    if indents.is_empty() {
        return;
    }
    let seen: Vec<&Indent> = indents
        .iter()
        .filter(|indent| {
            let [x, y] = indent.mouth_center_m;
            let [ux, uy] = indent.into_wall;
            mapped_free(
                raster,
                [x + ux * indent.depth_m / 2.0, y + uy * indent.depth_m / 2.0],
            )
        })
        .collect();
    out.insert("indents.true_seen".into(), seen.len() as f64);
    for (name, graph) in [("thinning", &graphs.thinning), ("pruned", &graphs.pruned)] {
        let ends: Vec<[f64; 2]> = graph
            .degrees()
            .into_iter()
            .zip(&graph.nodes)
            .filter(|&(d, _)| d == 1)
            .map(|(_, n)| n.position_m)
            .collect();
        let branches = seen
            .iter()
            .filter(|indent| ends.iter().any(|&p| in_recess(indent, p)))
            .count();
        out.insert(format!("indents.{name}.branches"), branches as f64);
    }
}

/// Whether `p` (world metres) lies on a free cell of the run's final grid.
fn mapped_free(raster: &LocalRaster, p: [f64; 2]) -> bool {
    raster
        .frame
        .cell_of_world(p)
        .is_some_and(|(col, row)| raster.free.get(col, row))
}

/// How far before an indent's mouth, on the corridor side, an end point still counts as the end of
/// a branch into it (metres): a branch into a shallow recess can stop short of the wall's face.
const INDENT_MOUTH_REACH_M: f64 = 0.3;

/// Whether `p` lies in the recess of `indent` or just before its mouth, within a cell of its side
/// walls.
fn in_recess(indent: &Indent, p: [f64; 2]) -> bool {
    let (d, [ux, uy]) = (
        [
            p[0] - indent.mouth_center_m[0],
            p[1] - indent.mouth_center_m[1],
        ],
        indent.into_wall,
    );
    let along = d[0] * ux + d[1] * uy;
    let across = d[0] * uy - d[1] * ux;
    (-INDENT_MOUTH_REACH_M..=indent.depth_m + 0.1).contains(&along)
        && across.abs() <= indent.width_m / 2.0 + 0.1
}

/// `error: cause: cause`, as the CLI prints errors.
fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(e) = source {
        text.push_str(": ");
        text.push_str(&e.to_string());
        source = e.source();
    }
    text
}

fn metrics(report: &Report) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    if let Ok(Value::Object(fields)) = serde_json::to_value(report) {
        for (name, value) in &fields {
            if !NOT_METRICS.contains(&name.as_str()) {
                flatten(name, value, &mut out);
            }
        }
    }
    // The deterministic part of `timing`: how much was simulated and mapped.
    out.insert("run.scans".into(), report.timing.scans as f64);
    out.insert("run.sim_time_s".into(), report.timing.sim_time_s);
    let passed = report.checks.iter().filter(|c| c.passed).count();
    out.insert("checks.passed".into(), passed as f64);
    out.insert("checks.total".into(), report.checks.len() as f64);
    out
}

/// Numbers and booleans under `value` by dotted path; lists, strings and nulls are skipped.
fn flatten(path: &str, value: &Value, out: &mut BTreeMap<String, f64>) {
    match value {
        Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                out.insert(path.to_owned(), x);
            }
        }
        Value::Bool(b) => {
            out.insert(path.to_owned(), f64::from(u8::from(*b)));
        }
        Value::Object(fields) => {
            for (name, v) in fields {
                flatten(&format!("{path}.{name}"), v, out);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_end_counts_in_the_recess_or_just_before_its_mouth_and_nowhere_else() {
        // A recess 0.5 m deep and 1 m wide, opening down (into −y) from a wall face at y = 2.
        let indent = Indent {
            corridor: 0,
            mouth_center_m: [3.0, 2.0],
            depth_m: 0.5,
            width_m: 1.0,
            into_wall: [0.0, 1.0],
        };
        for (p, inside) in [
            ([3.0, 2.3], true),
            ([3.45, 2.55], true),
            ([3.0, 1.75], true),
            ([3.0, 1.6], false),
            ([3.0, 2.7], false),
            ([3.7, 2.2], false),
            ([2.3, 2.2], false),
        ] {
            assert_eq!(in_recess(&indent, p), inside, "{p:?}");
        }
    }
}
