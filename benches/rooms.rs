//! The rooms stage on a shared floor plan (office_c, the slowest of the ten with furniture):
//! doors and rooms from the thinning graph, and from the grid GVD, its peer, side by side.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion};
use thinmap::io::grey::read_grey;
use thinmap::rooms::{segment_rooms, RoomGraph, RoomSettings};
use thinmap::study::{plan_cells, PLAN_RESOLUTION_M};

const PLANS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/rooms");

pub fn benches(c: &mut Criterion) {
    let path = PathBuf::from(PLANS).join("office_c_furnitures.png");
    let image = read_grey(&path).unwrap();
    let (frame, free, occupied) = plan_cells(&image, PLAN_RESOLUTION_M, &path).unwrap();
    let settings = RoomSettings::default();
    let mut group = c.benchmark_group("rooms");
    group.sample_size(10);
    for graph in [RoomGraph::Thinning, RoomGraph::GridGvd] {
        group.bench_function(BenchmarkId::new(graph.name(), "office_c_furnitures"), |b| {
            b.iter(|| segment_rooms(black_box(&free), &occupied, &frame, graph, &settings).unwrap())
        });
    }
    group.finish();
}
