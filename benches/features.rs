//! Feature extraction: scans per second of the paper's extractor and of split-and-merge, on
//! LMS200 scans (361 beams at 0.5°) ray-cast in an L-shaped room, clean and with 5 mm noise.

use criterion::{BenchmarkId, Criterion, Throughput};
use rand::SeedableRng;
use rand_distr::Distribution;
use std::hint::black_box;
use thinmap::features::{Extractor, FeatureParams};
use thinmap::frame::LaserScan;
use thinmap::geom::Pose2;

const ROOM: [[f64; 2]; 6] = [
    [-2.0, -2.0],
    [6.0, -2.0],
    [6.0, 1.0],
    [2.0, 1.0],
    [2.0, 4.0],
    [-2.0, 4.0],
];

fn room_scan(world_from_laser: Pose2) -> LaserScan {
    let (start, step, max_range_m) = (-std::f64::consts::FRAC_PI_2, 0.5_f64.to_radians(), 8.192);
    let o = world_from_laser.translation();
    let ranges_m = (0..361)
        .map(|i| {
            let (sin, cos) = (world_from_laser.theta + start + i as f64 * step).sin_cos();
            (0..ROOM.len())
                .filter_map(|k| {
                    let (p, q) = (ROOM[k], ROOM[(k + 1) % ROOM.len()]);
                    let e = [q[0] - p[0], q[1] - p[1]];
                    let po = [p[0] - o[0], p[1] - o[1]];
                    let denom = cos * e[1] - sin * e[0];
                    let t = (po[0] * e[1] - po[1] * e[0]) / denom;
                    let s = (po[0] * sin - po[1] * cos) / denom;
                    (denom.abs() > 1e-12 && t > 0.0 && (0.0..=1.0).contains(&s)).then_some(t)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    LaserScan {
        start_angle_rad: start,
        angle_step_rad: step,
        max_range_m,
        ranges_m,
        robot_from_laser: Pose2::IDENTITY,
    }
}

pub fn benches(c: &mut Criterion) {
    let clean = room_scan(Pose2::new(0.0, -1.0, 0.3));
    let mut noisy = clean.clone();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    if let Ok(noise) = rand_distr::Normal::new(0.0, 0.005) {
        noisy
            .ranges_m
            .iter_mut()
            .for_each(|r| *r += noise.sample(&mut rng));
    }
    let params = FeatureParams::default();
    let mut group = c.benchmark_group("features");
    group.throughput(Throughput::Elements(1));
    for (name, extractor) in [
        ("paper", Extractor::Paper),
        ("split_merge", Extractor::SplitMerge),
    ] {
        for (variant, scan) in [("clean", &clean), ("noisy", &noisy)] {
            group.bench_with_input(
                BenchmarkId::new(name, format!("361 beams {variant}")),
                scan,
                |b, scan| b.iter(|| extractor.extract(black_box(scan), &params)),
            );
        }
    }
    group.finish();
}
