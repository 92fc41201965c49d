//! Integration tests: grid. Plain scans in, cell states out; no physics. Expected grids are drawn
//! as ASCII: `#` occupied, `.` free, `?` unknown, row 0 at the top (largest y).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use proptest::prelude::*;
use thinmap::frame::LaserScan;
use thinmap::geom::{CellState, Pose2};
use thinmap::grid::{
    CellIndex, CellRay, CellRect, GridConfig, GridError, GridSettings, OccupancyGrid, WindowKey,
    UNOBSERVED,
};

fn grid_with(
    cell_m: f64,
    window_cells: u32,
    tweak: impl FnOnce(&mut GridSettings),
) -> OccupancyGrid {
    let mut settings = GridSettings {
        cell_m,
        window_cells,
        evict_far_windows: false,
        ..GridSettings::default()
    };
    tweak(&mut settings);
    OccupancyGrid::new(GridConfig::try_from(settings).expect("valid test settings"))
}

/// A grid whose far windows drop their cells and keep nothing, as the paper's do.
fn forgetting_grid() -> OccupancyGrid {
    grid_with(0.1, 100, |s| {
        s.evict_far_windows = true;
        s.evicted_cells = thinmap::grid::EvictedCells::Forget;
    })
}

fn scan(start_angle_rad: f64, angle_step_rad: f64, ranges_m: Vec<f64>) -> LaserScan {
    LaserScan {
        start_angle_rad,
        angle_step_rad,
        max_range_m: 8.192,
        ranges_m,
        robot_from_laser: Pose2::IDENTITY,
    }
}

/// The art with its indentation and blank edge lines removed, one '\n'-ended line a row.
fn art(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| format!("{l}\n"))
        .collect()
}

fn ascii(grid: &OccupancyGrid, min: (i64, i64), max: (i64, i64)) -> String {
    grid.region(CellIndex::new(min.0, min.1), CellIndex::new(max.0, max.1))
        .expect("valid region")
        .to_ascii()
}

/// A world of wall segments, for casting scans without physics.
struct Walls(Vec<[[f64; 2]; 2]>);

impl Walls {
    /// Range from `origin` along `angle_rad` to the nearest wall, infinity when none.
    fn cast(&self, origin: [f64; 2], angle_rad: f64) -> f64 {
        let d = [angle_rad.cos(), angle_rad.sin()];
        let mut best = f64::INFINITY;
        for [a, b] in &self.0 {
            let e = [b[0] - a[0], b[1] - a[1]];
            let denom = d[0] * e[1] - d[1] * e[0];
            if denom.abs() < 1e-12 {
                continue;
            }
            let w = [a[0] - origin[0], a[1] - origin[1]];
            let t = (w[0] * e[1] - w[1] * e[0]) / denom;
            let u = (w[0] * d[1] - w[1] * d[0]) / denom;
            if t >= 0.0 && (0.0..=1.0).contains(&u) {
                best = best.min(t);
            }
        }
        best
    }

    /// An LMS200-like scan: 361 beams over 180°, facing the pose's heading.
    fn scan_from(&self, pose: &Pose2) -> LaserScan {
        let step = PI / 360.0;
        let ranges = (0..361)
            .map(|i| self.cast([pose.x, pose.y], pose.theta - FRAC_PI_2 + i as f64 * step))
            .collect();
        scan(-FRAC_PI_2, step, ranges)
    }
}

