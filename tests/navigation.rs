//! Routes on the graph, the navigation study's counts, and graph.geojson read by a parser that
//! is not ours (the `geojson` crate), against the rules of nav2's GeoJSON graph loader.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use geojson::{GeoJson, Value as Geometry};
use proptest::prelude::*;
use serde_json::Value;
use thinmap::navigation::{GridSearch, GridSearchKind, NavGraph, NavMap, NavSpace, RouteGraph};
use thinmap::study::{log_case, run_navigation_study, MapKind, NavigationCase, NavigationStudy};
use thinmap::thinning::BitGrid;
use thinmap::topology::Graph;
use thinmap::truth::{boundary_edges, ClaimSettings};
use thinmap::world::World;

const CELL_M: f64 = 0.1;
const RADIUS_M: f64 = 0.25;

use crate::world_of as world;

/// Two 5 m × 4 m rooms side by side; the wall between them has a 1 m door at y 1.5 to 2.5,
/// or none when `closed`.
fn two_rooms(closed: bool) -> World {
    let middle = match closed {
        true => "(points: [(5, 0), (5, 4)])".to_owned(),
        false => "(points: [(5, 0), (5, 1.5)]), (points: [(5, 2.5), (5, 4)])".to_owned(),
    };
    world(&format!(
        "(walls: [(points: [(0, 0), (10, 0), (10, 4), (0, 4)], thickness: 0.2, closed: true), {middle}])"
    ))
}

fn planner(map: &NavMap, kind: NavGraph) -> (NavSpace, RouteGraph, Graph) {
    let space = NavSpace::new(map.frame, &map.free, &map.occupied, RADIUS_M);
    let claims = ClaimSettings::default();
    let graph = map
        .graph(kind, &claims, RADIUS_M)
        .expect("the graph is drawn");
    let boundary = boundary_edges(&graph, &claims);
    let routes = RouteGraph::of_graph(&graph, &boundary, &space, kind.through_cells());
    (space, routes, graph)
}

#[test]
fn a_route_down_a_corridor_is_its_centre_line_within_a_cell() {
    // 12 m × 2 m: the centre line is y = 1.
    let corridor = world(
        "(walls: [(points: [(0, 0), (12, 0), (12, 2), (0, 2)], thickness: 0.2, closed: true)])",
    );
    let map = NavMap::of_world(&corridor, CELL_M);
    for kind in [
        NavGraph::Thinning,
        NavGraph::Pruned,
        NavGraph::Gvg,
        NavGraph::GridGvd,
    ] {
        let (space, routes, _) = planner(&map, kind);
        let route = routes
            .plan(&space, [1.5, 1.0], [10.5, 1.0])
            .expect("a route");
        for pair in route.polyline_m.windows(2) {
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                let y = pair[0][1] + (pair[1][1] - pair[0][1]) * t;
                assert!(
                    (y - 1.0).abs() <= CELL_M,
                    "{kind:?}: y = {y} off the centre line"
                );
            }
        }
        assert!(
            (route.length_m - 9.0).abs() <= CELL_M,
            "{kind:?}: {} m",
            route.length_m
        );
        // Along the graph too: the skeleton is the centre line, and the route follows it.
        assert!(
            (route.graph_length_m - 9.0).abs() <= 2.0 * CELL_M,
            "{kind:?}"
        );
        assert!(
            route.min_clearance_m >= 0.9,
            "{kind:?}: {}",
            route.min_clearance_m
        );
    }
}

#[test]
fn a_route_round_a_corner_is_shorter_than_the_graph_and_keeps_the_radius_clear() {
    let l_corridor = world(
        "(walls: [(points: [(0, 0), (8, 0), (8, 8), (6, 8), (6, 2), (0, 2)], thickness: 0.2, closed: true)])",
    );
    let map = NavMap::of_world(&l_corridor, CELL_M);
    let (space, routes, _) = planner(&map, NavGraph::Thinning);
    let route = routes
        .plan(&space, [1.0, 1.0], [7.0, 7.0])
        .expect("a route");
    let direct = (6.0f64).hypot(6.0);
    assert!(
        route.length_m < route.graph_length_m,
        "the shortcut cuts the junction"
    );
    assert!(
        route.length_m > direct,
        "the wall is in the way of the straight line"
    );
    assert!(route.min_clearance_m >= RADIUS_M);
    for pair in route.polyline_m.windows(2) {
        assert!(
            space.sees(pair[0], pair[1]),
            "every leg is drivable: {pair:?}"
        );
    }
    let mut grid = GridSearch::new(&space);
    let cell = |p: [f64; 2]| map.frame.cell_of_world(p).unwrap();
    let theta = grid
        .shortest(
            GridSearchKind::ThetaStar,
            cell([1.0, 1.0]),
            cell([7.0, 7.0]),
        )
        .unwrap();
    assert!(
        route.length_m <= 1.10 * theta.length_m,
        "{} vs {}",
        route.length_m,
        theta.length_m
    );
}

