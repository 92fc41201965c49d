//! `thinmap study indents [--out DIR]`: the indent study's table, plot and finding;
//! `thinmap study localization [--out DIR]`: the localization ablation's table;
//! `thinmap study navigation`: see `study_navigation.rs`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::render::indent_study_plot;
use thinmap::study::{
    default_cases, markdown_table, run_indent_study, run_localization_study,
    run_relocalization_study, smallest_branching_depth, IndentResult, IndentStudy,
    LocalizationCase, LocalizationRow, LocalizationStudy, RelocalizationStudy, CORNER_GROUPS,
    RELOCALIZED_DEG, RELOCALIZED_M,
};

use super::out_dir::OutDir;

#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    #[command(subcommand)]
    study: Study,
}

#[derive(Debug, clap::Subcommand)]
enum Study {
    /// Corridors 2 m wide with one indent each: which graphs grow a meet point at it.
    Indents(IndentArgs),
    /// The pose estimator's correctors (none, corners, scan matching, both) on simulated runs
    /// (ATE against the truth) and raw logs (errors against the relations), and the error by
    /// the corners in view: do the paper's corners serve localization?
    Localization(LocalizationArgs),
    /// Routes on each graph (thinning raw and pruned, exact GVG, grid GVD) of simulated,
    /// generated and real maps, against grid A* and Theta*: is thinning "more efficient for
    /// navigation"?
    Navigation(super::study_navigation::NavigationArgs),
    /// The room segmentation benchmark (Bormann et al. 2016) on a folder of floor plans with
    /// their ground truth.
    Rooms(super::rooms::RoomsStudyArgs),
}

#[derive(Debug, clap::Args)]
struct LocalizationArgs {
    /// Output folder for localization.md and localization.csv (default:
    /// out/study_localization).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A scenario to run with `pose_source: slam` (repeatable). Without any --scenario or
    /// --log: scenarios/office.ron, scenarios/noisy.ron and the Intel and fr079 raw logs.
    #[arg(long = "scenario", value_name = "FILE.ron")]
    scenarios: Vec<PathBuf>,
    /// A raw CARMEN log to replay with `--poses slam` (repeatable, each with a --relations).
    #[arg(long = "log", value_name = "LOG")]
    logs: Vec<PathBuf>,
    /// The relations file of the --log in the same place.
    #[arg(long = "relations", value_name = "FILE")]
    relations: Vec<PathBuf>,
    /// Where the shared data sits, for the default logs (default: ../shared).
    #[arg(long, value_name = "DIR", default_value = "../shared")]
    shared: PathBuf,
    /// A log with corrected poses to relocalize in: every 4th scan held out of a map of the
    /// others and found again from its corners and, as the baseline, by a brute-force search
    /// (default, without --scenario or --log: the corrected Intel log).
    #[arg(long, value_name = "LOG")]
    relocalize: Option<PathBuf>,
    /// Every this-many-th scan of the --relocalize log is held out (default: 4).
    #[arg(long, value_name = "K", default_value_t = 4, value_parser = clap::value_parser!(u64).range(2..=1000))]
    relocalize_every: u64,
    /// The baseline's grid over the whole map, metres apart (default: 1).
    #[arg(long, value_name = "M", default_value_t = 1.0, value_parser = positive_m)]
    search_step_m: f64,
    /// …and degrees apart in heading (default: 5).
    #[arg(long, value_name = "DEG", default_value_t = 5.0, value_parser = positive_m)]
    search_step_deg: f64,
}

#[derive(Debug, clap::Args)]
struct IndentArgs {
    /// Output folder for indents.csv, indents.png and indents.svg (default: out/study_indents).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Indent depths, metres (default: 0.1 to 1.0 by 0.1).
    #[arg(long, value_delimiter = ',', value_parser = positive_m)]
    depths: Vec<f64>,
    /// Indent widths, metres (default: 0.3 to 1.5 by 0.3).
    #[arg(long, value_delimiter = ',', value_parser = positive_m)]
    widths: Vec<f64>,
    /// Which laser: `off` (the true world rasterized), `on` (a simulated drive) or `both`
    /// (default: both).
    #[arg(long, default_value = "both", value_parser = ["off", "on", "both"])]
    noise: String,
}

pub(super) fn positive_m(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("{text:?}: expected a positive number of metres"))
}

