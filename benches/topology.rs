//! The graph stage on golden skeletons: the exact distance transform, and skeleton → graph.

use std::path::Path;

use criterion::{BenchmarkId, Criterion};
use thinmap::geom::RasterFrame;
use thinmap::io::pgm::read_pgm;
use thinmap::thinning::BitGrid;
use thinmap::topology::{extract_graph, ClearanceMap};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/golden/thinning");

/// (obstacles, skeleton) of a golden case.
fn case(name: &str) -> (BitGrid, BitGrid) {
    let read = |ext: &str| {
        let path = Path::new(GOLDEN).join(format!("{name}.{ext}.pgm"));
        read_pgm(&path)
            .unwrap_or_else(|e| panic!("{e}"))
            .threshold(128)
    };
    let free = read("in");
    let obstacles = BitGrid::from_fn(free.width(), free.height(), |c, r| !free.get(c, r));
    (obstacles, read("zs"))
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("topology");
    for name in ["office_200", "office_1000"] {
        let (obstacles, skeleton) = case(name);
        let frame = RasterFrame {
            width: skeleton.width(),
            height: skeleton.height(),
            resolution_m: 0.1,
            origin_m: [0.0, 0.0],
        };
        group.bench_with_input(BenchmarkId::new("edt", name), &obstacles, |b, o| {
            b.iter(|| ClearanceMap::from_obstacles(o, 0.1))
        });
        let clearance = ClearanceMap::from_obstacles(&obstacles, 0.1);
        group.bench_with_input(BenchmarkId::new("extract", name), &skeleton, |b, s| {
            b.iter(|| extract_graph(s, &frame, &clearance))
        });
    }
    group.finish();
}
