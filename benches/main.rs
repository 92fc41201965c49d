//! One criterion binary, a module per stage; sizes are `BenchmarkId`s, setup stays outside the
//! timed closures. `cargo bench` runs them all, `cargo bench -- thinning` one stage.

use criterion::{criterion_group, criterion_main};

mod carmen;
mod features;
mod grid;
mod mapping;
mod navigation;
mod render;
mod rooms;
mod sim;
mod thinning;
mod topology;
mod truth;

criterion_group!(
    benches,
    thinning::benches,
    topology::benches,
    sim::benches,
    grid::benches,
    features::benches,
    carmen::benches,
    mapping::benches,
    navigation::benches,
    render::benches,
    rooms::benches,
    truth::benches
);
criterion_main!(benches);