#[test]
fn grid_searches_on_an_empty_room_give_the_octile_and_the_straight_distance() {
    let room = world(
        "(walls: [(points: [(0, 0), (8, 0), (8, 6), (0, 6)], thickness: 0.2, closed: true)])",
    );
    let map = NavMap::of_world(&room, CELL_M);
    let space = NavSpace::new(map.frame, &map.free, &map.occupied, RADIUS_M);
    let mut grid = GridSearch::new(&space);
    let (a, b) = ([1.05, 1.05], [6.05, 3.05]);
    let cell = |p: [f64; 2]| map.frame.cell_of_world(p).unwrap();
    let astar = grid
        .shortest(GridSearchKind::AStar, cell(a), cell(b))
        .unwrap();
    let theta = grid
        .shortest(GridSearchKind::ThetaStar, cell(a), cell(b))
        .unwrap();
    let (dx, dy) = (5.0f64, 2.0f64);
    let octile = dx.max(dy) + (2f64.sqrt() - 1.0) * dx.min(dy);
    assert!((astar.length_m - octile).abs() < 1e-9, "{}", astar.length_m);
    assert!(
        (theta.length_m - dx.hypot(dy)).abs() < 1e-9,
        "{}",
        theta.length_m
    );
}

fn study_of(worlds: Vec<(&str, World)>, pairs: usize) -> NavigationStudy {
    NavigationStudy {
        cases: worlds
            .into_iter()
            .map(|(name, w)| NavigationCase {
                name: name.to_owned(),
                kind: MapKind::Simulated,
                map: NavMap::of_world(&w, CELL_M),
            })
            .collect(),
        pairs,
        radius_m: RADIUS_M,
        seed: 3,
    }
}

#[test]
fn a_closed_door_counts_its_pairs_unreachable_not_failed() {
    let study = study_of(
        vec![("open", two_rooms(false)), ("closed", two_rooms(true))],
        120,
    );
    let rows = run_navigation_study(&study).unwrap();
    let row = |map: &str, graph: NavGraph| {
        rows.iter()
            .find(|r| r.map == map && r.graph == graph)
            .unwrap_or_else(|| panic!("{map} {graph:?}"))
    };
    for graph in NavGraph::ALL {
        let (open, closed) = (row("open", graph), row("closed", graph));
        assert_eq!(open.unreachable, 0, "{graph:?}: the door joins the rooms");
        // About half the pairs have their ends in different rooms.
        assert!(
            closed.unreachable > 30 && closed.unreachable < 90,
            "{graph:?}: {}",
            closed.unreachable
        );
        assert_eq!(
            closed.false_routes, 0,
            "{graph:?}: no route through the wall"
        );
        assert_eq!(
            closed.found + closed.unattached + closed.no_path,
            closed.pairs - closed.unreachable
        );
        assert_eq!(
            closed.success_rate, 1.0,
            "{graph:?}: every reachable pair has its route"
        );
        assert_eq!(open.success_rate, 1.0, "{graph:?}");
    }
}

