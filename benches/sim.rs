//! The simulator: one scan's ray cast (with noise) and one physics step, in the office world.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion};
use thinmap::scenario::Scenario;
use thinmap::sim::Laser;

fn office() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/office.ron");
    Scenario::load(&path).expect("scenarios/office.ron loads")
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim");
    for beams in [181usize, 361] {
        let mut scenario = office();
        scenario.spec.laser.beams = beams;
        scenario.config.laser = Laser::try_from(&scenario.spec.laser).expect("valid laser");
        let mut sim = scenario.simulation().expect("office start is free");
        group.bench_with_input(BenchmarkId::new("scan_ray_cast", beams), &beams, |b, _| {
            b.iter(|| black_box(sim.scan_now()))
        });
    }
    let mut sim = office().simulation().expect("office start is free");
    group.bench_function("physics_step", |b| b.iter(|| sim.step()));
    group.finish();
}
