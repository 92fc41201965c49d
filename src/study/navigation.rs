//! The navigation study (`thinmap study navigation`): is the thinning graph "more efficient for
//! mobile robot navigation" than the GVG? Seeded start/goal pairs of drivable cells on every
//! map; each of the bench's four graphs plans a route between them, and grid A* (8
//! neighbours) and Lazy Theta* (any angle) on the same drivable cells give the optimum it is
//! measured against.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::RngExt;
use rayon::prelude::*;
use serde::Serialize;

use crate::geom::{CellState, RasterFrame};
use crate::grid::OccupancyGrid;
use crate::io::carmen_read::{CarmenError, CarmenReader, LogOptions};
use crate::io::map_server::{load_map_server, MapServerError};
use crate::mapping::{full_raster, MappingConfig, MappingSettingsError};
use crate::navigation::{
    GridSearch, GridSearchKind, NavGraph, NavMap, NavSpace, RouteError, RouteGraph,
};
use crate::sim::stream;
use crate::topology::Graph;
use crate::truth::{boundary_edges, ClaimSettings, TruthError};
use crate::world::{World, WorldError};

/// Where a map comes from: one table each in docs/findings.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MapKind {
    /// A world file's truth, rasterized.
    Simulated,
    /// A floor of `thinmap gen-world`, rasterized.
    Generated,
    /// A real map: a map_server image, or a log's grid at its corrected poses.
    Real,
}

impl MapKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Simulated => "simulated",
            Self::Generated => "generated",
            Self::Real => "real",
        }
    }
}

pub struct NavigationCase {
    pub name: String,
    pub kind: MapKind,
    pub map: NavMap,
}

pub struct NavigationStudy {
    pub cases: Vec<NavigationCase>,
    /// Start/goal pairs per map (default 500).
    pub pairs: usize,
    /// The robot's radius (m; default a Pioneer 2 DX's 0.25).
    pub radius_m: f64,
    pub seed: u64,
}