#[test]
fn the_study_on_simulated_worlds_meets_the_issues_bars_and_counts_boundary_edges() {
    let office = World::load(&repo("worlds/office.ron")).unwrap();
    let t = World::load(&repo("worlds/t_junction.ron")).unwrap();
    let study = study_of(vec![("office", office), ("t_junction", t)], 150);
    let rows = run_navigation_study(&study).unwrap();
    assert_eq!(rows.len(), 12, "six graphs on each world");
    for r in &rows {
        assert_eq!(
            r.below_radius, 0,
            "{} {:?}: routes keep the radius clear",
            r.map, r.graph
        );
        assert_eq!(r.false_routes, 0, "{} {:?}", r.map, r.graph);
        assert!(
            r.ratio_theta_mean >= 0.99,
            "{} {:?}: Theta* is near the optimum",
            r.map,
            r.graph
        );
        if matches!(
            r.graph,
            NavGraph::Pruned | NavGraph::PrunedGrown | NavGraph::ThinningDrivable
        ) {
            assert!(r.success_rate >= 0.99, "{}: {}", r.map, r.success_rate);
            assert!(
                r.ratio_theta_mean <= 1.10,
                "{}: {}",
                r.map,
                r.ratio_theta_mean
            );
        }
        // The paper's claim, on the true geometry: thinning has no boundary edge to use, the
        // GVG has one into every corner, and routes from rooms' corners take them.
        match r.graph {
            NavGraph::Thinning | NavGraph::Pruned | NavGraph::PrunedGrown => {
                assert_eq!(r.boundary_share, 0.0)
            }
            NavGraph::Gvg => assert!(r.boundary_share > 0.2, "{}: {}", r.map, r.boundary_share),
            NavGraph::GridGvd | NavGraph::ThinningDrivable => {}
        }
    }
}

#[test]
fn plain_thinning_hugs_a_one_cell_obstacle_and_the_grown_and_drivable_thinnings_do_not() {
    // A 4 m room with one occupied cell: a chair leg, a stray return.
    let mut art = String::new();
    for row in 0..40 {
        for col in 0..40 {
            let wall = row == 0 || col == 0 || row == 39 || col == 39;
            art.push(if wall || (row, col) == (20, 12) {
                '#'
            } else {
                '.'
            });
        }
        art.push('\n');
    }
    let free = BitGrid::from_ascii(&art, ".");
    let occupied = BitGrid::from_ascii(&art, "#");
    let frame = thinmap::geom::RasterFrame {
        width: 40,
        height: 40,
        resolution_m: CELL_M,
        origin_m: [0.0, 0.0],
    };
    let map = NavMap {
        frame,
        free,
        occupied: occupied.clone(),
        walls: World::from_occupancy(
            &frame,
            &(0..1600)
                .map(|i| occupied.get(i % 40, i / 40))
                .collect::<Vec<_>>(),
        )
        .unwrap(),
        gvg: Default::default(),
    };
    let claims = ClaimSettings::default();
    let plain = map.graph(NavGraph::Thinning, &claims, RADIUS_M).unwrap();
    assert_eq!(plain.cycle_rank(), 1, "a loop round the cell");
    // The loop is the ring of the cell's eight neighbours: a cell from it.
    let ring = plain
        .edges
        .iter()
        .find(|e| e.from == e.to)
        .expect("the loop");
    assert!(ring.length_m <= 8.0 * 1.5 * CELL_M, "{} m", ring.length_m);
    assert!(ring.min_clearance_m <= 1.5 * CELL_M);
    // Across the room past the cell: plain thinning has no route the robot fits.
    let (a, b) = ([0.8, 2.0], [3.2, 2.0]);
    let (space, routes, _) = planner(&map, NavGraph::Thinning);
    assert!(routes.plan(&space, a, b).is_err());
    for kind in [NavGraph::PrunedGrown, NavGraph::ThinningDrivable] {
        let graph = map.graph(kind, &claims, RADIUS_M).unwrap();
        assert_eq!(graph.cycle_rank(), 1, "{kind:?}: the same hole");
        // The cell stands 1.1 m from the wall beside it: the loop passes it about midway.
        let nearest = (graph.edges.iter().map(|e| e.min_clearance_m)).fold(f64::MAX, f64::min);
        assert!(nearest >= RADIUS_M, "{kind:?}: {nearest} m");
        let (space, routes, _) = planner(&map, kind);
        assert!(routes.plan(&space, a, b).is_ok(), "{kind:?}");
    }
}

