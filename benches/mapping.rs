//! Mapping: one full per-scan step (insert + thin + graph + merge) in a 40 m × 30 m floor of six
//! blocks and 2 m corridors, 361 beams of 8 m, 0.1 m cells, after a tour has built the map.
//! Also prints the per-scan p50 / p99 of one whole tour, the figure the report gives; then the
//! stages of one scan apart: `mapping/local_thin_and_graph` and `mapping/merge` (scan insertion
//! alone is `grid/insert_scan`). Then a real log at the default 20 m range:
//! `mapping/intel_scan_step/{forget,states}`, the per-scan step on the first 200 scans of the
//! Intel log (the repository's fixture) under each way of evicting far windows.

use criterion::{BatchSize, Criterion};
use thinmap::frame::{LaserScan, SensorFrame};
use thinmap::geom::Pose2;
use thinmap::grid::EvictedCells;
use thinmap::io::carmen_read::{CarmenReader, LogOptions};
use thinmap::mapping::{Mapper, MappingConfig, MappingSettings, ScanTiming};
use thinmap::replay::default_mapping_settings;

fn walls() -> Vec<[[f64; 2]; 2]> {
    let mut walls = Vec::new();
    let mut rect = |min: [f64; 2], max: [f64; 2]| {
        let c = [min, [max[0], min[1]], max, [min[0], max[1]]];
        for i in 0..4 {
            walls.push([c[i], c[(i + 1) % 4]]);
        }
    };
    rect([0.0, 0.0], [40.0, 30.0]);
    for (x0, x1) in [(2.0, 12.0), (14.0, 26.0), (28.0, 38.0)] {
        for (y0, y1) in [(2.0, 14.0), (16.0, 28.0)] {
            rect([x0, y0], [x1, y1]);
        }
    }
    walls
}

fn scan(walls: &[[[f64; 2]; 2]], pose: Pose2) -> LaserScan {
    let (start_angle_rad, angle_step_rad) =
        (-std::f64::consts::FRAC_PI_2, std::f64::consts::PI / 360.0);
    let ranges_m = (0..361)
        .map(|i| {
            let (sin, cos) = (pose.theta + start_angle_rad + i as f64 * angle_step_rad).sin_cos();
            let mut best = f64::INFINITY;
            for [a, b] in walls {
                let e = [b[0] - a[0], b[1] - a[1]];
                let denom = cos * e[1] - sin * e[0];
                if denom.abs() < 1e-12 {
                    continue;
                }
                let w = [a[0] - pose.x, a[1] - pose.y];
                let t = (w[0] * e[1] - w[1] * e[0]) / denom;
                let s = (w[0] * sin - w[1] * cos) / denom;
                if t > 1e-9 && (0.0..=1.0).contains(&s) {
                    best = best.min(t);
                }
            }
            if best < 8.0 {
                best
            } else {
                f64::INFINITY
            }
        })
        .collect();
    LaserScan {
        start_angle_rad,
        angle_step_rad,
        max_range_m: 8.0,
        ranges_m,
        robot_from_laser: Pose2::IDENTITY,
    }
}

/// Scans every 0.1 m round the outer corridor and through the middle ones.
fn tour() -> Vec<SensorFrame> {
    let walls = walls();
    let waypoints: [[f64; 2]; 10] = [
        [1.0, 1.0],
        [39.0, 1.0],
        [39.0, 29.0],
        [1.0, 29.0],
        [1.0, 15.0],
        [39.0, 15.0],
        [27.0, 15.0],
        [27.0, 1.0],
        [13.0, 1.0],
        [13.0, 29.0],
    ];
    let mut frames = Vec::new();
    for leg in waypoints.windows(2) {
        let (a, b) = (leg[0], leg[1]);
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        let heading = (b[1] - a[1]).atan2(b[0] - a[0]);
        let steps = (length / 0.1).ceil() as usize;
        for k in 0..steps {
            let t = k as f64 / steps as f64;
            let pose = Pose2::new(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), heading);
            frames.push(SensorFrame {
                time_s: frames.len() as f64 * 0.1,
                time_decimals: 6,
                scan_odom: None,
                scan: scan(&walls, pose),
                odom: pose,
                truth: Some(pose),
                corrected: None,
            });
        }
    }
    frames
}

fn config() -> MappingConfig {
    MappingConfig::try_from(MappingSettings::default()).expect("default settings are valid")
}