#[test]
fn insertion_matches_a_drawn_table() {
    // Laser at the centre of cell (2, 2), 1 m cells, 4-cell windows (seams at x = 4 and y = 4).
    // Beams every 45° from east: a return at 3 m east, one at 2 m north, a no-return west that
    // clears 2 m, a return at 1 m south; NaN and negative ranges in between are ignored.
    let beams = vec![
        3.0,
        f64::NAN,
        2.0,
        -1.0,
        f64::INFINITY,
        f64::NAN,
        1.0,
        f64::NAN,
    ];
    let expected = art("
        ???????
        ??#????
        ??.????
        .....#?
        ??#????
        ???????
        ");
    for offset in [0.0, -4.0, -13.0] {
        let mut grid = grid_with(1.0, 4, |s| s.no_return_clear_m = 2.0);
        let pose = Pose2::new(2.5 + offset, 2.5 + offset, 0.0);
        let stats = grid.insert_scan(&pose, &scan(0.0, FRAC_PI_4, beams.clone()));
        let o = offset as i64;
        assert_eq!(
            ascii(&grid, (o, o), (6 + o, 5 + o)),
            expected,
            "offset {offset}"
        );
        assert_eq!(
            (
                stats.beams_returned,
                stats.beams_no_return,
                stats.beams_ignored
            ),
            (3, 1, 4)
        );
        assert_eq!((stats.cells_hit, stats.cells_missed), (3, 6));
        let touched = stats.touched.expect("cells touched");
        assert_eq!(touched.min, CellIndex::new(o, 1 + o));
        assert_eq!(touched.max, CellIndex::new(5 + o, 4 + o));
    }
}

#[test]
fn hits_win_over_misses_within_a_scan() {
    // Beam 0 ends in cell (3, 2); beam 1, 0.1 rad up, passes through it on its way further.
    for ranges in [vec![1.0, 3.0], vec![3.0, 1.0]] {
        let mut grid = grid_with(1.0, 4, |_| {});
        let (start, step) = if ranges[0] == 1.0 {
            (0.0, 0.1)
        } else {
            (0.1, -0.1)
        };
        grid.insert_scan(&Pose2::new(2.5, 2.5, 0.0), &scan(start, step, ranges));
        let model = grid.config().model;
        assert_eq!(grid.log_odds(CellIndex::new(3, 2)), model.hit);
        assert_eq!(grid.log_odds(CellIndex::new(2, 2)), model.miss);
        // Across scans both count: a miss in the next scan lowers the hit cell.
        grid.insert_scan(&Pose2::new(2.5, 2.5, 0.0), &scan(0.1, 0.0, vec![3.0]));
        assert_eq!(grid.log_odds(CellIndex::new(3, 2)), model.hit + model.miss);
    }
}

#[test]
fn cells_update_once_per_scan() {
    // 100 beams through the same cells: each cell still takes one miss, the end one hit.
    let mut grid = grid_with(1.0, 4, |_| {});
    grid.insert_scan(&Pose2::new(0.5, 0.5, 0.0), &scan(0.0, 1e-4, vec![5.0; 100]));
    let model = grid.config().model;
    assert_eq!(grid.log_odds(CellIndex::new(4, 0)), model.miss);
    assert_eq!(grid.log_odds(CellIndex::new(5, 0)), model.hit);
}

#[test]
fn no_return_clears_and_marks_nothing() {
    let mut grid = grid_with(0.1, 100, |s| s.no_return_clear_m = 4.0);
    // Infinity, the settings' 8 m maximum, and a range under the scan's maximum but above the
    // settings' are all no-returns.
    for range_m in [f64::INFINITY, 8.0, 8.1] {
        let stats = grid.insert_scan(&Pose2::new(0.05, 0.05, 0.0), &scan(0.0, 0.0, vec![range_m]));
        assert_eq!((stats.beams_no_return, stats.cells_hit), (1, 0));
    }
    let raster = grid
        .region(CellIndex::new(-5, -5), CellIndex::new(100, 5))
        .expect("valid region");
    assert_eq!(raster.occupied.count_ones(), 0);
    for x in 0..100 {
        let expected = if x <= 40 {
            CellState::Free
        } else {
            CellState::Unknown
        };
        assert_eq!(grid.state(CellIndex::new(x, 0)), expected, "cell x = {x}");
    }
    assert_eq!(raster.free.count_ones(), 41);
    assert_eq!(grid.log_odds(CellIndex::new(41, 0)), UNOBSERVED);
}

#[test]
fn invalid_ranges_and_poses_are_ignored() {
    let mut grid = grid_with(0.1, 100, |_| {});
    let bad = scan(0.0, 0.01, vec![f64::NAN, -0.5, f64::NEG_INFINITY, -1e300]);
    let stats = grid.insert_scan(&Pose2::new(1.0, 1.0, 0.0), &bad);
    assert_eq!((stats.beams_ignored, stats.touched), (4, None));
    let good = scan(0.0, 0.01, vec![1.0, 2.0]);
    for pose in [
        Pose2::new(f64::NAN, 0.0, 0.0),
        Pose2::new(0.0, 0.0, f64::INFINITY),
        Pose2::new(1e300, 0.0, 0.0),
    ] {
        let stats = grid.insert_scan(&pose, &good);
        assert_eq!((stats.beams_ignored, stats.touched), (2, None));
    }
    assert_eq!(grid.memory().windows_total, 0);
}

#[test]
fn the_laser_mount_is_honoured() {
    let mut grid = grid_with(0.5, 10, |_| {});
    let mut laser = scan(0.0, 0.0, vec![1.0]);
    laser.robot_from_laser = Pose2::new(0.0, 1.0, FRAC_PI_2);
    // Robot at (1.25, 1.25) facing +x; laser 1 m to its left facing +y; hit at (1.25, 3.25).
    grid.insert_scan(&Pose2::new(1.25, 1.25, 0.0), &laser);
    assert_eq!(grid.state(CellIndex::new(2, 6)), CellState::Occupied);
    assert_eq!(grid.state(CellIndex::new(2, 4)), CellState::Free);
    assert_eq!(grid.state(CellIndex::new(2, 2)), CellState::Unknown);
}

#[test]
fn region_errors_name_the_region() {
    let grid = grid_with(0.1, 100, |_| {});
    let (a, b) = (CellIndex::new(5, 0), CellIndex::new(4, 10));
    assert_eq!(
        grid.region(a, b),
        Err(GridError::EmptyRegion { min: a, max: b })
    );
    let huge = grid.region(CellIndex::new(i64::MIN, 0), CellIndex::new(i64::MAX, 0));
    assert!(matches!(huge, Err(GridError::RegionTooLarge { .. })));
    let unknown = grid.region(a, CellIndex::new(70, 9)).expect("valid region");
    assert_eq!(unknown.unknown.count_ones(), 66 * 10);
    assert_eq!(unknown.frame.origin_m, [0.5, 0.0]);
    assert_eq!(unknown.cell_at(0, 0), CellIndex::new(5, 9));
    let around = grid.cells_around([0.05, -0.05], 1.0);
    assert_eq!(
        (around.min, around.max),
        (CellIndex::new(-10, -11), CellIndex::new(10, 9))
    );
}

/// A dropout in front of a known wall must not clear the unknown space behind it (with the
/// setting off it does: the test would catch the stop being lost either way).
#[test]
fn no_return_stops_at_a_known_wall() {
    for stops in [true, false] {
        let mut grid = grid_with(0.1, 100, |s| s.no_return_stops_at_occupied = stops);
        let pose = Pose2::new(0.05, 0.05, 0.0);
        // A wall 2 m ahead, seen once; then the same beam drops out.
        grid.insert_scan(&pose, &scan(0.0, 0.0, vec![2.0]));
        assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Occupied);
        grid.insert_scan(&pose, &scan(0.0, 0.0, vec![f64::INFINITY]));
        assert_eq!(grid.state(CellIndex::new(10, 0)), CellState::Free);
        let behind = grid.state(CellIndex::new(30, 0));
        if stops {
            assert_eq!(behind, CellState::Unknown, "cleared through a known wall");
            assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Occupied);
        } else {
            assert_eq!(behind, CellState::Free);
        }
    }
}