#[test]
fn a_lone_cell_takes_its_four_neighbours_and_nothing_else_grows() {
    // Lone: (2, 2) by the wall, and (5, 3) and (6, 4), which touch only at a corner. Not lone:
    // the domino (3..=4, 6), the bar (9, 5..=6).
    let free = BitGrid::from_ascii(
        "
        ############
        #..........#
        #.#........#
        #....#.....#
        #.....#....#
        #........#.#
        #..##....#.#
        #..........#
        ############",
        ".",
    );
    let grown = thinmap::navigation::grow_point_obstacles(&free);
    let expected = BitGrid::from_ascii(
        "
        ############
        #.#........#
        ####.#.....#
        #.#.###....#
        #....###...#
        #.....#..#.#
        #..##....#.#
        #..........#
        ############",
        ".",
    );
    assert_eq!(grown.to_ascii('.', '#'), expected.to_ascii('.', '#'));
}

/// A 30 × 20 room whose one-cell border and `cells` are not free.
fn room_with_cells(cells: &[(usize, usize)]) -> BitGrid {
    BitGrid::from_fn(30, 20, |c, r| {
        c > 0 && r > 0 && c < 29 && r < 19 && !cells.contains(&(c, r))
    })
}

/// The loops of the thinning graph of `free`, a 30 × 20 raster of 10 cm cells.
fn loops_of(free: &BitGrid) -> usize {
    let frame = thinmap::geom::RasterFrame {
        width: 30,
        height: 20,
        resolution_m: CELL_M,
        origin_m: [0.0, 0.0],
    };
    thinmap::topology::graph_of_free_space(free, &BitGrid::new(30, 20), &frame)
        .graph
        .cycle_rank()
}

#[test]
fn two_lone_cells_three_apart_in_a_column_join_and_four_apart_keep_their_loops() {
    // The case proptest found (12-25): (5, 6) and (5, 9) grow into (5, 7) and (5, 8), which
    // touch, so their two loops become one; (8, 7) keeps its own.
    let loops = |cells: &[(usize, usize)]| {
        let free = room_with_cells(cells);
        let grown = thinmap::navigation::grow_point_obstacles(&free);
        (loops_of(&free), loops_of(&grown))
    };
    assert_eq!(loops(&[(8, 7), (5, 9), (5, 6)]), (3, 2));
    assert_eq!(loops(&[(8, 7), (5, 10), (5, 6)]), (3, 3));
}

#[test]
fn on_real_maps_grown_and_drivable_thinning_route_every_reachable_pair_and_plain_thinning_does_not()
{
    for (log, plain_below) in [
        ("data/intel/intel-corrected.log.gz", 0.95),
        ("data/fr079/freiburg-079-corrected.log.gz", 0.97),
    ] {
        let study = NavigationStudy {
            cases: vec![log_case(&crate::shared_path(log)).unwrap()],
            pairs: 150,
            radius_m: RADIUS_M,
            seed: 5,
        };
        let rows = run_navigation_study(&study).unwrap();
        let row = |graph| rows.iter().find(|r| r.graph == graph).unwrap();
        for graph in [NavGraph::PrunedGrown, NavGraph::ThinningDrivable] {
            assert!(
                row(graph).success_rate >= 0.99,
                "{log} {graph:?}: {}",
                row(graph).success_rate
            );
        }
        // Known failure (docs/findings.md, navigation): the loops plain thinning draws round the
        // map's lone cells hug them, so its edges there are narrower than the robot.
        for graph in [NavGraph::Thinning, NavGraph::Pruned] {
            assert!(
                row(graph).success_rate < plain_below,
                "fixed? {log} {graph:?} {}",
                row(graph).success_rate
            );
            assert!(row(graph).no_path > row(graph).unattached);
        }
        assert!(row(NavGraph::Gvg).success_rate >= 0.95);
    }
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn thinmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .expect("the thinmap binary runs")
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("output exists"))
        .expect("output is JSON")
}

