//! `thinmap score GRAPH --scenario S [--out DIR]`: a graph made elsewhere (graph.json, or a
//! nav2 GeoJSON graph) scored against a scenario's truth as a run scores its own.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::geom::CellState;
use thinmap::io::graph_geojson::read_graph_geojson;
use thinmap::io::graph_json::read_graph_json;
use thinmap::io::map_server::load_map_server;
use thinmap::scenario::{score_graph, Scenario, ScoredMap};

use super::out_dir::OutDir;

#[derive(Debug, clap::Args)]
pub struct ScoreArgs {
    /// The graph: graph.json (docs/graph.schema.json) or a `.geojson` nav2 Route Server graph.
    graph: PathBuf,
    /// The scenario whose world is the truth.
    #[arg(long)]
    scenario: PathBuf,
    /// The map the graph was drawn on (its frame for the GVG, its unknown cells for frontier
    /// end points; default: map.yaml beside the graph, if there is one).
    #[arg(long, value_name = "MAP.yaml")]
    map: Option<PathBuf>,
    /// Output folder for report.json (default: out/<graph name>_score).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: ScoreArgs) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load(&args.scenario)?;
    let geojson = args.graph.extension().is_some_and(|e| e == "geojson");
    let mut file = match geojson {
        true => read_graph_geojson(&args.graph)?,
        false => read_graph_json(&args.graph)?,
    };
    let beside = args.graph.with_file_name("map.yaml");
    let map_path = args
        .map
        .clone()
        .or_else(|| beside.exists().then_some(beside));
    let map = map_path.as_deref().map(load_map_server).transpose()?;
    let unknown = map.as_ref().map(|m| m.grid_of(CellState::Unknown));
    if file.resolution_m.is_nan() || file.resolution_m <= 0.0 {
        // A GeoJSON graph names no cell size: the map's, or the bench's 0.1 m.
        file.resolution_m = map.as_ref().map_or(0.1, |m| m.frame.resolution_m);
    }
    let scored = match (&map, &unknown) {
        (Some(map), Some(unknown)) => Some(ScoredMap {
            frame: map.frame,
            unknown,
        }),
        _ => None,
    };
    let report = score_graph(&file, &scenario, scored)
        .with_context(|| format!("{}: cannot score the graph", args.graph.display()))?;
    let name = args
        .graph
        .file_stem()
        .map_or_else(|| "graph".to_owned(), |s| s.to_string_lossy().into_owned());
    let out = OutDir::prepare(
        &args
            .out
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{name}_score"))),
    )?;
    let mut text = serde_json::to_string_pretty(&report).context("cannot encode the report")?;
    text.push('\n');
    out.write("report.json", text.as_bytes())?;
    let c = &report.claims;
    say!(
        "{} junctions, {} cycles (world holes {}), {} boundary edges, {} weak meet points",
        c.junctions,
        c.cycles,
        report.world_holes,
        c.boundary_edges,
        c.weak_meet_points
    );
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}