#[test]
fn no_return_never_clears_beyond_the_scan_maximum() {
    let mut grid = grid_with(0.1, 100, |s| s.no_return_clear_m = 4.0);
    let mut short = scan(0.0, 0.0, vec![f64::INFINITY]);
    short.max_range_m = 2.0;
    grid.insert_scan(&Pose2::new(0.05, 0.05, 0.0), &short);
    assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Free);
    assert_eq!(grid.state(CellIndex::new(21, 0)), CellState::Unknown);
}

/// States of a rectangle of cells, drawn, with the layout in the message when they differ.
fn assert_same_in_layouts(build: impl Fn(u32) -> OccupancyGrid, min: (i64, i64), max: (i64, i64)) {
    let reference = ascii(&build(100), min, max);
    assert!(reference.contains('#') && reference.contains('.'));
    for window_cells in [37, 64, 1000] {
        assert_eq!(
            ascii(&build(window_cells), min, max),
            reference,
            "{window_cells}-cell windows"
        );
    }
}

#[test]
fn a_wall_on_a_window_seam_is_seamless() {
    // A wall exactly on the seam x = 10 m of 10 m windows, seen from 2 m away while driving
    // along it: the same states as with seams elsewhere (windows of 37, 64 and 1000 cells).
    let walls = Walls(vec![[[10.0, 0.0], [10.0, 20.0]], [[6.0, 0.0], [6.0, 20.0]]]);
    let build = |window_cells| {
        let mut grid = grid_with(0.1, window_cells, |_| {});
        for step in 0..40 {
            let pose = Pose2::new(8.0, 6.0 + 0.2 * step as f64, 0.3 * (step % 5) as f64 - 0.6);
            grid.insert_scan(&pose, &walls.scan_from(&pose));
        }
        grid
    };
    assert_same_in_layouts(build, (55, 50), (105, 150));
    let grid = build(100);
    // The wall shows as occupied cells against the seam on either side (a hit exactly on the
    // seam rounds either way), with free space up to it.
    for y in 60..140 {
        let wall: Vec<i64> = (90..110)
            .filter(|&x| grid.state(CellIndex::new(x, y)) == CellState::Occupied)
            .collect();
        assert!(
            !wall.is_empty() && wall.iter().all(|x| (99..=100).contains(x)),
            "row {y}: {wall:?}"
        );
        assert_eq!(
            grid.state(CellIndex::new(98, y)),
            CellState::Free,
            "row {y}"
        );
    }
}