/// graph.geojson against graph.json, read with the `geojson` crate, held to what nav2's
/// `GeoJsonGraphFileLoader` needs: Point nodes with `id` (and `frame`), LineString edges with
/// unsigned `id`, `startid`, `endid` naming nodes, `cost`; every id unique; metadata values
/// that are numbers or strings (it refuses null).
fn check_geojson(geojson_path: &Path, graph: &Value) {
    let text = std::fs::read_to_string(geojson_path).unwrap();
    let GeoJson::FeatureCollection(collection) = text.parse::<GeoJson>().expect("GeoJSON") else {
        panic!("not a FeatureCollection");
    };
    let nodes = graph["nodes"].as_array().unwrap();
    let edges = graph["edges"].as_array().unwrap();
    let mut ids = BTreeSet::new();
    let mut node_at = std::collections::BTreeMap::new();
    let (mut points, mut lines) = (0, Vec::new());
    for feature in &collection.features {
        let id = feature
            .property("id")
            .and_then(Value::as_u64)
            .expect("an unsigned id");
        assert!(ids.insert(id), "id {id} twice");
        match &feature.geometry.as_ref().expect("a geometry").value {
            Geometry::Point(xy) => {
                points += 1;
                assert_eq!(feature.property("frame"), Some(&Value::from("map")));
                node_at.insert(id, [xy[0], xy[1]]);
            }
            Geometry::LineString(line) => lines.push((feature.clone(), line.clone())),
            other => panic!("unexpected geometry {other:?}"),
        }
        if let Some(metadata) = feature.property("metadata") {
            for (key, value) in metadata.as_object().unwrap() {
                assert!(
                    value.is_number() || value.is_string(),
                    "metadata {key} = {value}"
                );
            }
        }
    }
    assert_eq!(points, nodes.len());
    assert_eq!(lines.len(), 2 * edges.len(), "one feature a direction");
    for node in nodes {
        let at = node_at[&node["id"].as_u64().unwrap()];
        assert_eq!(
            at,
            [node["x"].as_f64().unwrap(), node["y"].as_f64().unwrap()]
        );
    }
    for (feature, line) in &lines {
        let start = feature.property("startid").and_then(Value::as_u64).unwrap();
        let end = feature.property("endid").and_then(Value::as_u64).unwrap();
        assert_eq!(
            node_at[&start],
            [line[0][0], line[0][1]],
            "the line leaves its start node"
        );
        let last = line.last().unwrap();
        assert_eq!(
            node_at[&end],
            [last[0], last[1]],
            "and reaches its end node"
        );
        let cost = feature.property("cost").and_then(Value::as_f64).unwrap();
        assert!(
            edges.iter().any(|e| e["length_m"].as_f64() == Some(cost)
                && [e["from"].as_u64(), e["to"].as_u64()].contains(&Some(start))),
            "cost {cost} is an edge's length"
        );
    }
}

