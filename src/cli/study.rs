//! `thinmap study indents [--out DIR]`: the indent study's table, plot and finding.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::render::indent_study_plot;
use thinmap::study::{run_indent_study, smallest_branching_depth, IndentResult, IndentStudy};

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

fn positive_m(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("{text:?}: expected a positive number of metres"))
}

pub fn run(args: StudyArgs) -> anyhow::Result<ExitCode> {
    let Study::Indents(args) = args.study;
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