pub fn benches(c: &mut Criterion) {
    let frames = tour();
    let truth = |f: &SensorFrame| f.truth.unwrap_or(f.odom);
    let mut mapper = Mapper::new(config());
    let (mut thin, mut graph, mut merge) = (0.0, 0.0, 0.0);
    for frame in &frames {
        let stats = mapper.process(frame, truth(frame));
        thin += stats.thin_time.as_secs_f64();
        graph += stats.graph_time.as_secs_f64();
        merge += stats.merge_time.as_secs_f64();
    }
    let timing = ScanTiming::of(mapper.scan_times());
    let tenth = mapper.scan_times().len() / 10;
    let (first, last) = (
        ScanTiming::of(&mapper.scan_times()[..tenth]),
        ScanTiming::of(&mapper.scan_times()[mapper.scan_times().len() - tenth..]),
    );
    eprintln!(
        "mapping tour as the map grows: p50 {:.3} ms over the first tenth, {:.3} ms over the last",
        first.per_scan_ms_p50, last.per_scan_ms_p50
    );
    let n = frames.len() as f64;
    eprintln!(
        "mapping tour: {} scans, per scan p50 {:.3} ms, p99 {:.3} ms; mean thin {:.3} ms, \
         graph {:.3} ms, merge {:.3} ms; {:?}",
        timing.scans,
        timing.per_scan_ms_p50,
        timing.per_scan_ms_p99,
        thin / n * 1e3,
        graph / n * 1e3,
        merge / n * 1e3,
        mapper.memory(),
    );
    // A second lap over the finished map: the steady state the bench below times.
    let first_lap = mapper.scan_times().len();
    for frame in &frames {
        mapper.process(frame, truth(frame));
    }
    let second = ScanTiming::of(&mapper.scan_times()[first_lap..]);
    eprintln!(
        "mapping second lap: per scan p50 {:.3} ms, p99 {:.3} ms",
        second.per_scan_ms_p50, second.per_scan_ms_p99
    );
    // The machine may be shared: each step of a third lap runs on three copies of the state and
    // keeps the fastest, which drops the time the step spent waiting for a core.
    let mut fastest = Vec::with_capacity(frames.len());
    for frame in &frames {
        let mut best = std::time::Duration::MAX;
        for _ in 0..3 {
            let mut copy = mapper.clone();
            best = best.min(copy.process(frame, truth(frame)).total_time());
        }
        fastest.push(best);
        mapper.process(frame, truth(frame));
    }
    let fast = ScanTiming::of(&fastest);
    eprintln!(
        "mapping third lap, fastest of 3 per step: per scan p50 {:.3} ms, p99 {:.3} ms",
        fast.per_scan_ms_p50, fast.per_scan_ms_p99
    );
    let mut group = c.benchmark_group("mapping");
    let mut next = 0;
    group.bench_function("scan_step", |b| {
        b.iter(|| {
            let frame = &frames[next % frames.len()];
            next += 1;
            mapper.process(frame, truth(frame))
        });
    });
    // The stages apart, on one scan of the finished map: thinning the region and patching the
    // skeleton over it (no change to the map, so it repeats), then the merge on a fresh copy of
    // the map each time (the copy is setup, outside the timing).
    let frame = &frames[frames.len() / 2];
    let mut staged = mapper.clone();
    let mut stats = staged.insert_stage(frame, truth(frame));
    let touched = stats.insert.touched.expect("the scan touches the grid");
    group.bench_function("local_thin_and_graph", |b| {
        b.iter(|| {
            staged
                .local_patch(touched, &mut stats)
                .expect("region in bounds")
        });
    });
    let patch = staged
        .local_patch(touched, &mut stats)
        .expect("region in bounds");
    group.bench_function("merge", |b| {
        b.iter_batched(
            || staged.clone(),
            |mut copy| {
                copy.merge_patch(&patch, &mut stats);
                copy
            },
            BatchSize::LargeInput,
        );
    });
    intel_scan_steps(&mut group);
    group.finish();
}

/// The first 200 scans of the Intel log at their logged poses.
fn intel_frames() -> Vec<(SensorFrame, Pose2)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/carmen/intel_first_200.log.gz"
    );
    let options = LogOptions::default();
    let reader =
        CarmenReader::open(std::path::Path::new(path), options).expect("the fixture opens");
    reader
        .map(|frame| {
            let frame = frame.expect("the fixture reads");
            let pose = options.poses.world_from_robot(&frame);
            (frame, pose)
        })
        .collect()
}

/// The per-scan step at the replay's default 20 m range, on a map of the log's first 100 scans,
/// cycling over the next 100, with far windows' cells kept run-length coded (the default),
/// forgotten (the paper's way) or kept as states.
fn intel_scan_steps(group: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>) {
    let frames = intel_frames();
    let (built, timed) = frames.split_at(frames.len() / 2);
    for (name, evicted) in [
        ("run_length", EvictedCells::RunLength),
        ("forget", EvictedCells::Forget),
        ("states", EvictedCells::States),
    ] {
        let mut settings = default_mapping_settings();
        settings.grid.evicted_cells = evicted;
        let mut mapper = Mapper::new(MappingConfig::try_from(settings).expect("valid settings"));
        for (frame, pose) in built {
            mapper.process(frame, *pose);
        }
        let mut next = 0;
        group.bench_function(format!("intel_scan_step/{name}"), |b| {
            b.iter(|| {
                let (frame, pose) = &timed[next % timed.len()];
                next += 1;
                mapper.process(frame, *pose)
            });
        });
    }
}
