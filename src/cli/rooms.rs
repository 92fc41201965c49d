//! `thinmap rooms MAP --out DIR`: a map's rooms and doors (rooms.png, rooms.json,
//! rooms_overlay.png); `thinmap study rooms DIR`: the room segmentation benchmark; and the same
//! stage after a run or replay (`mapping.rooms`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::geom::CellState;
use thinmap::grid::LocalRaster;
use thinmap::io::graph_json::GraphJson;
use thinmap::io::grey::read_grey;
use thinmap::io::map_server::{is_map_server_yaml, load_map_server};
use thinmap::navigation::NavMap;
use thinmap::rooms::{label_png, overlay_png, segment_rooms, RoomGraph, RoomSettings, RoomsJson};
use thinmap::study::{plan_cells, rooms_markdown, run_rooms_study, PLAN_RESOLUTION_M};

use super::out_dir::{default_out, OutDir};

/// What makes a door and a room, on the command line.
#[derive(Debug, clap::Args)]
pub struct RoomSettingsArgs {
    /// A door's narrowest free width, metres (default: 0.7).
    #[arg(long, value_name = "M")]
    door_min: Option<f64>,
    /// A door's widest free width, metres (default: 1.6).
    #[arg(long, value_name = "M")]
    door_max: Option<f64>,
    /// A door's clearance is at most this share of the spaces' on both sides (default: 0.8).
    #[arg(long, value_name = "RATIO")]
    narrower_ratio: Option<f64>,
    /// Regions smaller than this are given to the rooms around them, m² (default: 1).
    #[arg(long, value_name = "M2")]
    min_room: Option<f64>,
}

impl RoomSettingsArgs {
    /// The defaults with the flags given over them, each in its range.
    fn settings(&self) -> anyhow::Result<RoomSettings> {
        let d = RoomSettings::default();
        let settings = RoomSettings {
            door_min_m: self.door_min.unwrap_or(d.door_min_m),
            door_max_m: self.door_max.unwrap_or(d.door_max_m),
            narrower_ratio: self.narrower_ratio.unwrap_or(d.narrower_ratio),
            min_room_m2: self.min_room.unwrap_or(d.min_room_m2),
        };
        settings.check().map_err(|e| {
            let flag = match e.field.as_str() {
                "door_min_m" => "--door-min",
                "door_max_m" => "--door-max",
                "narrower_ratio" => "--narrower-ratio",
                _ => "--min-room",
            };
            anyhow::anyhow!("{flag}: {e}")
        })?;
        Ok(settings)
    }
}

#[derive(Debug, clap::Args)]
pub struct RoomsArgs {
    /// A map_server YAML (its free and occupied cells), or a bare PGM or PNG of any colour type
    /// (read as grey; 250 or more free, the rest occupied, as the benchmark reads its plans).
    map: PathBuf,
    /// Output folder (default: out/<map name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Cell size of a bare image, metres (default: 0.05). A YAML map has its own.
    #[arg(long, value_name = "M", value_parser = super::study::positive_m)]
    resolution: Option<f64>,
    /// The graph doors are found on: thinning or grid_gvd (default: thinning).
    #[arg(long, default_value = "thinning", value_parser = ["thinning", "grid_gvd"])]
    graph: String,
    #[command(flatten)]
    settings: RoomSettingsArgs,
}

