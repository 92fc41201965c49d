//! `thinmap route MAP --from X,Y --to X,Y [--out DIR]`: a route on a map's topological graph
//! (route.json, route.png).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};
use serde::Serialize;
use thinmap::geom::{round_m, CellState, Pose2};
use thinmap::io::graph_json::read_graph_json;
use thinmap::io::map_server::{is_map_server_yaml, load_map_server};
use thinmap::navigation::{
    NavGraph, NavMap, NavSpace, Route, RouteError, RouteGraph, PIONEER_RADIUS_M,
};
use thinmap::render::{FigureLimits, GraphLayer, MapFigure, MapRaster};
use thinmap::truth::{boundary_edges, ClaimSettings};

use super::out_dir::OutDir;

#[derive(Debug, clap::Args)]
pub struct RouteArgs {
    /// A run's or replay's output folder (its graph.json, on its map.yaml), or a map_server
    /// YAML whose graph is thinned on the spot (its artefact holes closed; obstacles, however
    /// small, kept: the robot must go round them).
    map: PathBuf,
    /// The start, `X,Y` in the map frame (m).
    #[arg(long, value_name = "X,Y", value_parser = point_m, allow_hyphen_values = true)]
    from: [f64; 2],
    /// The goal, `X,Y` in the map frame (m).
    #[arg(long, value_name = "X,Y", value_parser = point_m, allow_hyphen_values = true)]
    to: [f64; 2],
    /// Output folder for route.json and route.png (default: out/<map name>_route).
    #[arg(long)]
    out: Option<PathBuf>,
    /// The graph to plan on: thinning (a folder's graph.json), pruned, pruned_grown (lone
    /// obstacle cells grown first), gvg, grid_gvd or thinning_drivable (the drivable cells
    /// thinned), drawn on the map.
    #[arg(long, default_value = "thinning", value_parser = ["thinning", "pruned", "pruned_grown", "gvg", "grid_gvd", "thinning_drivable"])]
    graph: String,
    /// The robot's radius, metres (default: 0.25, a Pioneer 2 DX).
    #[arg(long, value_name = "M", default_value_t = PIONEER_RADIUS_M, value_parser = super::study::positive_m)]
    robot_radius: f64,
}

/// route.json.
#[derive(Serialize)]
struct RouteJson {
    /// The route to drive, `[[x, y], ...]` (m).
    polyline: Vec<[f64; 2]>,
    length_m: f64,
    graph_length_m: f64,
    min_clearance_m: f64,
    nodes_visited: usize,
    planning_ms: f64,
    graph: &'static str,
    robot_radius_m: f64,
    /// Null where the graph's file does not mark boundary edges (a folder's graph.json).
    uses_boundary_edge: Option<bool>,
}

