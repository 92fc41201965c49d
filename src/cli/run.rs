use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;
use thinmap::grid::LocalRaster;
use thinmap::io::graph_geojson::graph_geojson;
use thinmap::io::graph_json::GraphJson;
use thinmap::io::map_server::{map_server_files, MapServerMap};
use thinmap::localization::{loops_txt, poses_txt, LocalizationTally};
use thinmap::record::{RecordOptions, Recorded};
use thinmap::render::{timing_plot, FigureLimits};
use thinmap::scenario::{check, run_scenario, GraphKind, Report, RunOptions, Scenario};

use super::out_dir::{default_out, OutDir};

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    /// Output folder for report.json and graph.json (default: out/<scenario name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Overrides the scenario's duration (seconds of robot time).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Moves the whole world and the robot's start by DX,DY metres, so the world lands
    /// differently on the grid's window seams.
    #[arg(long, value_name = "DX,DY", allow_hyphen_values = true, value_parser = parse_shift)]
    pub shift: Option<[f64; 2]>,
    /// Writes build.gif, the animation of the incremental build, with a frame every K scans.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub frames: Option<u64>,
    /// Draws a baseline graph over map.png and map.svg.
    #[arg(long, value_enum)]
    pub overlay: Option<OverlayArg>,
    /// Skips run.mcap (a long run's recording is large: every scan and a map every 25 scans).
    #[arg(long)]
    pub no_mcap: bool,
    /// Draws map.png and map.svg at PX pixels a grid cell (default: at least one pixel a cell
    /// on maps up to 4000 cells across, at most 1600 px a side otherwise; at most 16,384 px).
    #[arg(long, value_name = "PX", value_parser = parse_px_per_cell)]
    pub px_per_cell: Option<f64>,
}

/// The graphs `--overlay` can draw.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum OverlayArg {
    Gvg,
    GridGvd,
    Pruned,
}

impl From<OverlayArg> for GraphKind {
    fn from(arg: OverlayArg) -> Self {
        match arg {
            OverlayArg::Gvg => GraphKind::Gvg,
            OverlayArg::GridGvd => GraphKind::GridGvd,
            OverlayArg::Pruned => GraphKind::Pruned,
        }
    }
}

/// `--px-per-cell`: a positive scale, up to 100 pixels a cell.
pub fn parse_px_per_cell(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| *v > 0.0 && *v <= 100.0)
        .ok_or_else(|| format!("{text:?}: expected a number of pixels in (0, 100]"))
}

/// The figure's limits with the scale `--px-per-cell` asks for.
pub fn figure_limits(px_per_cell: Option<f64>) -> FigureLimits {
    FigureLimits {
        px_per_cell,
        ..FigureLimits::default()
    }
}

fn parse_shift(text: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [dx, dy] = parts[..] else {
        return Err(format!(
            "{text:?}: expected DX,DY in metres, e.g. 3.37,-7.91"
        ));
    };
    let number = |s: &str| {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && v.abs() <= 1e4)
            .ok_or_else(|| format!("{s:?}: expected a finite number of metres within ±10000"))
    };
    Ok([number(dx)?, number(dy)?])
}

/// Runs the scenario, writes its outputs and says what came of it; exit code 1 when a check
/// failed.
pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let scenario = scenario_of(&args)?;
    let out_path = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.scenario, "run"));
    let out = OutDir::prepare(&out_path)?;
    let output = run_scenario(&scenario, &run_options(&args))?;
    // graph.json carries the mapper's stable node ids, so runs can be compared node by node,
    // and the feature nodes of the confirmed landmarks.
    let limits = figure_limits(args.px_per_cell);
    let graph_json = match scenario.mapping.rooms {
        true => super::rooms::rooms_beside(
            &out,
            &output.graph_json,
            output.raster.as_ref(),
            &scenario.mapping.room_settings,
        )?,
        false => output.graph_json.clone(),
    };
    write_outputs(
        &out,
        &graph_json,
        output.recorded.as_ref().map(|r| (r, &limits)),
        output.raster.as_ref(),
        &output.scan_ms,
        &output.localization,
        &output.report,
    )?;
    say_summary(&scenario, &output.report);
    say!("wrote {}", out.path().display());
    Ok(if output.report.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The scenario file with `--seed` and `--duration` applied.
fn scenario_of(args: &RunArgs) -> anyhow::Result<Scenario> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(seed) = args.seed {
        scenario.config.seed = seed;
    }
    if let Some(duration_s) = args.duration {
        scenario.set_duration(duration_s)?;
    }
    Ok(scenario)
}

/// The shift and what to record, from the flags.
fn run_options(args: &RunArgs) -> RunOptions {
    RunOptions {
        shift_m: args.shift.unwrap_or([0.0, 0.0]),
        record: Some(RecordOptions {
            mcap: !args.no_mcap,
            frames_every_scans: args.frames.map(|k| k as usize),
            overlay: args.overlay.map(GraphKind::from),
            ..RecordOptions::default()
        }),
    }
}

