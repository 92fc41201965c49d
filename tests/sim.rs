//! Integration tests: the simulator, world and scenario files, the CARMEN log, bad input.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use thinmap::frame::SensorFrame;
use thinmap::geom::{Pose2, RasterFrame};
use thinmap::scenario::Scenario;
use thinmap::sim::{SimEvent, Simulation};
use thinmap::world::{merge_rectangles, World};

/// A 10 m × 8 m room; walls 0.2 m thick on the rectangle's edges, so the inner faces are at
/// x = 0.1, 9.9 and y = 0.1, 7.9.
const ROOM: &str = r#"(walls: [(points: [(0, 0), (10, 0), (10, 8), (0, 8)], thickness: 0.2, closed: true, name: "room")])"#;

/// Exact settings: every noise off, and wheels that reach any speed within one step.
const EXACT: &str = "robot: (max_wheel_accel_m_s2: 100), laser: (noise: (enabled: false)), odometry: (noise: false)";

/// Writes a world and a scenario (its body given without the `world` field) into a tempdir.
fn scenario_files(world: &str, body: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("world.ron"), world).unwrap();
    let path = dir.path().join("scenario.ron");
    std::fs::write(&path, format!("(world: \"world.ron\", {body})")).unwrap();
    (dir, path)
}

fn load(world: &str, body: &str) -> (tempfile::TempDir, Scenario) {
    let (dir, path) = scenario_files(world, body);
    let scenario = Scenario::load(&path).unwrap();
    (dir, scenario)
}