pub fn run(args: RoomsArgs) -> anyhow::Result<ExitCode> {
    let settings = args.settings.settings()?;
    let (frame, free, occupied) = if is_map_server_yaml(&args.map) {
        if args.resolution.is_some() {
            anyhow::bail!(
                "{}: --resolution is for bare images; a map_server YAML sets its own",
                args.map.display()
            );
        }
        let map = load_map_server(&args.map)?;
        let (free, occupied) = (
            map.grid_of(CellState::Free),
            map.grid_of(CellState::Occupied),
        );
        if free.count_ones() == 0 {
            anyhow::bail!("{}: the map has no free cell", args.map.display());
        }
        (map.frame, free, occupied)
    } else {
        let image = read_grey(&args.map)?;
        plan_cells(
            &image,
            args.resolution.unwrap_or(PLAN_RESOLUTION_M),
            &args.map,
        )?
    };
    let graph = match args.graph.as_str() {
        "grid_gvd" => RoomGraph::GridGvd,
        _ => RoomGraph::Thinning,
    };
    let rooms =
        segment_rooms(&free, &occupied, &frame, graph, &settings).context("room segmentation")?;
    let out = OutDir::prepare(
        &args
            .out
            .clone()
            .unwrap_or_else(|| default_out(&args.map, "map")),
    )?;
    out.write("rooms.png", &label_png(&rooms).context("rooms.png")?)?;
    let mut json = serde_json::to_string_pretty(&RoomsJson::of(&rooms)).context("rooms.json")?;
    json.push('\n');
    out.write("rooms.json", json.as_bytes())?;
    out.write(
        "rooms_overlay.png",
        &overlay_png(&rooms, &occupied).context("rooms_overlay.png")?,
    )?;
    say!("{} rooms, {} doors", rooms.count, rooms.doors.len());
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

#[derive(Debug, clap::Args)]
pub struct RoomsStudyArgs {
    /// The folder of floor plans: NAME.png, NAME_furnitures.png, NAME_gt_segmentation.png
    /// (default: ../shared/data/rooms).
    #[arg(default_value = "../shared/data/rooms")]
    dir: PathBuf,
    /// Output folder for rooms.md and rooms.csv (default: out/study_rooms).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    settings: RoomSettingsArgs,
}

pub fn study(args: RoomsStudyArgs) -> anyhow::Result<ExitCode> {
    let rows = run_rooms_study(&args.dir, &args.settings.settings()?)?;
    let out = OutDir::prepare(
        &args
            .out
            .unwrap_or_else(|| PathBuf::from("out").join("study_rooms")),
    )?;
    let table = rooms_markdown(&rows);
    let mut csv = String::from(
        "map,furniture,graph,recall,precision,truth_rooms,found_rooms,doors,seconds\n",
    );
    for r in &rows {
        csv.push_str(&format!(
            "{},{},{},{:.4},{:.4},{},{},{},{:.4}\n",
            r.map,
            r.furniture,
            r.graph.name(),
            r.score.recall,
            r.score.precision,
            r.score.truth_rooms,
            r.score.found_rooms,
            r.doors,
            r.seconds
        ));
    }
    out.write("rooms.md", table.as_bytes())?;
    out.write("rooms.csv", csv.as_bytes())?;
    print!("{table}");
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

/// With `mapping.rooms`: the rooms of a run's or replay's final map (its artefact holes
/// closed) written beside graph.json, and the graph with their room graph added.
pub fn rooms_beside(
    out: &OutDir,
    graph: &GraphJson,
    raster: Option<&LocalRaster>,
    settings: &RoomSettings,
) -> anyhow::Result<GraphJson> {
    let Some(raster) = raster else {
        return Ok(graph.clone());
    };
    let mut map =
        NavMap::of_cells(raster.frame, &raster.states()).context("rooms: the map's walls")?;
    map.close_artefact_holes();
    let rooms = segment_rooms(
        &map.free,
        &map.occupied,
        &map.frame,
        RoomGraph::Thinning,
        settings,
    )
    .context("room segmentation")?;
    let json = RoomsJson::of(&rooms);
    out.write("rooms.png", &label_png(&rooms).context("rooms.png")?)?;
    let mut text = serde_json::to_string_pretty(&json).context("rooms.json")?;
    text.push('\n');
    out.write("rooms.json", text.as_bytes())?;
    out.write(
        "rooms_overlay.png",
        &overlay_png(&rooms, &map.occupied).context("rooms_overlay.png")?,
    )?;
    let mut graph = graph.clone();
    json.add_to(&mut graph);
    Ok(graph)
}