#[test]
fn a_corridor_across_a_corner_of_four_windows_is_seamless() {
    // A diagonal corridor 2 m wide through the corner (10 m, 10 m) shared by four windows.
    let h = std::f64::consts::SQRT_2;
    let walls = Walls(vec![
        [[0.0, h], [20.0 - h, 20.0]],
        [[h, 0.0], [20.0, 20.0 - h]],
    ]);
    let build = |window_cells| {
        let mut grid = grid_with(0.1, window_cells, |_| {});
        for step in 0..30 {
            let along = 6.0 + 0.25 * step as f64;
            let pose = Pose2::new(along, along, FRAC_PI_4 + 0.2 * ((step % 3) as f64 - 1.0));
            grid.insert_scan(&pose, &walls.scan_from(&pose));
        }
        grid
    };
    assert_same_in_layouts(build, (60, 60), (150, 150));
    let grid = build(100);
    for corner in [(99, 99), (100, 99), (99, 100), (100, 100)] {
        assert_eq!(
            grid.state(CellIndex::new(corner.0, corner.1)),
            CellState::Free
        );
    }
    assert_eq!(grid.memory().windows_total, 4);
}

#[test]
fn eviction_bounds_memory_on_a_long_drive() {
    // 200 m of corridor 2 m wide along +x, scanned every 0.25 m; windows beyond 20 m drop.
    let walls = Walls(vec![
        [[0.0, -1.0], [300.0, -1.0]],
        [[0.0, 1.0], [300.0, 1.0]],
    ]);
    let mut grid = forgetting_grid();
    let mut with_grid_max = 0;
    let mut dropped = 0;
    for step in 0..800 {
        let pose = Pose2::new(
            1.0 + 0.25 * step as f64,
            0.3 * ((step % 7) as f64 / 7.0 - 0.5),
            0.0,
        );
        dropped += grid
            .insert_scan(&pose, &walls.scan_from(&pose))
            .windows_dropped;
        with_grid_max = with_grid_max.max(grid.memory().windows_with_grid);
    }
    let memory = grid.memory();
    // Windows within 20 m of the robot: at most 5 columns of 2 rows (the corridor spans y = 0).
    assert!(
        with_grid_max <= 10,
        "{with_grid_max} windows held cells at once"
    );
    assert!(memory.windows_total >= 40, "{memory:?}");
    assert_eq!(dropped, memory.windows_total - memory.windows_with_grid);
    assert_eq!(memory.grid_bytes, memory.windows_with_grid * 100 * 100 * 2);
    assert_eq!(memory.grid_bytes_full, memory.windows_total * 100 * 100 * 2);
    assert!(memory.grid_bytes * 4 < memory.grid_bytes_full);

    // A dropped window is remembered as visited; revisiting it recreates it empty.
    let origin = WindowKey { x: 0, y: 0 };
    let window = |grid: &OccupancyGrid| grid.windows().into_iter().find(|w| w.key == origin);
    let first = window(&grid).expect("window visited");
    let was_free = CellIndex::new(95, 5);
    assert!(!first.has_grid && first.drops == 1, "{first:?}");
    assert_eq!(grid.probability(was_free), None);
    let back = Pose2::new(1.0, 0.0, 0.0);
    grid.insert_scan(&back, &walls.scan_from(&back));
    let revisited = window(&grid).expect("window visited");
    assert_eq!(
        (revisited.key, revisited.has_grid, revisited.drops),
        (first.key, true, 1)
    );
    assert_eq!(grid.state(CellIndex::new(30, 5)), CellState::Free);
    assert_eq!(grid.state(was_free), CellState::Unknown);
}