pub fn run(args: StudyArgs) -> anyhow::Result<ExitCode> {
    let args = match args.study {
        Study::Indents(args) => args,
        Study::Localization(args) => return localization(args),
        Study::Navigation(args) => return super::study_navigation::run(args),
        Study::Rooms(args) => return super::rooms::study(args),
    };
    let mut study = IndentStudy::default();
    if !args.depths.is_empty() {
        study.depths_m = args.depths;
    }
    if !args.widths.is_empty() {
        study.widths_m = args.widths;
    }
    study.noise = match args.noise.as_str() {
        "off" => vec![false],
        "on" => vec![true],
        _ => vec![false, true],
    };
    let out = OutDir::prepare(
        &args
            .out
            .unwrap_or_else(|| PathBuf::from("out").join("study_indents")),
    )?;
    let results = run_indent_study(&study).context("indent study")?;

    out.write("indents.csv", csv(&results).as_bytes())?;
    let samples: Vec<_> = results.iter().map(IndentResult::sample).collect();
    let plot = indent_study_plot(&samples);
    out.write("indents.png", &plot.to_png().context("indent plot")?)?;
    out.write(
        "indents.svg",
        plot.to_svg().context("indent plot")?.as_bytes(),
    )?;

    for &noise in &study.noise {
        let laser = if noise { "noise on" } else { "noise off" };
        for graph in ["thinning", "pruned", "gvg"] {
            let ran = results
                .iter()
                .any(|r| r.graph == graph && r.case.noise == noise);
            if !ran {
                continue;
            }
            match smallest_branching_depth(&results, graph, noise) {
                Some(d) => say!("{laser}: {graph} grows a meet point from {d} m deep"),
                None => say!("{laser}: {graph} grows no meet point at any indent"),
            }
        }
    }
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

fn csv(results: &[IndentResult]) -> String {
    let mut text = String::from("depth_m,width_m,noise,graph,meet_points,grew_meet_point\n");
    for r in results {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{}",
            r.case.depth_m,
            r.case.width_m,
            r.case.noise,
            r.graph,
            r.meet_points,
            r.grew_meet_point()
        );
    }
    text
}

fn localization(args: LocalizationArgs) -> anyhow::Result<ExitCode> {
    if args.logs.len() != args.relations.len() {
        anyhow::bail!(
            "{} --log and {} --relations: give each log its relations file",
            args.logs.len(),
            args.relations.len()
        );
    }
    let mut cases: Vec<_> = (args.scenarios.iter().cloned())
        .map(LocalizationCase::Scenario)
        .collect();
    cases.extend(
        (args.logs.iter().zip(&args.relations)).map(|(log, relations)| LocalizationCase::Log {
            log: log.clone(),
            relations: relations.clone(),
            truth: None,
        }),
    );
    let mut relocalize = args.relocalize.clone();
    if cases.is_empty() {
        cases = default_cases(std::path::Path::new("."), &args.shared);
        relocalize.get_or_insert_with(|| args.shared.join("data/intel/intel-corrected.log.gz"));
    }
    let out = OutDir::prepare(
        &args
            .out
            .unwrap_or_else(|| PathBuf::from("out").join("study_localization")),
    )?;
    let rows = run_localization_study(&LocalizationStudy::ablation(cases))
        .context("localization study")?;
    let mut table = markdown_table(&rows);
    if let Some(log) = relocalize {
        let study = RelocalizationStudy {
            log,
            hold_out_every: args.relocalize_every,
            search_step_m: args.search_step_m,
            search_step_deg: args.search_step_deg,
        };
        let results = run_relocalization_study(&study).context("relocalization")?;
        let _ = write!(
            table,
            "\nRelocalization in {} (every {}th scan held out; success within {RELOCALIZED_M} m and {RELOCALIZED_DEG}°):\n\n| method | scans | answered | succeeded | success rate | ms per scan: mean / p50 |\n|---|---|---|---|---|---|\n",
            study.log.display(),
            study.hold_out_every
        );
        for r in &results {
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {:.3} | {:.1} / {:.1} |",
                r.method,
                r.scans,
                r.answered,
                r.succeeded,
                r.success_rate(),
                r.ms_mean,
                r.ms_p50
            );
        }
    }
    out.write("localization.md", table.as_bytes())?;
    out.write("localization.csv", localization_csv(&rows).as_bytes())?;
    print!("{table}");
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

fn localization_csv(rows: &[LocalizationRow]) -> String {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let mut text = String::from(
        "case,correctors,scans,translation_m_mean,translation_m_std,rotation_deg_mean,ate_m,ate_deg,per_scan_ms_p50,loops_proposed,loops_accepted,loops_checked,false_loops,loops_checked_by_relations,false_loops_by_relations,loops_checked_by_both,false_loops_by_both",
    );
    for group in CORNER_GROUPS {
        let _ = write!(text, ",error_m_corners_{group},count_corners_{group}");
    }
    text.push('\n');
    for r in rows {
        let _ = write!(
            text,
            "{},{},{},{},{},{},{},{},{}",
            r.case,
            r.variant.name(),
            r.scans,
            opt(r.translation_m_mean),
            opt(r.translation_m_std),
            opt(r.rotation_deg_mean),
            opt(r.ate_m),
            opt(r.ate_deg),
            opt(r.per_scan_ms_p50)
        );
        let count = |v: Option<usize>| v.map_or(String::new(), |v| v.to_string());
        let _ = write!(
            text,
            ",{},{},{},{},{},{},{},{}",
            count(r.loops.map(|l| l[0])),
            count(r.loops.map(|l| l[1])),
            count(r.loop_truth.map(|t| t.checked)),
            count(r.loop_truth.map(|t| t.false_loops)),
            count(r.loop_truth_relations.map(|t| t.checked)),
            count(r.loop_truth_relations.map(|t| t.false_loops)),
            count(r.loops_false_by_both.map(|b| b[0])),
            count(r.loops_false_by_both.map(|b| b[1])),
        );
        for (error, n) in r.by_corners {
            let _ = write!(text, ",{},{n}", opt(error));
        }
        text.push('\n');
    }
    text
}
