//! Truth baselines and claim metrics: the exact GVG of a room-sized world (walls, boxes, a
//! pillar), the grid GVD of office_200, and the claim counts and indent pruning on both, raw
//! and pruned side by side.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion};
use thinmap::geom::RasterFrame;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::BitGrid;
use thinmap::truth::{grid_gvd, prune_indent_branches, ClaimCounts, ClaimSettings, GvgSettings};
use thinmap::world::{Solid, SolidKind, World};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/golden/thinning");

/// A 12 m × 8 m room with a partition, three boxes and a round pillar.
fn room_world() -> World {
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        let ring = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        Solid::polygon(String::new(), SolidKind::Wall, ring)
    };
    let solids = vec![
        rect(-0.2, -0.2, 12.2, 0.0),
        rect(-0.2, 8.0, 12.2, 8.2),
        rect(-0.2, 0.0, 0.0, 8.0),
        rect(12.0, 0.0, 12.2, 8.0),
        rect(6.0, 0.0, 6.1, 5.0),
        Solid::rectangle(String::new(), SolidKind::Box, [2.5, 5.5], [1.2, 0.6], 0.4),
        Solid::rectangle(String::new(), SolidKind::Box, [9.0, 2.0], [0.8, 0.8], 0.0),
        Solid::rectangle(String::new(), SolidKind::Box, [3.0, 1.5], [0.5, 1.5], -0.2),
        Solid::circle(String::new(), [9.0, 6.0], 0.3),
    ];
    World::new(PathBuf::from("bench room"), solids, Vec::new())
}

pub fn benches(c: &mut Criterion) {
    let settings = ClaimSettings::default();
    let world = room_world();
    let frame = RasterFrame {
        width: 248,
        height: 168,
        resolution_m: 0.05,
        origin_m: [-0.2, -0.2],
    };
    let mut group = c.benchmark_group("truth");
    group.bench_function(BenchmarkId::new("gvg", "room_12x8m"), |b| {
        b.iter(|| {
            world
                .gvg(black_box(&frame), &GvgSettings::default())
                .unwrap()
        })
    });
    let free = read_pgm(&PathBuf::from(GOLDEN).join("office_200.in.pgm"))
        .unwrap()
        .threshold(128);
    let obstacles = BitGrid::from_fn(free.width(), free.height(), |c, r| !free.get(c, r));
    let office = RasterFrame {
        width: free.width(),
        height: free.height(),
        resolution_m: 0.05,
        origin_m: [0.0, 0.0],
    };
    group.bench_function(BenchmarkId::new("grid_gvd", "office_200"), |b| {
        b.iter(|| grid_gvd(black_box(&obstacles), &office).unwrap())
    });
    let gvg = world.gvg(&frame, &GvgSettings::default()).unwrap();
    let gvd = grid_gvd(&obstacles, &office).unwrap().graph;
    for (name, graph) in [("gvg_room", &gvg), ("grid_gvd_office_200", &gvd)] {
        let pruned = prune_indent_branches(graph, &settings, None).unwrap();
        let (raw, after) = (
            ClaimCounts::of(graph, &settings, None).unwrap(),
            ClaimCounts::of(&pruned, &settings, None).unwrap(),
        );
        println!("{name}: raw {raw:?}\n{name}: pruned {after:?}");
        group.bench_function(BenchmarkId::new("claims", name), |b| {
            b.iter(|| ClaimCounts::of(black_box(graph), &settings, None).unwrap())
        });
        group.bench_function(BenchmarkId::new("prune", name), |b| {
            b.iter(|| prune_indent_branches(black_box(graph), &settings, None).unwrap())
        });
    }
    group.finish();
}