#[test]
fn a_revived_window_is_seeded_free_at_the_clamp_and_a_stray_hit_does_not_flip_it() {
    let mut grid = forgetting_grid();
    let here = Pose2::new(0.05, 0.05, 0.0);
    grid.insert_scan(&here, &scan(0.0, 0.0, vec![2.0]));
    grid.insert_scan(&Pose2::new(40.05, 0.05, 0.0), &scan(0.0, 0.0, vec![1.0]));
    let origin = WindowKey { x: 0, y: 0 };
    assert!(!grid.window_info(origin).unwrap().has_grid);
    let window = CellRect {
        min: CellIndex::new(0, 0),
        max: CellIndex::new(99, 99),
    };
    assert_eq!(grid.revive_over(window), 1);
    // Remembered free: cells 0..10 of the bottom row.
    let mut free = vec![false; 100 * 100];
    free[..10].fill(true);
    assert_eq!(grid.seed_free(origin, &free), 10);
    let model = GridConfig::try_from(GridSettings::default()).unwrap().model;
    assert_eq!(grid.log_odds(CellIndex::new(3, 0)), model.min);
    assert_eq!(grid.log_odds(CellIndex::new(10, 0)), UNOBSERVED);
    // Seeding again marks nothing: only unobserved cells are seeded.
    assert_eq!(grid.seed_free(origin, &free), 0);
    // A beam ending on a seeded cell (0.05 + 0.5 m: cell 5): one hit, and the cell stays free;
    // seeded as one miss it would be occupied.
    grid.insert_scan(&here, &scan(0.0, 0.0, vec![0.5]));
    assert_eq!(grid.log_odds(CellIndex::new(5, 0)), model.min + model.hit);
    assert_eq!(grid.state(CellIndex::new(5, 0)), CellState::Free);
}

/// A grid that evicts and keeps its cells as `kept` says, one that never evicts, and three scans:
/// a wall 2 m from the origin, then one 40 m away (the origin's window drops its cells), then a
/// dropout back at the origin along the same beam.
fn wall_away_and_back(
    kept: thinmap::grid::EvictedCells,
) -> (OccupancyGrid, OccupancyGrid, [(Pose2, LaserScan); 3]) {
    let grid = grid_with(0.1, 100, |s| {
        s.evict_far_windows = true;
        s.evicted_cells = kept;
    });
    let here = Pose2::new(0.05, 0.05, 0.0);
    let away = Pose2::new(40.05, 0.05, 0.0);
    let scans = [
        (here, scan(0.0, 0.0, vec![2.0])),
        (away, scan(0.0, 0.0, vec![1.0])),
        (here, scan(0.0, 0.0, vec![f64::INFINITY])),
    ];
    (grid, grid_with(0.1, 100, |_| {}), scans)
}

#[test]
fn evicted_cells_kept_as_states_read_block_and_come_back_as_their_states() {
    // The scans of `wall_away_and_back`, the cells kept as states: the wall reads occupied while its
    // window has no grid, stops the dropout, and every cell comes back in the state it had, at
    // its state's clamp.
    let (mut grid, mut reference, scans) = wall_away_and_back(thinmap::grid::EvictedCells::States);
    let model = GridConfig::try_from(GridSettings::default()).unwrap().model;
    let (min, max) = (model.min, model.max);
    for (k, (pose, laser)) in scans.iter().enumerate() {
        let dropped = grid.insert_scan(pose, laser).windows_dropped;
        if k == 1 {
            assert!(dropped >= 1, "the origin's window drops its cells");
            assert!(!grid.window_info(WindowKey { x: 0, y: 0 }).unwrap().has_grid);
            for x in -5..40 {
                let cell = CellIndex::new(x, 0);
                let expected = match reference.state(cell) {
                    CellState::Free => min,
                    CellState::Occupied => max,
                    CellState::Unknown => UNOBSERVED,
                };
                assert_eq!(grid.log_odds(cell), expected, "cell {x}");
            }
            assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Occupied);
            assert!(grid.memory().evicted_bytes > 0);
        }
        reference.insert_scan(pose, laser);
    }
    assert_eq!(grid.state(CellIndex::new(30, 0)), CellState::Unknown);
    // The dropout restored the window: the wall is back as cells, at the clamp.
    assert!(grid.window_info(WindowKey { x: 0, y: 0 }).unwrap().has_grid);
    assert_eq!(grid.log_odds(CellIndex::new(20, 0)), max);
    for x in -5..40 {
        let cell = CellIndex::new(x, 0);
        assert_eq!(grid.state(cell), reference.state(cell), "cell {x}");
    }
}

