//! `thinmap sweep SWEEP.ron [--jobs N] [--shard K/N] [--out DIR] [--resume]`: every run of a
//! sweep (or of one shard), a row each appended to `DIR/results.jsonl` as it finishes;
//! `thinmap sweep-report DIR... --out DIR`: shards merged into `results.csv`, parameter sets
//! ranked into `ranking.csv`, `ranking.png` and `ranking.svg`.

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use thinmap::scenario::peak_rss_mib;
use thinmap::sweep::{
    merge, rank, ranking_csv, ranking_plot, read_results, results_csv, run_parallel, Direction,
    Plan, Row, Shard,
};

use super::out_dir::{default_out, OutDir};

const RESULTS: &str = "results.jsonl";

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (RON): worlds × parameter values × seeds.
    sweep: PathBuf,
    /// Runs at once (default: the machine's cores).
    #[arg(long)]
    jobs: Option<NonZeroUsize>,
    /// Runs only shard K of N: the runs whose index is K − 1 modulo N.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Output folder for results.jsonl (default: out/<sweep name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Continues an interrupted sweep: skips the runs whose key results.jsonl already has.
    #[arg(long)]
    resume: bool,
}

#[derive(Debug, clap::Args)]
pub struct SweepReportArgs {
    /// Folders holding a results.jsonl each (one per shard).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output folder for results.csv, ranking.csv, ranking.png and ranking.svg.
    #[arg(long)]
    out: PathBuf,
    /// The metric parameter sets are ranked by: its mean over worlds and seeds.
    #[arg(long, default_value = "claims.pruned.indent_meet_points")]
    objective: String,
    /// Smaller is better (the default).
    #[arg(long, conflicts_with = "maximize")]
    minimize: bool,
    /// Larger is better.
    #[arg(long)]
    maximize: bool,
}

/// Runs the sweep's runs in this shard that results.jsonl does not have yet, appending a row
/// each as it finishes.
pub fn run(args: SweepArgs) -> anyhow::Result<ExitCode> {
    let plan = Plan::load(&args.sweep)?;
    let out_path = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.sweep, "sweep"));
    let out = OutDir::prepare(&out_path)?;
    let results = out.path().join(RESULTS);
    let done = earlier_keys(&results, args.resume)?;
    warn_of_stale_rows(&plan, &done, &results, &args.sweep);
    let selection: Vec<usize> = plan
        .runs
        .iter()
        .filter(|r| args.shard.is_none_or(|s| s.contains(r.index)))
        .filter(|r| !done.contains(&r.key))
        .map(|r| r.index)
        .collect();
    let jobs = args
        .jobs
        .or_else(|| std::thread::available_parallelism().ok())
        .map_or(1, NonZeroUsize::get);
    let in_shard = plan
        .runs
        .iter()
        .filter(|r| args.shard.is_none_or(|s| s.contains(r.index)))
        .count();
    say!(
        "{}: {} runs in the sweep, {in_shard} in this shard, {} already in {}; running {} on {jobs} threads",
        args.sweep.display(),
        plan.runs.len(),
        in_shard - selection.len(),
        results.display(),
        selection.len()
    );
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&results)
        .with_context(|| format!("{}: cannot open for appending", results.display()))?;
    let started = Instant::now();
    let failed = append_rows(&plan, &selection, jobs, file, &results)?;
    let wall_s = started.elapsed().as_secs_f64();
    say!(
        "{} runs in {wall_s:.1} s ({:.1} runs per minute on {jobs} threads), {failed} failed; peak RSS {}; wrote {}",
        selection.len(),
        if wall_s > 0.0 { selection.len() as f64 * 60.0 / wall_s } else { 0.0 },
        peak_rss_mib().map_or_else(|| "unknown".to_owned(), |m| format!("{m:.0} MiB")),
        results.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Warns of rows in `results` whose key is no run of the plan (they are kept).
fn warn_of_stale_rows(plan: &Plan, done: &BTreeSet<String>, results: &Path, sweep: &Path) {
    let stale = done
        .iter()
        .filter(|k| !plan.runs.iter().any(|r| &r.key == *k))
        .count();
    if stale > 0 {
        eprintln!(
            "warning: {}: {stale} rows are not runs of {} (kept)",
            results.display(),
            sweep.display()
        );
    }
}

/// Runs `selection` on `jobs` threads, appending each row to `file` (`results`) as it comes and
/// showing the progress; how many runs failed.
fn append_rows(
    plan: &Plan,
    selection: &[usize],
    jobs: usize,
    file: File,
    results: &Path,
) -> anyhow::Result<usize> {
    let progress = Progress::new(selection.len() as u64);
    let state = Mutex::new((file, 0usize));
    run_parallel(plan, selection, jobs, |row: Row| -> anyhow::Result<()> {
        let mut line = serde_json::to_string(&row).context("cannot encode a results row")?;
        line.push('\n');
        let mut state = state
            .lock()
            .map_err(|_| anyhow::anyhow!("a worker thread panicked"))?;
        let (file, failed): &mut (File, usize) = &mut state;
        // One write per row, flushed, so an interrupted sweep keeps every finished run.
        file.write_all(line.as_bytes())
            .and_then(|()| file.flush())
            .with_context(|| format!("{}: cannot append", results.display()))?;
        if let Some(e) = &row.error {
            *failed += 1;
            progress.note(&format!("run {} failed: {e}", row.key));
        }
        progress.advance(&row.key);
        Ok(())
    })?;
    progress.finish();
    let (_, failed) = state
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a worker thread panicked"))?;
    Ok(failed)
}

/// Keys already in `results` (none when it does not exist). Without `--resume` an earlier
/// results file is refused rather than appended to; with it, a last line cut short by an
/// interruption is dropped so appending starts on a fresh line.
fn earlier_keys(results: &Path, resume: bool) -> anyhow::Result<BTreeSet<String>> {
    if !results.exists() {
        return Ok(BTreeSet::new());
    }
    let earlier = read_results(results)?;
    if !resume && (!earlier.rows.is_empty() || earlier.truncated_tail) {
        bail!(
            "{}: holds results of an earlier sweep; pass --resume to skip the runs it has, \
             or choose another --out (nothing was changed)",
            results.display()
        );
    }
    if earlier.truncated_tail {
        let complete = std::fs::read(results)
            .with_context(|| format!("{}: cannot read", results.display()))?
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        OpenOptions::new()
            .write(true)
            .open(results)
            .and_then(|f| f.set_len(complete as u64))
            .with_context(|| {
                format!("{}: cannot drop the cut-short last line", results.display())
            })?;
        eprintln!(
            "warning: {}: dropped a last line cut short by an interruption; its run runs again",
            results.display()
        );
    }
    Ok(earlier.rows.into_iter().map(|r| r.key).collect())
}

/// A progress bar with ETA on a terminal; a plain line per run otherwise (logs, CI, Slurm).
struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    done: Mutex<u64>,
    started: Instant,
}

