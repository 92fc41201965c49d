//! Route queries on the large floor (worlds/large_floor.ron at 0.1 m): a route on each graph
//! against grid A* (the peer: ≥ 100× faster) and Lazy Theta*, over the same 64 seeded
//! pairs of drivable cells. The graphs and the grid's scratch space are built outside the
//! timed closures.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion};
use thinmap::navigation::{
    GridSearch, GridSearchKind, NavGraph, NavMap, NavSpace, RouteGraph, PIONEER_RADIUS_M,
};
use thinmap::truth::{boundary_edges, ClaimSettings};
use thinmap::world::World;

const PAIRS: usize = 64;

pub fn benches(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/large_floor.ron");
    let world = World::load(&path).expect("the large floor loads");
    let map = NavMap::of_world(&world, 0.1);
    let space = NavSpace::new(map.frame, &map.free, &map.occupied, PIONEER_RADIUS_M);
    let mut grid = GridSearch::new(&space);
    // Pairs every 97th drivable cell apart, start and goal connected: no random crate here.
    let cells: Vec<(usize, usize)> = space.drivable().iter_ones().collect();
    let pairs: Vec<((usize, usize), (usize, usize))> = (0..)
        .map(|k: usize| {
            (
                cells[(k * 7919) % cells.len()],
                cells[(k * 104_729 + 97) % cells.len()],
            )
        })
        .filter(|&(a, b)| a != b && grid.connected(a, b))
        .take(PAIRS)
        .collect();
    let at = |cell: (usize, usize)| map.frame.cell_center_in_world(cell.0, cell.1);
    let claims = ClaimSettings::default();
    let mut group = c.benchmark_group("navigation");
    for kind in NavGraph::ALL {
        let graph = map
            .graph(kind, &claims, PIONEER_RADIUS_M)
            .expect("the graph");
        let routes = RouteGraph::of_graph(
            &graph,
            &boundary_edges(&graph, &claims),
            &space,
            kind.through_cells(),
        );
        group.bench_function(BenchmarkId::new("route_64_queries", kind.name()), |b| {
            b.iter(|| {
                for &(a, z) in &pairs {
                    black_box(routes.plan(&space, at(a), at(z)).ok());
                }
            })
        });
    }
    for (name, search) in [
        ("grid_astar", GridSearchKind::AStar),
        ("theta_star", GridSearchKind::ThetaStar),
    ] {
        group.sample_size(10);
        group.bench_function(BenchmarkId::new("route_64_queries", name), |b| {
            b.iter(|| {
                for &(a, z) in &pairs {
                    black_box(grid.shortest(search, a, z));
                }
            })
        });
    }
    group.finish();
}