#[test]
fn evicted_cells_kept_as_runs_read_and_block_as_if_never_dropped() {
    // A wall seen from the origin, then the robot drives 40 m away (the origin's windows drop
    // their cells) and jumps back: its first scan there is a dropout along the same beam.
    let (mut grid, mut reference, scans) =
        wall_away_and_back(thinmap::grid::EvictedCells::RunLength);
    for (k, (pose, laser)) in scans.iter().enumerate() {
        let dropped = grid.insert_scan(pose, laser).windows_dropped;
        reference.insert_scan(pose, laser);
        if k == 1 {
            assert!(dropped >= 1, "the origin's window drops its cells");
            let origin = grid.window_info(WindowKey { x: 0, y: 0 }).unwrap();
            assert!(!origin.has_grid);
            // Read from the runs: the wall is still there.
            assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Occupied);
            assert!(grid.memory().evicted_bytes > 0);
        }
    }
    // The dropout stopped at the known wall, as it does where nothing was dropped.
    assert_eq!(grid.state(CellIndex::new(30, 0)), CellState::Unknown);
    for x in -5..40 {
        let cell = CellIndex::new(x, 0);
        assert_eq!(grid.log_odds(cell), reference.log_odds(cell), "cell {x}");
    }
    let raster = grid
        .region(CellIndex::new(-5, -5), CellIndex::new(45, 5))
        .unwrap();
    let expected = reference
        .region(CellIndex::new(-5, -5), CellIndex::new(45, 5))
        .unwrap();
    assert!(raster.free == expected.free && raster.occupied == expected.occupied);
}

/// Liang-Barsky: whether the segment meets the square `[lo, lo + 1]²` grown by `grow` cells.
fn meets_square(a: [f64; 2], b: [f64; 2], lo: [f64; 2], grow: f64) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for axis in 0..2 {
        let (low, high) = (lo[axis] - grow, lo[axis] + 1.0 + grow);
        let d = b[axis] - a[axis];
        if d == 0.0 {
            if a[axis] < low || a[axis] > high {
                return false;
            }
            continue;
        }
        let (ta, tb) = ((low - a[axis]) / d, (high - a[axis]) / d);
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
    }
    t0 <= t1
}

fn check_ray_against_supercover(a: [f64; 2], b: [f64; 2]) {
    let cells: Vec<CellIndex> = CellRay::new(a, b).collect();
    let floor = |p: [f64; 2]| CellIndex::new(p[0].floor() as i64, p[1].floor() as i64);
    assert_eq!(cells.first(), Some(&floor(a)));
    assert_eq!(cells.last(), Some(&floor(b)));
    for pair in cells.windows(2) {
        let step = pair[0].x.abs_diff(pair[1].x) + pair[0].y.abs_diff(pair[1].y);
        assert_eq!(step, 1, "not edge-adjacent: {pair:?}");
    }
    let mut sorted = cells.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), cells.len(), "a cell visited twice");
    let eps = 1e-9;
    let (lo, hi) = (
        floor([a[0].min(b[0]), a[1].min(b[1])]),
        floor([a[0].max(b[0]), a[1].max(b[1])]),
    );
    for x in lo.x - 1..=hi.x + 1 {
        for y in lo.y - 1..=hi.y + 1 {
            let corner = [x as f64, y as f64];
            let visited = sorted.binary_search(&CellIndex::new(x, y)).is_ok();
            // Every visited cell touches the closed segment (the supercover)...
            if visited {
                assert!(
                    meets_square(a, b, corner, eps),
                    "visited ({x}, {y}) off the segment"
                );
            }
            // ...and every cell whose interior the segment crosses is visited.
            if meets_square(a, b, corner, -eps) {
                assert!(visited, "missed ({x}, {y}), crossed inside");
            }
        }
    }
}

fn lattice_point() -> impl Strategy<Value = [f64; 2]> {
    // Quarter cells: segments start, end and run exactly on cell edges and through corners.
    (-40i32..40, -40i32..40).prop_map(|(x, y)| [f64::from(x) / 4.0, f64::from(y) / 4.0])
}