/// graph.json, the recording, the timing plot, the map for map_server (`map.yaml`, `map.pgm`:
/// the grid the batch graph is thinned from, when anything was mapped) and report.json of a run
/// or a replay, each written atomically.
pub fn write_outputs(
    out: &OutDir,
    graph_json: &GraphJson,
    recorded: Option<(&Recorded, &FigureLimits)>,
    raster: Option<&LocalRaster>,
    scan_ms: &[f64],
    localization: &LocalizationTally,
    report: &impl Serialize,
) -> anyhow::Result<()> {
    let mut report_text =
        serde_json::to_string_pretty(report).context("cannot encode the report")?;
    report_text.push('\n');
    // The report goes last: its presence says the run or replay finished.
    out.write("graph.json", graph_json.to_json_string().as_bytes())?;
    out.write("graph.geojson", graph_geojson(graph_json).as_bytes())?;
    if let Some((recorded, limits)) = recorded {
        write_recorded(out, recorded, limits)?;
    }
    write_timing_plot(out, scan_ms)?;
    let poses = poses_txt(localization.poses(), &out.path().join("poses.txt"))?;
    out.write("poses.txt", poses.as_bytes())?;
    if let Some(loops) = localization.loop_relations() {
        let loops = loops_txt(loops, &out.path().join("loops.txt"))?;
        out.write("loops.txt", loops.as_bytes())?;
    }
    if let Some(raster) = raster {
        let map = MapServerMap {
            frame: raster.frame,
            cells: raster.states(),
            origin_yaw_rad: 0.0,
        };
        let (yaml, pgm) = map_server_files(&map, "map.pgm")?;
        out.write("map.pgm", &pgm)?;
        out.write("map.yaml", yaml.as_bytes())?;
    }
    out.write("report.json", report_text.as_bytes())?;
    Ok(())
}

/// The run's timing and graph, the paper's claims, the maps beside and the checks' table.
fn say_summary(scenario: &Scenario, report: &Report) {
    let t = &report.timing;
    let g = &report.graph;
    say!(
        "{}: {} scans over {:.1} s of robot time in {:.2} s; per scan p50 {:.3} ms, p99 {:.3} ms; peak RSS {}",
        scenario.path.display(),
        t.scans,
        t.sim_time_s,
        t.wall_time_s,
        t.per_scan_ms_p50,
        t.per_scan_ms_p99,
        t.peak_rss_mib
            .map_or_else(|| "unknown".to_owned(), |m| format!("{m:.0} MiB"))
    );
    say!(
        "graph: {} nodes ({} junctions, {} end points), {} edges, {} cycles; {} collisions",
        g.nodes,
        g.junctions,
        g.end_points,
        g.edges,
        g.cycles,
        report.run.collisions
    );
    if let Some(paper) = &report.paper_claims {
        say!("the paper's claims here: {}", paper.summary());
    }
    for other in &report.evicted_cells_beside {
        let (g, c, m) = (&other.graph, &other.incremental_vs_batch, &other.memory);
        say!(
            "beside, evicted cells {}: {} cycles (cycle rank equal to batch: {}), {} junctions (batch: {}), Hausdorff to batch {:.2} m; keeps {} bytes, {:.4} of the full grid",
            ron::to_string(&other.evicted_cells).unwrap_or_default(),
            g.cycles,
            c.cycle_rank_equal,
            g.junctions,
            c.junctions_batch,
            c.hausdorff_m,
            m.kept_bytes,
            m.kept_bytes as f64 / m.grid_bytes_full.max(1) as f64,
        );
    }
    if !report.checks.is_empty() {
        say!("{}", check::format_table(&report.checks).trim_end());
    }
}

/// map.png, map.svg (within `limits`), build.gif (with `--frames`) and run.mcap, each written
/// atomically.
pub fn write_recorded(
    out: &OutDir,
    recorded: &Recorded,
    limits: &FigureLimits,
) -> anyhow::Result<()> {
    let png = recorded
        .figure
        .to_png(limits)
        .context("cannot draw map.png")?;
    out.write("map.png", &png)?;
    let svg = recorded
        .figure
        .to_svg(limits)
        .context("cannot draw map.svg")?;
    out.write("map.svg", svg.as_bytes())?;
    if let Some(animation) = &recorded.animation {
        let gif = animation.to_gif().context("cannot draw build.gif")?;
        out.write("build.gif", &gif)?;
    }
    if let Some(mcap) = &recorded.mcap {
        out.write("run.mcap", mcap)?;
    }
    Ok(())
}

/// timing.png and timing.svg: each scan's mapping time over the run (wall-clock: the one output
/// that differs between two runs of a scenario, with report.json's `timing`).
pub fn write_timing_plot(out: &OutDir, scan_ms: &[f64]) -> anyhow::Result<()> {
    let plot = timing_plot(&[("insert + thin + graph + merge", scan_ms)]);
    out.write(
        "timing.png",
        &plot.to_png().context("cannot draw timing.png")?,
    )?;
    out.write(
        "timing.svg",
        plot.to_svg().context("cannot draw timing.svg")?.as_bytes(),
    )?;
    Ok(())
}
