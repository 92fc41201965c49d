//! Shards' `results.jsonl` merged into one table, and parameter sets ranked by an objective.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::{Row, SweepError};
use crate::render::{MarkerShape, Plot, SeriesStyle};

/// The rows of one `results.jsonl`.
pub struct ResultsFile {
    pub path: PathBuf,
    pub rows: Vec<Row>,
    /// Whether the last line was cut short (a sweep killed while writing it); it is left out.
    pub truncated_tail: bool,
}

/// Reads `results.jsonl`. A last line without its newline is a row being written when the sweep
/// stopped: it is skipped, not an error; any other bad line is.
pub fn read_results(path: &Path) -> Result<ResultsFile, SweepError> {
    let text = std::fs::read_to_string(path).map_err(|source| SweepError::Io {
        path: path.to_owned(),
        source,
    })?;
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let mut rows = Vec::new();
    for (i, line) in text[..complete].lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let row: Row = serde_json::from_str(line).map_err(|e| SweepError::Row {
            path: path.to_owned(),
            line: i + 1,
            message: e.to_string(),
        })?;
        rows.push(row);
    }
    Ok(ResultsFile {
        path: path.to_owned(),
        rows,
        truncated_tail: complete < text.len(),
    })
}

/// All rows of `files`, one per key, sorted by key. The same key twice is fine when both rows
/// agree timing aside (a shard run twice); otherwise it is an error.
pub fn merge(files: &[ResultsFile]) -> Result<Vec<Row>, SweepError> {
    let mut by_key: BTreeMap<&str, (&Row, &Path)> = BTreeMap::new();
    for file in files {
        for row in &file.rows {
            match by_key.get(row.key.as_str()) {
                Some((seen, first)) if !seen.same_outcome(row) => {
                    return Err(SweepError::Conflict {
                        key: row.key.clone(),
                        first: first.to_path_buf(),
                        second: file.path.clone(),
                    });
                }
                Some(_) => {}
                None => {
                    by_key.insert(&row.key, (row, &file.path));
                }
            }
        }
    }
    Ok(by_key.into_values().map(|(r, _)| r.clone()).collect())
}

/// A CSV field, quoted when it has to be.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