pub fn run(args: RouteArgs) -> anyhow::Result<ExitCode> {
    let kind = NavGraph::ALL
        .into_iter()
        .find(|k| k.name() == args.graph)
        .unwrap_or(NavGraph::Thinning);
    let (map, yaml) = load(&args.map)?;
    let space = NavSpace::new(map.frame, &map.free, &map.occupied, args.robot_radius);
    let folder_graph = (!is_map_server_yaml(&args.map) && kind == NavGraph::Thinning)
        .then(|| args.map.join("graph.json"));
    let routes = match &folder_graph {
        Some(path) => RouteGraph::of_graph_json(&read_graph_json(path)?, &space),
        None => {
            let claims = ClaimSettings::default();
            let graph = map
                .graph(kind, &claims, args.robot_radius)
                .with_context(|| {
                    format!("{}: cannot draw the {} graph", yaml.display(), kind.name())
                })?;
            let boundary = boundary_edges(&graph, &claims);
            RouteGraph::of_graph(&graph, &boundary, &space, kind.through_cells())
        }
    };
    let started = Instant::now();
    let planned = routes.plan(&space, args.from, args.to);
    let planning_ms = started.elapsed().as_secs_f64() * 1e3;
    let route = match planned {
        Ok(route) => route,
        Err(RouteError::NoPath) => {
            say!("no route: {}", RouteError::NoPath);
            return Ok(ExitCode::from(1));
        }
        Err(e) => {
            let flag = if e.end() == Some("start") {
                "--from"
            } else {
                "--to"
            };
            bail!("{flag}: {e} ({})", yaml.display());
        }
    };
    let out_path = args.out.clone().unwrap_or_else(|| default_out(&args.map));
    let out = OutDir::prepare(&out_path)?;
    let json = RouteJson {
        polyline: route.polyline_m.iter().map(|p| p.map(round_m)).collect(),
        length_m: round_m(route.length_m),
        graph_length_m: round_m(route.graph_length_m),
        min_clearance_m: round_m(route.min_clearance_m),
        nodes_visited: route.nodes_visited,
        planning_ms,
        graph: kind.name(),
        robot_radius_m: args.robot_radius,
        uses_boundary_edge: folder_graph.is_none().then_some(route.uses_boundary_edge),
    };
    let mut text = serde_json::to_string_pretty(&json).context("cannot encode the route")?;
    text.push('\n');
    out.write("route.json", text.as_bytes())?;
    let figure = route_figure(&map, &routes, &route, args.robot_radius);
    out.write("route.png", &figure.to_png(&FigureLimits::default())?)?;
    say!(
        "route: {:.2} m ({:.2} m along the graph), clearance ≥ {:.2} m, {} nodes visited, {:.3} ms",
        route.length_m,
        route.graph_length_m,
        route.min_clearance_m,
        route.nodes_visited,
        planning_ms
    );
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

/// The map and the YAML it came from: a folder's map.yaml, or the YAML itself.
fn load(input: &Path) -> anyhow::Result<(NavMap, PathBuf)> {
    let yaml = if input.is_dir() {
        let yaml = input.join("map.yaml");
        if !yaml.exists() {
            bail!(
                "{}: the folder has no map.yaml; give a run's or replay's output folder, or a map_server YAML",
                input.display()
            );
        }
        yaml
    } else if is_map_server_yaml(input) {
        input.to_owned()
    } else {
        bail!(
            "{}: expected a run's or replay's output folder, or a map_server YAML",
            input.display()
        );
    };
    let loaded = load_map_server(&yaml)?;
    let mut map = NavMap::of_cells(loaded.frame, &loaded.cells)
        .with_context(|| format!("{}: cannot read the map's walls", yaml.display()))?;
    map.close_artefact_holes();
    Ok((map, yaml))
}

fn default_out(map: &Path) -> PathBuf {
    let name = map
        .file_stem()
        .map_or_else(|| "map".to_owned(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(format!("{name}_route"))
}

/// The map, the graph and the route, the robot drawn at the start facing along it.
fn route_figure(map: &NavMap, routes: &RouteGraph, route: &Route, radius_m: f64) -> MapFigure {
    let cells = (0..map.frame.height)
        .flat_map(|row| (0..map.frame.width).map(move |col| (col, row)))
        .map(
            |(col, row)| match (map.occupied.get(col, row), map.free.get(col, row)) {
                (true, _) => CellState::Occupied,
                (false, true) => CellState::Free,
                (false, false) => CellState::Unknown,
            },
        )
        .collect();
    let heading = match route.polyline_m.as_slice() {
        [a, b, ..] => (b[1] - a[1]).atan2(b[0] - a[0]),
        _ => 0.0,
    };
    let start = route.polyline_m.first().copied().unwrap_or_default();
    MapFigure {
        title: format!(
            "route {:.1} m ({:.1} m along the graph)",
            route.length_m, route.graph_length_m
        ),
        raster: Some(MapRaster {
            frame: map.frame,
            cells,
        }),
        graph: GraphLayer {
            edges_m: routes.edge_polylines(),
            marks: Vec::new(),
        },
        trajectory_m: route.polyline_m.clone(),
        world_from_robot: Some(Pose2::new(start[0], start[1], heading)),
        robot_radius_m: radius_m,
        ..MapFigure::default()
    }
}

/// `X,Y` in metres.
fn point_m(text: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [x, y] => match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok([x, y]),
            _ => Err(format!("{text:?}: expected X,Y in metres, e.g. 2.5,3")),
        },
        _ => Err(format!("{text:?}: expected X,Y in metres, e.g. 2.5,3")),
    }
}