fn real_point() -> impl Strategy<Value = [f64; 2]> {
    (-30.0f64..30.0, -30.0f64..30.0).prop_map(|(x, y)| [x, y])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn ray_traversal_is_the_supercover_up_to_corners(a in real_point(), b in real_point()) {
        check_ray_against_supercover(a, b);
    }

    #[test]
    fn ray_traversal_on_edges_and_corners(a in lattice_point(), b in lattice_point()) {
        check_ray_against_supercover(a, b);
    }
}

fn range_reading() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0f64..9.0,
        1 => Just(f64::INFINITY),
        1 => Just(f64::NAN),
        1 => Just(-1.0),
    ]
}

fn scan_at() -> impl Strategy<Value = (Pose2, LaserScan)> {
    // Positions on a 1/64 m lattice, dyadic cells and the laser at the robot's origin: shifting
    // is then exact in f64, so the law can demand identical cells, not identical up to rounding.
    (
        (-640i32..640, -640i32..640, -3.2f64..3.2),
        prop::collection::vec(range_reading(), 1..60),
        -PI..PI,
    )
        .prop_map(|((x, y, theta), ranges, start)| {
            let pose = Pose2::new(f64::from(x) / 64.0, f64::from(y) / 64.0, theta);
            (pose, scan(start, 0.05, ranges))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Shift law: the same scans in a world shifted by whole cells, in any window layout, give
    /// the same cells, shifted.
    #[test]
    fn shifting_the_world_by_whole_cells_shifts_the_cells(
        scans in prop::collection::vec(scan_at(), 1..5),
        (shift_x, shift_y) in (-400i64..400, -400i64..400),
        windows in (1u32..40, 1u32..40),
        cell_m in prop_oneof![Just(0.125), Just(0.25)],
    ) {
        let mut a = grid_with(cell_m, windows.0, |_| {});
        let mut b = grid_with(cell_m, windows.1, |_| {});
        let mut touched = Vec::new();
        for (pose, laser) in &scans {
            let shifted = Pose2::new(
                pose.x + shift_x as f64 * cell_m,
                pose.y + shift_y as f64 * cell_m,
                pose.theta,
            );
            let stats_a = a.insert_scan(pose, laser);
            let stats_b = b.insert_scan(&shifted, laser);
            prop_assert_eq!(stats_a.cells_hit, stats_b.cells_hit);
            prop_assert_eq!(stats_a.cells_missed, stats_b.cells_missed);
            touched.extend(stats_a.touched);
        }
        for rect in touched {
            for x in rect.min.x..=rect.max.x {
                for y in rect.min.y..=rect.max.y {
                    let moved = CellIndex::new(x + shift_x, y + shift_y);
                    prop_assert_eq!(a.log_odds(CellIndex::new(x, y)), b.log_odds(moved));
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The region rasters agree with `state` cell by cell, across seams, and partition the cells.
    #[test]
    fn region_agrees_with_cell_states(
        scans in prop::collection::vec(scan_at(), 1..4),
        window_cells in 1u32..70,
        corner in (-120i64..40, -120i64..40),
        size in (1i64..140, 1i64..140),
    ) {
        let mut grid = grid_with(0.125, window_cells, |s| s.free_below = 0.35);
        for (pose, laser) in &scans {
            grid.insert_scan(pose, laser);
        }
        let min = CellIndex::new(corner.0, corner.1);
        let max = CellIndex::new(corner.0 + size.0 - 1, corner.1 + size.1 - 1);
        let raster = grid.region(min, max).expect("valid region");
        let cells = (size.0 * size.1) as usize;
        prop_assert_eq!(
            raster.free.count_ones() + raster.occupied.count_ones() + raster.unknown.count_ones(),
            cells
        );
        for row in 0..raster.frame.height {
            for col in 0..raster.frame.width {
                let cell = raster.cell_at(col, row);
                prop_assert_eq!(raster.state(col, row), Some(grid.state(cell)));
                let centre = raster.frame.cell_center_in_world(col, row);
                prop_assert_eq!(grid.geometry().cell_of_point(centre), cell);
            }
        }
    }
}

#[test]
fn windows_about_to_drop_are_named_and_forgotten_ones_revive_empty() {
    let mut grid = forgetting_grid();
    let here = Pose2::new(0.05, 0.05, 0.0);
    let away = Pose2::new(40.05, 0.05, 0.0);
    grid.insert_scan(&here, &scan(0.0, 0.0, vec![2.0]));
    let origin = WindowKey { x: 0, y: 0 };
    // From 40 m away the origin's window is beyond the 20 m keep radius: it is named before
    // the scan drops it, and only windows that hold cells are.
    assert_eq!(grid.windows_to_evict(away.translation()), [origin]);
    assert!(grid.windows_to_evict(here.translation()).is_empty());
    assert!(
        grid.insert_scan(&away, &scan(0.0, 0.0, vec![1.0]))
            .windows_dropped
            >= 1
    );
    assert!(!grid.window_info(origin).unwrap().has_grid);
    assert!(grid
        .windows_to_evict(away.translation())
        .iter()
        .all(|&k| k != origin));
    // Reviving a rectangle gives the forgotten window a grid of unobserved cells, keeps its drop
    // count, and creates no window that was never touched.
    let rect = thinmap::grid::CellRect {
        min: CellIndex::new(-150, -50),
        max: CellIndex::new(50, 50),
    };
    assert_eq!(grid.revive_over(rect), 1);
    let info = grid.window_info(origin).unwrap();
    assert!(info.has_grid && info.drops == 1);
    assert_eq!(grid.state(CellIndex::new(20, 0)), CellState::Unknown);
    assert!(grid.window_info(WindowKey { x: -2, y: 0 }).is_none());
    assert_eq!(
        grid.revive_over(rect),
        0,
        "a window with cells is left alone"
    );
}

/// A fan of 1° beams onto a wall 7 m away lands 12 cm apart, more than two 5 cm cells: rays alone
/// leave unknown cells between them in the free space they crossed, the free wedge fills them
/// up to a cell short of the wall, and nothing beyond the wall is freed either way.
#[test]
fn the_free_wedge_fills_between_rays_short_of_the_wall() {
    let walls = Walls(vec![[[7.0, -10.0], [7.0, 10.0]]]);
    let pose = Pose2::new(0.05, 0.05, 0.0);
    let step = PI / 180.0;
    let ranges = (0..41)
        .map(|i| walls.cast([pose.x, pose.y], (i as f64 - 20.0) * step))
        .collect();
    let fan = scan(-20.0 * step, step, ranges);
    let unknown_inside_and_free_beyond = |free_wedge: bool| {
        let mut grid = grid_with(0.05, 100, |s| s.free_wedge = free_wedge);
        grid.insert_scan(&pose, &fan);
        let (mut unknown, mut beyond) = (0, 0);
        for y in -60..=60 {
            for x in 0..=160 {
                let centre = [
                    x as f64 * 0.05 + 0.025 - pose.x,
                    y as f64 * 0.05 + 0.025 - pose.y,
                ];
                let state = grid.state(CellIndex::new(x, y));
                let inside = centre[1].atan2(centre[0]).abs() < 19.5 * step;
                if inside && centre[0] < 6.6 && state == CellState::Unknown {
                    unknown += 1;
                }
                if centre[0] > 7.1 && state == CellState::Free {
                    beyond += 1;
                }
            }
        }
        (unknown, beyond)
    };
    let (unknown_rays, beyond_rays) = unknown_inside_and_free_beyond(false);
    assert!(
        unknown_rays > 100,
        "rays alone leave {unknown_rays} unknown cells"
    );
    assert_eq!(unknown_inside_and_free_beyond(true), (0, 0));
    assert_eq!(beyond_rays, 0);
}

/// A wedge frees what two rays passing either side of a post bound, but not the post: a cell
/// the map holds occupied keeps its evidence until a ray crosses it.
#[test]
fn the_free_wedge_keeps_an_occupied_cell_between_its_rays() {
    let mut grid = grid_with(0.1, 100, |_| {});
    let pose = Pose2::new(0.05, 0.05, 0.0);
    grid.insert_scan(&pose, &scan(0.0, 0.1, vec![4.0]));
    let post = CellIndex::new(40, 0);
    assert_eq!(grid.state(post), CellState::Occupied);
    let step = 4.0_f64.to_radians();
    grid.insert_scan(&pose, &scan(-step / 2.0, step, vec![7.0, 7.0]));
    assert_eq!(grid.state(post), CellState::Occupied);
    // Between the rays (2° either side of the post, rows 1 and −1 there) and short of it.
    assert_eq!(grid.state(CellIndex::new(30, 0)), CellState::Free);
    assert_eq!(grid.state(CellIndex::new(50, 0)), CellState::Free);
}