fn run_to_end(sim: &mut Simulation) -> Vec<SimEvent> {
    sim.by_ref().collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn straight_drive_ends_where_expected() {
    let (_dir, s) = load(ROOM, &format!("start: (x: 2, y: 4), drive: (script: [(v_m_s: 0.5, duration_s: 4)]), duration_s: 6, {EXACT}"));
    let mut sim = s.simulation().unwrap();
    run_to_end(&mut sim);
    let p = sim.true_pose();
    assert!(
        close(p.x, 4.0, 1e-9) && close(p.y, 4.0, 1e-9) && close(p.theta, 0.0, 1e-12),
        "{p:?}"
    );
}

#[test]
fn turn_and_arc_end_where_expected() {
    let body = format!(
        "start: (x: 5, y: 4, heading_deg: 0), duration_s: 4, {EXACT}, \
         drive: (script: [(v_m_s: 0, omega_deg_s: 90, duration_s: 1), (v_m_s: 0.5, omega_deg_s: 45, duration_s: 2)])"
    );
    let (_dir, s) = load(ROOM, &body);
    let mut sim = s.simulation().unwrap();
    let events = run_to_end(&mut sim);
    let p = sim.true_pose();
    // A quarter turn on the spot, then a quarter circle of radius 0.5 / (π/4) to the left.
    let r = 0.5 / std::f64::consts::FRAC_PI_4;
    assert!(
        close(p.x, 5.0 - r, 1e-9) && close(p.y, 4.0 + r, 1e-9),
        "{p:?}"
    );
    assert!(
        close(p.theta, std::f64::consts::PI, 1e-9) || close(p.theta, -std::f64::consts::PI, 1e-9)
    );
    // Noise off: odometry is the truth.
    let odom = events.iter().rev().find_map(|e| match e {
        SimEvent::Odometry { odom, .. } => Some(*odom),
        _ => None,
    });
    let odom = odom.unwrap();
    assert!(close(odom.x, p.x, 1e-9) && close(odom.y, p.y, 1e-9));
}

/// The exact range from `origin` along `angle` to the inside of the room's faces.
fn room_range(origin: [f64; 2], angle: f64) -> f64 {
    let (dx, dy) = (angle.cos(), angle.sin());
    let tx = if dx > 1e-12 {
        (9.9 - origin[0]) / dx
    } else if dx < -1e-12 {
        (0.1 - origin[0]) / dx
    } else {
        f64::INFINITY
    };
    let ty = if dy > 1e-12 {
        (7.9 - origin[1]) / dy
    } else if dy < -1e-12 {
        (0.1 - origin[1]) / dy
    } else {
        f64::INFINITY
    };
    tx.min(ty)
}

#[test]
fn ray_distances_in_a_box_room_are_exact_without_noise() {
    let (_dir, s) = load(ROOM, "start: (x: 5, y: 4, heading_deg: 30), laser: (noise: (enabled: false), mount: (0.16, 0.05, 10), max_range_m: 4), duration_s: 1");
    let mut sim = s.simulation().unwrap();
    let scan = sim.scan_now();
    assert_eq!(scan.ranges_m.len(), 361);
    let world_from_laser = sim.true_pose().compose(&scan.robot_from_laser);
    for (i, &r) in scan.ranges_m.iter().enumerate() {
        let expected = room_range(
            world_from_laser.translation(),
            world_from_laser.theta + scan.beam_angle_rad(i),
        )
        .min(4.0);
        assert!(close(r, expected, 2e-5), "beam {i}: {r} vs {expected}");
    }
    assert!(
        scan.ranges_m.iter().any(|&r| r >= 4.0),
        "some beam must see nothing within 4 m"
    );
}

fn stationary_errors(noise: &str, scans: usize) -> Vec<f64> {
    let body = format!("start: (x: 5, y: 4), laser: (mount: (0, 0, 0), max_range_m: 81.92, noise: ({noise})), duration_s: 1");
    let (_dir, s) = load(ROOM, &body);
    let mut sim = s.simulation().unwrap();
    let mut errors = Vec::new();
    for _ in 0..scans {
        let scan = sim.scan_now();
        for (i, &r) in scan.ranges_m.iter().enumerate() {
            errors.push(r - room_range([5.0, 4.0], scan.beam_angle_rad(i)));
        }
    }
    errors
}

#[test]
fn noise_has_the_set_bias_and_sigma() {
    let noise = "bias_m: Some(0.01), range_sigma_m: 0.005, range_proportional_sigma: 0, angle_sigma_deg: 0, \
                 dropout_probability: 0, mixed_pixel_probability: 0";
    let e = stationary_errors(noise, 60);
    let n = e.len() as f64;
    let mean = e.iter().sum::<f64>() / n;
    let sigma = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(close(mean, 0.01, 3e-4), "mean {mean}");
    assert!(close(sigma, 0.005, 2.5e-4), "sigma {sigma}");
}

#[test]
fn dropouts_report_the_maximum_range_at_their_rate() {
    let e = stationary_errors("dropout_probability: 0.1, mixed_pixel_probability: 0", 30);
    let dropped = e.iter().filter(|&&x| x > 50.0).count() as f64 / e.len() as f64;
    assert!(close(dropped, 0.1, 0.01), "{dropped}");
}

#[test]
fn drawn_bias_stays_within_its_limit_and_depends_on_the_seed() {
    let biases: Vec<f64> = (0..20)
        .map(|seed| {
            let (_dir, s) = load(ROOM, &format!("start: (x: 5, y: 4), seed: {seed}"));
            s.simulation().unwrap().laser_bias_m()
        })
        .collect();
    assert!(biases.iter().all(|b| b.abs() <= 0.015));
    assert!(biases.windows(2).any(|w| w[0] != w[1]));
}

#[test]
fn robot_driving_into_a_wall_stops_and_is_reported() {
    let (_dir, s) = load(ROOM, &format!("start: (x: 5, y: 4), drive: (script: [(v_m_s: 1.0, duration_s: 20)]), duration_s: 10, {EXACT}"));
    let mut sim = s.simulation().unwrap();
    let events = run_to_end(&mut sim);
    let collisions: Vec<_> = events
        .iter()
        .filter_map(|e| {
            if let SimEvent::Collision(c) = e {
                Some(c)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(collisions.len(), 1, "one contact, one report");
    assert_eq!(collisions[0].with, "room");
    let front = sim.true_pose().x + 0.22;
    assert!(
        front <= 9.9 && front > 9.9 - 0.011,
        "front of the robot at {front}"
    );
    assert_eq!(sim.stats().collisions, 1);
}

/// Points of a frame's returns in the world, placed by the true pose and the laser's mount.
fn points_in_world(frame: &SensorFrame) -> Vec<Option<[f64; 2]>> {
    let world_from_laser = frame.truth.unwrap().compose(&frame.scan.robot_from_laser);
    frame
        .scan
        .ranges_m
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            frame.scan.is_return(r).then(|| {
                let a = frame.scan.beam_angle_rad(i);
                world_from_laser.transform_point([r * a.cos(), r * a.sin()])
            })
        })
        .collect()
}

fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Median distance from the points of each scan to the polyline of the scan three later
/// (consecutive returns less than 0.2 m apart are joined).
fn consistency_median(frames: &[SensorFrame], reverse_beams: bool) -> f64 {
    let mut distances = Vec::new();
    for k in (0..frames.len().saturating_sub(3)).step_by(5) {
        let mut a = frames[k].clone();
        if reverse_beams {
            a.scan.ranges_m.reverse();
        }
        let pa = points_in_world(&a);
        let pb = points_in_world(&frames[k + 3]);
        let segments: Vec<([f64; 2], [f64; 2])> = pb
            .windows(2)
            .filter_map(|w| match (w[0], w[1]) {
                (Some(p), Some(q)) if (p[0] - q[0]).hypot(p[1] - q[1]) < 0.2 => Some((p, q)),
                _ => None,
            })
            .collect();
        for p in pa.into_iter().flatten() {
            let d = segments
                .iter()
                .map(|&(s, e)| point_segment_distance(p, s, e))
                .fold(f64::INFINITY, f64::min);
            distances.push(d);
        }
    }
    distances.sort_by(f64::total_cmp);
    distances[distances.len() / 2]
}

#[test]
fn scans_placed_by_their_true_poses_agree() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/office.ron");
    let mut s = Scenario::load(&path).unwrap();
    s.set_duration(60.0).unwrap();
    let frames: Vec<SensorFrame> = s.simulation().unwrap().frames().collect();
    let median = consistency_median(&frames, false);
    assert!(median < 0.015, "median {median} m");
    // The check can fail: beams in the wrong order scatter the points.
    let wrong = consistency_median(&frames, true);
    assert!(wrong > 0.1, "reversed beams gave {wrong} m");
}

fn thinmap(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn same_seed_same_log_bytes_other_seed_other_log() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/occlusion.ron");
    let log = |name: &str, seed: &str| {
        let path = dir.path().join(name);
        let out = thinmap(&[
            "sim",
            scenario,
            "--log",
            path.to_str().unwrap(),
            "--seed",
            seed,
            "--duration",
            "8",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read(path).unwrap()
    };
    let (a, b, c) = (log("a.log", "5"), log("b.log", "5"), log("c.log", "6"));
    assert_eq!(a, b);
    assert_ne!(a, c);
    let text = String::from_utf8(a).unwrap();
    let count = |kind: &str| text.lines().filter(|l| l.starts_with(kind)).count();
    assert_eq!(count("ROBOTLASER1 "), 41);
    assert_eq!(count("TRUEPOS "), 41);
    assert_eq!(count("ODOM "), 81);
    // Every scan line: 7 header fields, n, n readings, 0 remissions, 6 pose, tv rv, 3 safety, 3 tail.
    let line = text
        .lines()
        .find(|l| l.starts_with("ROBOTLASER1 "))
        .unwrap();
    let fields: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(fields.len(), 1 + 7 + 1 + 361 + 1 + 6 + 2 + 3 + 3);
    assert_eq!(fields[fields.len() - 2], "thinmap");
}

#[test]
fn collisions_reach_the_log_and_the_terminal() {
    let (dir, path) = scenario_files(
        ROOM,
        "start: (x: 5, y: 4), drive: (script: [(v_m_s: 1.0, duration_s: 20)]), duration_s: 8",
    );
    let log = dir.path().join("run.log");
    let out = thinmap(&[
        "sim",
        path.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("collisions: 1"));
    assert!(std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .any(|l| l.starts_with("# COLLISION") && l.ends_with("with room")));
    let run_dir = dir.path().join("out");
    let out = thinmap(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        run_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("; 1 collisions"), "{stdout}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["run"]["collisions"], 1);
}

/// Runs `thinmap sim` on a bad scenario or world: exit 2, a message with every `needles`, no panic.
fn assert_bad_input(world: &str, body: &str, needles: &[&str]) {
    let (dir, path) = scenario_files(world, body);
    let log = dir.path().join("x.log");
    let out = thinmap(&[
        "sim",
        path.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
    assert!(!log.exists());
}

#[test]
fn ron_syntax_error_names_file_line_and_column() {
    assert_bad_input(ROOM, "\n  duration_s: 5\n  seed: 3", &["scenario.ron:3:3:"]);
    assert_bad_input(
        "(walls: [(points: [(0, 0), (1, 0)] thickness: 0.1)])",
        "",
        &["world.ron:1:36:"],
    );
}

#[test]
fn unknown_field_is_named() {
    assert_bad_input(ROOM, "speed: 3", &["scenario.ron:1:", "speed"]);
    assert_bad_input(
        r#"(boxes: [(center: (1, 1), size: (1, 1), colour: "red")])"#,
        "",
        &["world.ron:1:", "colour"],
    );
}

#[test]
fn wrong_type_is_located() {
    assert_bad_input(
        ROOM,
        r#"duration_s: "long""#,
        &["scenario.ron:1:", "duration_s"],
    );
}

#[test]
fn negative_size_is_named() {
    assert_bad_input(
        "(boxes: [(center: (1, 1), size: (-1, 1))])",
        "",
        &["world.ron", "boxes[0].size.0", "-1"],
    );
    assert_bad_input(
        "(circles: [(center: (1, 1), radius: -0.5)])",
        "",
        &["circles[0].radius"],
    );
}

#[test]
fn nan_and_absurd_extents_are_named() {
    assert_bad_input(
        "(boxes: [(center: (NaN, 1), size: (1, 1))])",
        "",
        &["world.ron", "boxes[0].center.0", "finite"],
    );
    assert_bad_input(
        "(boxes: [(center: (1e7, 1), size: (1, 1))])",
        "",
        &["boxes[0].center.0", "1000"],
    );
    assert_bad_input(ROOM, "start: (x: NaN)", &["scenario.ron", "start.x"]);
}

#[test]
fn self_intersecting_polygon_is_refused() {
    assert_bad_input(
        "(polygons: [(points: [(0, 0), (1, 1), (1, 0), (0, 1)])])",
        "",
        &["polygons[0].points", "intersects itself"],
    );
}

#[test]
fn start_inside_a_wall_is_refused() {
    assert_bad_input(
        ROOM,
        "start: (x: 0.1, y: 4)",
        &["scenario.ron", "start", "room"],
    );
    assert_bad_input(
        &ROOM.replace(")])", "), (points: [(4, 4), (6, 4)], thickness: 3)])"),
        "start: (x: 5, y: 4)",
        &["start"],
    );
}

#[test]
fn zero_beams_are_refused() {
    assert_bad_input(
        ROOM,
        "start: (x: 5, y: 4), laser: (beams: 0)",
        &["scenario.ron", "laser.beams", "0"],
    );
}

#[test]
fn missing_world_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scenario.ron");
    std::fs::write(&path, r#"(world: "nowhere.ron")"#).unwrap();
    let out = thinmap(&[
        "sim",
        path.to_str().unwrap(),
        "--log",
        dir.path().join("x.log").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr.contains("scenario.ron") && stderr.contains("nowhere.ron"),
        "{stderr}"
    );
    let out = thinmap(&[
        "sim",
        dir.path().join("none.ron").to_str().unwrap(),
        "--log",
        "x.log",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

/// Parses `#`/`.` art into (width, height, occupied) in image order.
fn raster(art: &str) -> (usize, usize, Vec<bool>) {
    let rows: Vec<&str> = art
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let cells = rows
        .iter()
        .flat_map(|r| r.chars().map(|c| c == '#'))
        .collect();
    (rows[0].len(), rows.len(), cells)
}

fn assert_exact_cover(width: usize, height: usize, occupied: &[bool]) -> usize {
    let rects = merge_rectangles(width, height, occupied).unwrap();
    let mut covered = vec![0u8; occupied.len()];
    for r in &rects {
        for row in r.row..r.row + r.rows {
            for col in r.col..r.col + r.cols {
                covered[row * width + col] += 1;
            }
        }
    }
    for (i, (&o, &c)) in occupied.iter().zip(&covered).enumerate() {
        assert_eq!(c, o as u8, "cell {i}: occupied {o}, covered {c} times");
    }
    rects.len()
}

#[test]
fn occupancy_merges_into_few_rectangles_that_cover_exactly() {
    let (w, h, cells) = raster(
        "##########
         #........#
         #..##....#
         #..##....#
         #........#
         ##########",
    );
    assert_eq!(assert_exact_cover(w, h, &cells), 5);
    let frame = RasterFrame {
        width: w,
        height: h,
        resolution_m: 0.5,
        origin_m: [-1.0, 2.0],
    };
    let world = World::from_occupancy(&frame, &cells).unwrap();
    for row in 0..h {
        for col in 0..w {
            let c = frame.cell_center_in_world(col, row);
            assert_eq!(
                world.is_inside_solid(c),
                cells[row * w + col],
                "cell ({col}, {row})"
            );
        }
    }
    // Outline of the union: the outer ring (5 × 3 m), its inner face (4 × 2 m), the 1 × 1 m block.
    let total: f64 = world.wall_segments().iter().map(|s| s.length_m()).sum();
    assert!(close(total, 16.0 + 12.0 + 4.0, 1e-9), "{total}");
    assert_eq!(world.corners().len(), 12);
    // A full 1000 × 1000 raster is one rectangle, not a million.
    assert_eq!(
        merge_rectangles(1000, 1000, &vec![true; 1_000_000])
            .unwrap()
            .len(),
        1
    );
    assert!(merge_rectangles(3, 3, &[true; 8]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn merged_rectangles_cover_every_occupied_cell_once(
        (w, h, cells) in (1usize..24, 1usize..24).prop_flat_map(|(w, h)| (Just(w), Just(h), proptest::collection::vec(any::<bool>(), w * h)))
    ) {
        assert_exact_cover(w, h, &cells);
    }
}

#[test]
fn shipped_scenarios_load_and_name_their_objects() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let occlusion = Scenario::load(&dir.join("occlusion.ron")).unwrap();
    let o = occlusion.world.object_outline("O").unwrap();
    assert_eq!(o.len(), 4);
    assert!(occlusion.world.is_inside_solid([5.0, 4.0]));
    // The room's inner corners are concave, O's convex.
    let corners = occlusion.world.corners();
    assert_eq!(corners.len(), 12);
    let office = Scenario::load(&dir.join("office.ron")).unwrap();
    assert!(office.world.corners().len() > 30);
    let door = &office.world.movables[0];
    assert!(office.world.is_inside_solid_at([10.5, 5.0], 0.0));
    assert!(!office.world.is_inside_solid_at([10.5, 5.0], 10.0));
    assert_eq!(door.pose_at(10.0), Pose2::new(1.0, 0.0, 0.0));
}

#[test]
fn map_server_raster_becomes_a_world_of_merged_rectangles() {
    let path = crate::shared_path("data/tb3_sandbox.pgm");
    let image = thinmap::io::pgm::read_pgm(&path).unwrap();
    // Trinary map: 0 occupied, 205 unknown, 254 free.
    let occupied: Vec<bool> = image.pixels.iter().map(|&p| p < 50).collect();
    let cells = occupied.iter().filter(|&&o| o).count();
    let rects = assert_exact_cover(image.width, image.height, &occupied);
    assert!(
        cells > 500 && rects * 3 < cells,
        "{rects} rectangles for {cells} cells"
    );
    let frame = RasterFrame {
        width: image.width,
        height: image.height,
        resolution_m: 0.05,
        origin_m: [-10.0, -10.0],
    };
    let world = World::from_occupancy(&frame, &occupied).unwrap();
    assert_eq!(world.solids.len(), rects);
    for (i, &o) in occupied.iter().enumerate().step_by(7) {
        let c = frame.cell_center_in_world(i % image.width, i / image.width);
        assert_eq!(world.is_inside_solid(c), o);
    }
    assert!(!world.wall_segments().is_empty() && world.wall_segments().len() < 4 * rects);
}

#[test]
fn the_laser_sees_movables_where_their_script_puts_them() {
    let world = ROOM.replace(
        ")])",
        r#")], movables: [(name: "panel", shape: Box(center: (7, 4), size: (0.2, 2)), motion: Slide(offset: (0, 3), start_s: 0, duration_s: 1))])"#,
    );
    let (_dir, s) = load(
        &world,
        "start: (x: 5, y: 4), laser: (mount: (0, 0, 0), noise: (enabled: false)), duration_s: 5",
    );
    let mut sim = s.simulation().unwrap();
    let ahead = |sim: &mut Simulation| sim.scan_now().ranges_m[180];
    assert!(close(ahead(&mut sim), 1.9, 2e-5));
    for _ in 0..200 {
        sim.step();
    }
    assert!(close(ahead(&mut sim), 4.9, 2e-5));
}

#[test]
fn odometry_drifts_from_the_truth_with_noise_and_not_without() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/occlusion.ron");
    let drift = |noise: bool| {
        let mut s = Scenario::load(&path).unwrap();
        s.spec.odometry.noise = noise;
        s.config.odometry = thinmap::sim::Odometry::try_from(&s.spec.odometry).unwrap();
        let last = s.simulation().unwrap().frames().last().unwrap();
        let truth = last.truth.unwrap();
        (last.odom.x - truth.x).hypot(last.odom.y - truth.y)
    };
    assert!(drift(false) < 1e-9);
    assert!(drift(true) > 0.01, "{}", drift(true));
}