/// One graph on one map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NavigationRow {
    pub map: String,
    pub map_kind: MapKind,
    pub graph: NavGraph,
    pub pairs: usize,
    /// Pairs between which grid A* finds no path (a closed door, an island): not failures.
    pub unreachable: usize,
    /// Reachable pairs the graph gave a route for.
    pub found: usize,
    /// `found` over the reachable pairs (1 when none is reachable).
    pub success_rate: f64,
    /// Routes the graph gave between pairs grid A* says are not connected.
    pub false_routes: usize,
    /// Reachable pairs without a route, by why: an end that sees no drivable point of the graph
    /// (within the attach limit), or ends attached to parts the drivable edges do not join.
    pub unattached: usize,
    pub no_path: usize,
    /// Route length over grid A*'s (8 neighbours), mean over the routes found.
    pub ratio_astar_mean: f64,
    /// Route length over Lazy Theta*'s (any angle): mean and 95th percentile.
    pub ratio_theta_mean: f64,
    pub ratio_theta_p95: f64,
    /// The smallest clearance any route comes to, and the mean of each route's smallest (m).
    pub min_clearance_m: f64,
    pub mean_min_clearance_m: f64,
    /// Routes that come nearer an occupied cell than the robot's radius.
    pub below_radius: usize,
    /// Routes that run along a boundary edge, in part or whole, over the routes found.
    pub boundary_share: f64,
    /// Planning time per query on the graph (attach, A*, shortening), µs: median and p95.
    pub query_us_p50: f64,
    pub query_us_p95: f64,
    /// Grid A*'s time per reachable query on the same map in the same run, µs (median).
    pub astar_us_p50: f64,
    /// `astar_us_p50 / query_us_p50`.
    pub speedup_vs_astar: f64,
    pub nodes: usize,
    pub edges: usize,
    pub bytes: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum NavigationStudyError {
    #[error(transparent)]
    World(#[from] WorldError),
    #[error(transparent)]
    Map(#[from] MapServerError),
    #[error(transparent)]
    Log(#[from] CarmenError),
    #[error(transparent)]
    Truth(#[from] TruthError),
    #[error(transparent)]
    Mapping(#[from] MappingSettingsError),
    #[error("{}: no scan of the log mapped anything", path.display())]
    EmptyLog { path: PathBuf },
}

/// A pair and grid A*'s and Theta*'s answers (`None`: not connected).
struct Pair {
    from_m: [f64; 2],
    to_m: [f64; 2],
    optimum: Option<Optimum>,
}

#[derive(Clone, Copy)]
struct Optimum {
    astar_m: f64,
    theta_m: f64,
    astar_us: f64,
}

/// Every map's rows, a graph each of [`NavGraph::ALL`] (but the GVG where a map's walls make
/// none), in map order.
pub fn run_navigation_study(
    study: &NavigationStudy,
) -> Result<Vec<NavigationRow>, NavigationStudyError> {
    let per_case: Vec<Result<Vec<NavigationRow>, TruthError>> = study
        .cases
        .par_iter()
        .map(|case| case_rows(case, study))
        .collect();
    let mut rows = Vec::new();
    for case in per_case {
        rows.extend(case?);
    }
    Ok(rows)
}

fn case_rows(
    case: &NavigationCase,
    study: &NavigationStudy,
) -> Result<Vec<NavigationRow>, TruthError> {
    let map = &case.map;
    let space = NavSpace::new(map.frame, &map.free, &map.occupied, study.radius_m);
    let pairs = seeded_pairs(&space, study.pairs, study.seed, &case.name);
    let claims = ClaimSettings::default();
    let mut rows = Vec::new();
    for kind in NavGraph::ALL {
        let graph = match map.graph(kind, &claims, study.radius_m) {
            Ok(graph) => graph,
            // A map image's cells can make walls the exact Voronoi builder refuses.
            Err(_) if kind == NavGraph::Gvg => continue,
            Err(e) => return Err(e),
        };
        let boundary = boundary_edges(&graph, &claims);
        let routes = RouteGraph::of_graph(&graph, &boundary, &space, kind.through_cells());
        let mut row = score(case, kind, &routes, &space, &pairs);
        (row.edges, row.bytes) = (graph.edges.len(), graph_bytes(&graph));
        rows.push(row);
    }
    Ok(rows)
}

/// `count` pairs of drivable cells' centres, start and goal apart, drawn from a stream of its
/// own per map; each with grid A*'s and Theta*'s lengths where they are connected.
fn seeded_pairs(space: &NavSpace, count: usize, seed: u64, name: &str) -> Vec<Pair> {
    let cells: Vec<(usize, usize)> = space.drivable().iter_ones().collect();
    if cells.len() < 2 {
        return Vec::new();
    }
    let mut rng = stream(seed, &format!("navigation.pairs.{name}"));
    let mut search = GridSearch::new(space);
    let frame = space.frame();
    (0..count)
        .map(|_| {
            let a = cells[rng.random_range(0..cells.len())];
            let mut b = a;
            while b == a {
                b = cells[rng.random_range(0..cells.len())];
            }
            let started = Instant::now();
            let astar = search.shortest(GridSearchKind::AStar, a, b);
            let astar_us = started.elapsed().as_secs_f64() * 1e6;
            let optimum = astar.map(|astar| Optimum {
                astar_m: astar.length_m,
                theta_m: (search.shortest(GridSearchKind::ThetaStar, a, b))
                    .map_or(astar.length_m, |t| t.length_m),
                astar_us,
            });
            Pair {
                from_m: frame.cell_center_in_world(a.0, a.1),
                to_m: frame.cell_center_in_world(b.0, b.1),
                optimum,
            }
        })
        .collect()
}

fn score(
    case: &NavigationCase,
    kind: NavGraph,
    routes: &RouteGraph,
    space: &NavSpace,
    pairs: &[Pair],
) -> NavigationRow {
    let mut found = Vec::new();
    let (mut false_routes, mut query_us) = (0, Vec::new());
    let (mut unattached, mut no_path) = (0, 0);
    for pair in pairs {
        let started = Instant::now();
        let route = routes.plan(space, pair.from_m, pair.to_m);
        query_us.push(started.elapsed().as_secs_f64() * 1e6);
        match (route, pair.optimum) {
            (Ok(route), Some(optimum)) => found.push((route, optimum)),
            (Ok(_), None) => false_routes += 1,
            (Err(RouteError::NoPath), Some(_)) => no_path += 1,
            (Err(_), Some(_)) => unattached += 1,
            (Err(_), None) => {}
        }
    }
    let reachable = pairs.iter().filter(|p| p.optimum.is_some()).count();
    let ratio = |f: fn(&Optimum) -> f64| -> Vec<f64> {
        found
            .iter()
            .map(|(r, o)| r.length_m / f(o).max(space.frame().resolution_m))
            .collect()
    };
    let (to_astar, to_theta) = (ratio(|o| o.astar_m), ratio(|o| o.theta_m));
    let clearances: Vec<f64> = found.iter().map(|(r, _)| r.min_clearance_m).collect();
    let mut astar_us: Vec<f64> = pairs
        .iter()
        .filter_map(|p| p.optimum)
        .map(|o| o.astar_us)
        .collect();
    let (query_us_p50, astar_us_p50) = (quantile(&mut query_us, 0.5), quantile(&mut astar_us, 0.5));
    NavigationRow {
        map: case.name.clone(),
        map_kind: case.kind,
        graph: kind,
        pairs: pairs.len(),
        unreachable: pairs.len() - reachable,
        found: found.len(),
        success_rate: if reachable == 0 {
            1.0
        } else {
            found.len() as f64 / reachable as f64
        },
        false_routes,
        unattached,
        no_path,
        ratio_astar_mean: mean(&to_astar),
        ratio_theta_mean: mean(&to_theta),
        ratio_theta_p95: quantile(&mut to_theta.clone(), 0.95),
        min_clearance_m: clearances.iter().copied().fold(f64::INFINITY, f64::min),
        mean_min_clearance_m: mean(&clearances),
        below_radius: clearances.iter().filter(|&&c| c < space.radius_m()).count(),
        boundary_share: share(
            found.iter().filter(|(r, _)| r.uses_boundary_edge).count(),
            found.len(),
        ),
        query_us_p50,
        query_us_p95: quantile(&mut query_us, 0.95),
        astar_us_p50,
        speedup_vs_astar: astar_us_p50 / query_us_p50,
        nodes: routes.node_count(),
        edges: 0,
        bytes: 0,
    }
}

/// What a graph takes to store for routing: a node's position (16 bytes), an edge's two ends
/// and length (16) and its simplified polyline (16 a vertex), as graph.json and nav2 hold it.
fn graph_bytes(graph: &Graph) -> usize {
    let vertices: usize = graph.edges.iter().map(|e| e.polyline_m.len()).sum();
    16 * (graph.nodes.len() + graph.edges.len() + vertices)
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

fn share(part: usize, whole: usize) -> f64 {
    part as f64 / whole.max(1) as f64
}

/// The `q` quantile by the nearest rank (NaN for no value).
fn quantile(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len());
    values[rank - 1]
}

/// A world file's case.
pub fn world_case(path: &Path, cell_m: f64) -> Result<NavigationCase, NavigationStudyError> {
    let world = World::load(path)?;
    Ok(world_case_of(
        &stem(path),
        MapKind::Simulated,
        &world,
        cell_m,
    ))
}

/// A world's case (a generated floor's: the CLI builds it, as `gen` sits beside this module).
pub fn world_case_of(name: &str, kind: MapKind, world: &World, cell_m: f64) -> NavigationCase {
    NavigationCase {
        name: name.to_owned(),
        kind,
        map: NavMap::of_world(world, cell_m),
    }
}

/// A map_server map's case, its artefact holes closed ([`NavMap::close_artefact_holes`]).
pub fn map_server_case(path: &Path) -> Result<NavigationCase, NavigationStudyError> {
    let map = load_map_server(path)?;
    Ok(NavigationCase {
        name: stem(path),
        kind: MapKind::Real,
        map: closed_map(map.frame, &map.cells)?,
    })
}

/// A log's grid at its logged (corrected) poses, every scan inserted with a replay's default
/// settings, its artefact holes closed ([`NavMap::close_artefact_holes`]).
pub fn log_case(path: &Path) -> Result<NavigationCase, NavigationStudyError> {
    let config = MappingConfig::try_from(crate::replay::default_mapping_settings())?;
    let mut grid_config = config.grid.clone();
    grid_config.evict_far_windows = false;
    let mut grid = OccupancyGrid::new(grid_config);
    let options = LogOptions::default();
    for frame in CarmenReader::open(path, options)? {
        let frame = frame?;
        grid.insert_scan(&options.poses.world_from_robot(&frame), &frame.scan);
    }
    let raster = full_raster(&grid).ok_or_else(|| NavigationStudyError::EmptyLog {
        path: path.to_owned(),
    })?;
    Ok(NavigationCase {
        name: stem(path),
        kind: MapKind::Real,
        map: closed_map(raster.frame, &raster.states())?,
    })
}

fn closed_map(frame: RasterFrame, cells: &[CellState]) -> Result<NavMap, WorldError> {
    let mut map = NavMap::of_cells(frame, cells)?;
    map.close_artefact_holes();
    Ok(map)
}

fn stem(path: &Path) -> String {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    name.split('.').next().unwrap_or_default().to_owned()
}

/// One table per map kind: the figures of docs/findings.md.
pub fn navigation_markdown(rows: &[NavigationRow], study: &NavigationStudy) -> String {
    use std::fmt::Write as _;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} start/goal pairs of drivable cells per map (seed {}), robot radius {} m.\n",
        study.pairs, study.seed, study.radius_m
    );
    for kind in [MapKind::Simulated, MapKind::Generated, MapKind::Real] {
        let of_kind: Vec<&NavigationRow> = rows.iter().filter(|r| r.map_kind == kind).collect();
        if of_kind.is_empty() {
            continue;
        }
        let _ = writeln!(
            text,
            "**{} maps**\n\n| map | graph | success | unreachable | failed: unattached, no path | false routes | length / A* | length / Theta*: mean, p95 | min clearance m: least, mean | below radius | boundary-edge share | query µs: p50, p95 | grid A* µs p50 | speed-up | nodes | edges | KiB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
            kind.name()
        );
        for r in of_kind {
            let _ = writeln!(
                text,
                "| {} | {} | {:.3} ({}/{}) | {} | {}, {} | {} | {:.3} | {:.3}, {:.3} | {:.2}, {:.2} | {} | {:.3} | {:.1}, {:.1} | {:.0} | {:.0}× | {} | {} | {:.1} |",
                r.map,
                r.graph.name(),
                r.success_rate,
                r.found,
                r.pairs - r.unreachable,
                r.unreachable,
                r.unattached,
                r.no_path,
                r.false_routes,
                r.ratio_astar_mean,
                r.ratio_theta_mean,
                r.ratio_theta_p95,
                r.min_clearance_m,
                r.mean_min_clearance_m,
                r.below_radius,
                r.boundary_share,
                r.query_us_p50,
                r.query_us_p95,
                r.astar_us_p50,
                r.speedup_vs_astar,
                r.nodes,
                r.edges,
                r.bytes as f64 / 1024.0,
            );
        }
        text.push('\n');
    }
    text
}

/// One line per row, the fields of [`NavigationRow`] in order.
pub fn navigation_csv(rows: &[NavigationRow]) -> String {
    use std::fmt::Write as _;
    let mut text = String::from(
        "map,map_kind,graph,pairs,unreachable,found,success_rate,false_routes,unattached,no_path,ratio_astar_mean,ratio_theta_mean,ratio_theta_p95,min_clearance_m,mean_min_clearance_m,below_radius,boundary_share,query_us_p50,query_us_p95,astar_us_p50,speedup_vs_astar,nodes,edges,bytes\n",
    );
    for r in rows {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{:.4},{},{},{},{:.4},{:.4},{:.4},{:.3},{:.3},{},{:.4},{:.2},{:.2},{:.1},{:.1},{},{},{}",
            r.map,
            r.map_kind.name(),
            r.graph.name(),
            r.pairs,
            r.unreachable,
            r.found,
            r.success_rate,
            r.false_routes,
            r.unattached,
            r.no_path,
            r.ratio_astar_mean,
            r.ratio_theta_mean,
            r.ratio_theta_p95,
            r.min_clearance_m,
            r.mean_min_clearance_m,
            r.below_radius,
            r.boundary_share,
            r.query_us_p50,
            r.query_us_p95,
            r.astar_us_p50,
            r.speedup_vs_astar,
            r.nodes,
            r.edges,
            r.bytes
        );
    }
    text
}