impl Progress {
    fn new(total: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total);
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}",
            ) {
                bar.set_style(style);
            }
            bar
        });
        Progress {
            bar,
            total,
            done: Mutex::new(0),
            started: Instant::now(),
        }
    }

    fn advance(&self, key: &str) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        let Ok(mut done) = self.done.lock() else {
            return;
        };
        *done += 1;
        let elapsed_s = self.started.elapsed().as_secs_f64();
        let eta_s = elapsed_s / *done as f64 * (self.total - *done) as f64;
        eprintln!(
            "sweep: {}/{} runs, {elapsed_s:.0} s elapsed, ETA {eta_s:.0} s: {key}",
            *done, self.total
        );
    }

    fn note(&self, text: &str) {
        match &self.bar {
            Some(bar) => bar.println(text),
            None => eprintln!("{text}"),
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

pub fn report(args: SweepReportArgs) -> anyhow::Result<ExitCode> {
    let mut files = Vec::new();
    for dir in &args.dirs {
        let file = read_results(&dir.join(RESULTS))?;
        if file.truncated_tail {
            eprintln!(
                "warning: {}: its last line was cut short (an interrupted sweep) and is left out",
                file.path.display()
            );
        }
        files.push(file);
    }
    let rows = merge(&files)?;
    let direction = if args.maximize {
        Direction::Maximize
    } else {
        Direction::Minimize
    };
    let ranked = rank(&rows, &args.objective, direction)?;
    let out = OutDir::prepare(&args.out)?;
    out.write("results.csv", results_csv(&rows).as_bytes())?;
    out.write(
        "ranking.csv",
        ranking_csv(&ranked, &args.objective).as_bytes(),
    )?;
    let plot = ranking_plot(&ranked, &args.objective);
    out.write("ranking.png", &plot.to_png().context("ranking plot")?)?;
    out.write(
        "ranking.svg",
        plot.to_svg().context("ranking plot")?.as_bytes(),
    )?;
    let read: usize = files.iter().map(|f| f.rows.len()).sum();
    say!(
        "{} runs ({read} rows read from {} files), {} parameter sets; by {} ({}):",
        rows.len(),
        files.len(),
        ranked.len(),
        args.objective,
        if args.maximize {
            "larger is better"
        } else {
            "smaller is better"
        }
    );
    for r in ranked.iter().take(3) {
        say!(
            "  {}. {} mean {:.3} over {} runs ({} without it)",
            r.rank,
            serde_json::to_string(&r.parameters).unwrap_or_default(),
            r.mean,
            r.runs,
            r.missing
        );
    }
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}