fn value_text(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `results.csv`: a row per run in the order given (sorted by key from [`merge`]); a column per
/// parameter, metric and timing figure that any row has, empty where a row has none.
pub fn results_csv(rows: &[Row]) -> String {
    let parameters: BTreeSet<&str> = rows
        .iter()
        .flat_map(|r| r.parameters.keys().map(String::as_str))
        .collect();
    let metrics: BTreeSet<&str> = rows
        .iter()
        .flat_map(|r| r.metrics.keys().map(String::as_str))
        .collect();
    let mut header = vec!["key", "world", "seed", "duration_s"];
    header.extend(&parameters);
    header.push("error");
    header.extend(&metrics);
    header.extend([
        "timing.wall_time_s",
        "timing.per_scan_ms_p50",
        "timing.per_scan_ms_p99",
        "timing.peak_rss_mib",
        "timing.feature_scans_per_s",
    ]);
    let mut out: String = header
        .iter()
        .map(|h| field(h))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    let option = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
    for r in rows {
        let mut cells = vec![
            field(&r.key),
            field(&r.world),
            r.seed.to_string(),
            r.duration_s.to_string(),
        ];
        cells.extend(parameters.iter().map(|p| {
            r.parameters
                .get(*p)
                .map_or_else(String::new, |v| field(&value_text(v)))
        }));
        cells.push(field(r.error.as_deref().unwrap_or("")));
        cells.extend(metrics.iter().map(|m| option(r.metrics.get(*m).copied())));
        let t = &r.timing;
        cells.extend([
            t.wall_time_s.to_string(),
            t.per_scan_ms_p50.to_string(),
            t.per_scan_ms_p99.to_string(),
            option(t.peak_rss_mib),
            option(t.feature_scans_per_s),
        ]);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Whether the objective is better small or large.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Minimize,
    Maximize,
}

/// A parameter set's objective over every world and seed it ran in.
#[derive(Clone, Debug, PartialEq)]
pub struct Ranked {
    /// 1 is best.
    pub rank: usize,
    pub parameters: BTreeMap<String, Value>,
    /// Mean, minimum and maximum over the runs that have the metric.
    pub mean: f64,
    pub min: f64,
    pub max: f64,
    /// Runs with the metric, and runs without it (failed, or nothing mapped).
    pub runs: usize,
    pub missing: usize,
}

/// The runs of one parameter set.
struct Group<'a> {
    parameters: &'a BTreeMap<String, Value>,
    values: Vec<f64>,
    missing: usize,
}

/// Parameter sets ranked by the mean of `metric` over their runs, best first; ties keep the
/// order of the parameters' text. Sets with no run that has the metric come last.
pub fn rank(rows: &[Row], metric: &str, direction: Direction) -> Result<Vec<Ranked>, SweepError> {
    if !rows.iter().any(|r| r.metrics.contains_key(metric)) {
        let names: BTreeSet<&str> = rows
            .iter()
            .flat_map(|r| r.metrics.keys().map(String::as_str))
            .collect();
        return Err(SweepError::UnknownMetric {
            metric: metric.to_owned(),
            available: names.into_iter().collect::<Vec<_>>().join(", "),
        });
    }
    let mut groups: BTreeMap<String, Group> = BTreeMap::new();
    for r in rows {
        let group = groups
            .entry(serde_json::to_string(&r.parameters).unwrap_or_default())
            .or_insert_with(|| Group {
                parameters: &r.parameters,
                values: Vec::new(),
                missing: 0,
            });
        match r.metrics.get(metric) {
            Some(&v) => group.values.push(v),
            None => group.missing += 1,
        }
    }
    let mut ranked: Vec<Ranked> = groups
        .into_values()
        .map(|g| {
            let n = g.values.len();
            let mean = if n == 0 {
                f64::NAN
            } else {
                g.values.iter().sum::<f64>() / n as f64
            };
            Ranked {
                rank: 0,
                parameters: g.parameters.clone(),
                mean,
                min: g.values.iter().copied().fold(f64::INFINITY, f64::min),
                max: g.values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                runs: n,
                missing: g.missing,
            }
        })
        .collect();
    // A stable sort on the mean alone: groups come in parameter order, which breaks ties.
    ranked.sort_by(|a, b| match (a.runs, b.runs) {
        (0, 0) => std::cmp::Ordering::Equal,
        (0, _) => std::cmp::Ordering::Greater,
        (_, 0) => std::cmp::Ordering::Less,
        _ => match direction {
            Direction::Minimize => a.mean.total_cmp(&b.mean),
            Direction::Maximize => b.mean.total_cmp(&a.mean),
        },
    });
    for (i, r) in ranked.iter_mut().enumerate() {
        r.rank = i + 1;
    }
    Ok(ranked)
}

/// `ranking.csv`: rank, a column per parameter, then the objective's statistics.
pub fn ranking_csv(ranked: &[Ranked], metric: &str) -> String {
    let parameters: BTreeSet<&str> = ranked
        .iter()
        .flat_map(|r| r.parameters.keys().map(String::as_str))
        .collect();
    let mut out = String::from("rank");
    for p in &parameters {
        out.push(',');
        out.push_str(&field(p));
    }
    let _ = writeln!(
        out,
        ",{m}.mean,{m}.min,{m}.max,runs,missing",
        m = field(metric)
    );
    let stat = |v: f64| {
        if v.is_finite() {
            v.to_string()
        } else {
            String::new()
        }
    };
    for r in ranked {
        out.push_str(&r.rank.to_string());
        for p in &parameters {
            out.push(',');
            out.push_str(
                &r.parameters
                    .get(*p)
                    .map_or_else(String::new, |v| field(&value_text(v))),
            );
        }
        let _ = writeln!(
            out,
            ",{},{},{},{},{}",
            stat(r.mean),
            stat(r.min),
            stat(r.max),
            r.runs,
            r.missing
        );
    }
    out
}

/// The objective of each parameter set: against the parameter's value when the sets differ in
/// one numeric parameter only, else against the rank.
pub fn ranking_plot(ranked: &[Ranked], metric: &str) -> Plot {
    let single: Option<&str> = match ranked.first().map(|r| &r.parameters) {
        Some(p) if p.len() == 1 => p.keys().next().map(String::as_str),
        _ => None,
    };
    let x_of = |r: &Ranked| -> Option<f64> {
        match single {
            Some(name) if r.parameters.len() == 1 => r.parameters.get(name)?.as_f64(),
            _ => None,
        }
    };
    let by_value = single.is_some() && ranked.iter().all(|r| x_of(r).is_some());
    let x_label = match single {
        Some(name) if by_value => name.to_owned(),
        _ => "parameter set (rank; see ranking.csv)".to_owned(),
    };
    let mut plot = Plot::new(&format!("sweep: {metric}"), &x_label, metric);
    let mut order: Vec<&Ranked> = ranked.iter().filter(|r| r.runs > 0).collect();
    let x = |r: &Ranked| {
        if by_value {
            x_of(r).unwrap_or(0.0)
        } else {
            r.rank as f64
        }
    };
    order.sort_by(|a, b| x(a).total_cmp(&x(b)));
    let points =
        |f: fn(&Ranked) -> f64| -> Vec<[f64; 2]> { order.iter().map(|r| [x(r), f(r)]).collect() };
    plot.add(
        "mean over worlds and seeds",
        points(|r| r.mean),
        SeriesStyle::Line,
    );
    plot.add(
        "min",
        points(|r| r.min),
        SeriesStyle::Markers {
            shape: MarkerShape::Triangle,
            filled: false,
        },
    );
    plot.add(
        "max",
        points(|r| r.max),
        SeriesStyle::Markers {
            shape: MarkerShape::Square,
            filled: false,
        },
    );
    plot
}
