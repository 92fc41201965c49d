//! Grid: scan insertion (the per-scan budget is 1 ms for insertion, thinning and graph together),
//! extraction of the local region handed to thinning, and what keeping evicted cells costs.

use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion};
use thinmap::frame::LaserScan;
use thinmap::geom::Pose2;
use thinmap::grid::{
    close_holes, open, CellIndex, CellRect, EvictedCells, GridConfig, GridSettings, OccupancyGrid,
};
use thinmap::mapping::HoleSettings;

/// An LMS200 scan: `beams` over 180°, every return at `range_m` (the longest walk per beam).
fn scan(beams: usize, range_m: f64) -> LaserScan {
    let step = PI / (beams - 1) as f64;
    LaserScan {
        start_angle_rad: -FRAC_PI_2,
        angle_step_rad: step,
        max_range_m: 8.192,
        ranges_m: (0..beams)
            .map(|i| range_m - 0.01 * (i % 7) as f64)
            .collect(),
        robot_from_laser: Pose2::IDENTITY,
    }
}

fn grid() -> OccupancyGrid {
    let config = GridConfig::try_from(GridSettings::default()).expect("default settings are valid");
    OccupancyGrid::new(config)
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("grid/insert_scan");
    // The robot near a corner of four windows, so beams cross seams.
    let pose = Pose2::new(9.93, 10.07, 0.4);
    for (beams, range_m) in [(181, 7.99), (361, 4.0), (361, 7.99)] {
        let laser = scan(beams, range_m);
        let mut grid = grid();
        grid.insert_scan(&pose, &laser);
        group.bench_with_input(
            BenchmarkId::new(format!("{beams}_beams"), format!("{range_m}m")),
            &laser,
            |b, laser| b.iter(|| black_box(grid.insert_scan(black_box(&pose), laser))),
        );
    }
    group.finish();

    let mut group = c.benchmark_group("grid/region");
    let mut grid = grid();
    for turn in 0..8 {
        let pose = Pose2::new(9.93, 10.07, turn as f64 * PI / 4.0);
        grid.insert_scan(&pose, &scan(361, 7.99));
    }
    let centre = grid.geometry().cell_of_point([9.93, 10.07]);
    for side in [100i64, 200, 400] {
        let min = CellIndex::new(centre.x - side / 2, centre.y - side / 2);
        let max = CellIndex::new(min.x + side - 1, min.y + side - 1);
        group.bench_with_input(
            BenchmarkId::from_parameter(side),
            &(min, max),
            |b, &(min, max)| b.iter(|| black_box(grid.region(min, max))),
        );
    }
    group.finish();

    // The optional opening of free space before thinning, beside the hole closing every region
    // runs (its peer), on the same rasters.
    let mut group = c.benchmark_group("grid/free_space_stages");
    for side in [200i64, 400] {
        let min = CellIndex::new(centre.x - side / 2, centre.y - side / 2);
        let max = CellIndex::new(min.x + side - 1, min.y + side - 1);
        let raster = grid.region(min, max).expect("a region within the limit");
        group.bench_with_input(
            BenchmarkId::new("open_free_space", side),
            &raster,
            |b, r| b.iter(|| black_box(open(&r.free, 1))),
        );
        let limits = HoleSettings::default().limits(0.1);
        group.bench_with_input(BenchmarkId::new("close_holes", side), &raster, |b, r| {
            b.iter(|| {
                let mut free = r.free.clone();
                black_box(close_holes(&mut free, &r.occupied, limits))
            })
        });
    }
    group.finish();

    // Dropping the four windows around a corner seen all round, keeping their cells, and
    // restoring them: runs of exact log-odds against runs of states, in one sitting.
    let mut group = c.benchmark_group("grid/evict_and_restore");
    for (name, kept) in [
        ("run_length", EvictedCells::RunLength),
        ("states", EvictedCells::States),
    ] {
        let settings = GridSettings {
            evicted_cells: kept,
            ..GridSettings::default()
        };
        let mut grid = OccupancyGrid::new(GridConfig::try_from(settings).expect("valid settings"));
        for turn in 0..8 {
            let pose = Pose2::new(9.93, 10.07, turn as f64 * PI / 4.0);
            grid.insert_scan(&pose, &scan(361, 7.99));
        }
        let all = CellRect {
            min: CellIndex::new(-100, -100),
            max: CellIndex::new(299, 299),
        };
        assert!(grid.evict_far_from([1000.0, 1000.0], 20.0) >= 4);
        assert!(grid.restore_over(all) >= 4);
        group.bench_function(name, |b| {
            b.iter(|| {
                let dropped = grid.evict_far_from([1000.0, 1000.0], 20.0);
                black_box((dropped, grid.memory().evicted_bytes));
                black_box(grid.restore_over(all))
            })
        });
    }
    group.finish();
}