#[test]
fn a_runs_graph_geojson_is_its_graph_for_nav2_and_route_plans_on_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let run = thinmap(&[
        "run",
        repo("scenarios/occlusion.ron").to_str().unwrap(),
        "--duration",
        "8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.code().is_some_and(|c| c <= 1), "{run:?}");
    let graph = read_json(&out.join("graph.json"));
    crate::check_graph_schema(&graph).expect("a run's graph.json meets its schema");
    check_geojson(&out.join("graph.geojson"), &graph);

    let route_out = dir.path().join("route");
    let route = thinmap(&[
        "route",
        out.to_str().unwrap(),
        "--from",
        "2,2",
        "--to",
        "8,6",
        "--out",
        route_out.to_str().unwrap(),
    ]);
    assert!(
        route.status.success(),
        "{}",
        String::from_utf8_lossy(&route.stderr)
    );
    let json = read_json(&route_out.join("route.json"));
    let polyline = json["polyline"].as_array().unwrap();
    assert_eq!(polyline.first().unwrap(), &serde_json::json!([2.0, 2.0]));
    assert_eq!(polyline.last().unwrap(), &serde_json::json!([8.0, 6.0]));
    for key in [
        "length_m",
        "graph_length_m",
        "min_clearance_m",
        "planning_ms",
    ] {
        assert!(json[key].is_f64(), "{key}");
    }
    assert!(json["nodes_visited"].is_u64());
    assert!(json["min_clearance_m"].as_f64().unwrap() >= 0.25);
    assert!(route_out.join("route.png").exists());
}

#[test]
fn the_graph_commands_geojson_of_a_real_map_loads_as_nav2_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let (json, geojson) = (dir.path().join("g.json"), dir.path().join("g.geojson"));
    let map = crate::shared_path("data/tb3_sandbox.yaml");
    let out = thinmap(&[
        "graph",
        map.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--geojson",
        geojson.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    check_geojson(&geojson, &read_json(&json));
    // map.yaml's origin is the map frame's: the nodes lie inside the map's extent.
    for node in read_json(&json)["nodes"].as_array().unwrap() {
        let (x, y) = (node["x"].as_f64().unwrap(), node["y"].as_f64().unwrap());
        assert!(
            (-10.0..=9.2).contains(&x) && (-10.0..=9.2).contains(&y),
            "({x}, {y})"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// In a room with random boxes: a route is found only between cells grid A* connects, and
    /// every leg of it is drivable, so it never comes nearer a wall than the radius.
    #[test]
    fn routes_are_drivable_and_only_where_the_grid_connects(
        boxes in prop::collection::vec((1.0f64..9.0, 1.0f64..5.0, 0.3f64..1.5, 0.3f64..1.5), 0..6),
        ends in prop::collection::vec((0.5f64..9.5, 0.5f64..5.5, 0.5f64..9.5, 0.5f64..5.5), 8),
    ) {
        let boxes: Vec<String> = boxes
            .iter()
            .map(|(x, y, w, h)| format!("(center: ({x}, {y}), size: ({w}, {h}))"))
            .collect();
        let room = world(&format!(
            "(walls: [(points: [(0, 0), (10, 0), (10, 6), (0, 6)], thickness: 0.2, closed: true)], boxes: [{}])",
            boxes.join(", ")
        ));
        let map = NavMap::of_world(&room, CELL_M);
        let (space, routes, _) = planner(&map, NavGraph::Thinning);
        let grid = GridSearch::new(&space);
        for (ax, ay, bx, by) in ends {
            let (a, b) = ([ax, ay], [bx, by]);
            let Ok(route) = routes.plan(&space, a, b) else { continue };
            let (ca, cb) = (map.frame.cell_of_world(a).unwrap(), map.frame.cell_of_world(b).unwrap());
            prop_assert!(grid.connected(ca, cb), "a route between cells the grid does not connect");
            prop_assert!(route.min_clearance_m >= RADIUS_M);
            for pair in route.polyline_m.windows(2) {
                prop_assert!(space.sees(pair[0], pair[1]));
            }
            let straight = (a[0] - b[0]).hypot(a[1] - b[1]);
            prop_assert!(route.length_m >= straight - 1e-9);
            prop_assert!(route.polyline_m.first() == Some(&a) && route.polyline_m.last() == Some(&b));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Growing lone cells changes only their four neighbours, leaves no lone cell, and never
    /// adds a loop: it keeps each hole, or joins those whose grown cells touch (two lone cells
    /// at most three cells apart along rows and columns together, e.g. two free cells between
    /// them in a row).
    #[test]
    fn growing_lone_cells_keeps_every_hole_apart_from_joining_near_ones(
        cells in prop::collection::vec((1usize..29, 1usize..19), 0..25),
    ) {
        let free = room_with_cells(&cells);
        let grown = thinmap::navigation::grow_point_obstacles(&free);
        let non_free = |g: &BitGrid, c: usize, r: usize| !g.get_signed(c as isize, r as isize);
        let lone = |g: &BitGrid, c: usize, r: usize| {
            non_free(g, c, r)
                && ![(c.wrapping_sub(1), r), (c + 1, r), (c, r.wrapping_sub(1)), (c, r + 1)]
                    .iter()
                    .any(|&(x, y)| non_free(g, x, y))
        };
        for (c, r) in (0..20).flat_map(|r| (0..30).map(move |c| (c, r))) {
            prop_assert!(!lone(&grown, c, r), "({c}, {r}) is still lone");
            let next_to_lone = [(c.wrapping_sub(1), r), (c + 1, r), (c, r.wrapping_sub(1)), (c, r + 1)]
                .iter()
                .any(|&(x, y)| x < 30 && y < 20 && lone(&free, x, y));
            prop_assert_eq!(grown.get(c, r), free.get(c, r) && !next_to_lone, "({}, {})", c, r);
        }
        let (before, after) = (loops_of(&free), loops_of(&grown));
        prop_assert!(after <= before, "{before} loops became {after}");
        let far_apart = cells.iter().all(|&(c, r)| {
            cells.iter().all(|&(x, y)| (x, y) == (c, r) || x.abs_diff(c) + y.abs_diff(r) > 3)
                && (3..27).contains(&c)
                && (3..17).contains(&r)
        });
        if far_apart {
            prop_assert_eq!(after, before, "lone cells far apart keep their loops");
        }
    }
}
