//! Procedural floors: deterministic files that load as worlds and scenarios, a tour that stays in
//! free space and visits every room, refusal to overwrite, and a short simulated drive.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use proptest::prelude::*;
use thinmap::gen::{FloorPlan, GenError, GenSettings, GenSpec, JunctionKind};
use thinmap::scenario::Scenario;
use thinmap::sim::SimEvent;
use thinmap::world::World;

fn settings(size_m: (f64, f64)) -> GenSettings {
    GenSettings::try_from(&GenSpec {
        size_m,
        ..GenSpec::default()
    })
    .unwrap()
}

fn plan(size_m: (f64, f64), seed: u64) -> FloorPlan {
    FloorPlan::generate(&settings(size_m), seed).unwrap()
}

/// Writes the plan's world and scenario into `dir` and loads the world.
fn load_world(dir: &Path, plan: &FloorPlan) -> World {
    let path = dir.join(format!("floor_{}.ron", plan.seed));
    std::fs::write(&path, plan.world_ron(&[])).unwrap();
    World::load(&path).unwrap_or_else(|e| panic!("seed {}: {e}", plan.seed))
}

/// Static solids bucketed by 2 m cells, so free-space probes along long tours stay cheap.
struct SolidIndex<'a> {
    world: &'a World,
    buckets: BTreeMap<(i64, i64), Vec<usize>>,
}

const BUCKET_M: f64 = 2.0;

impl<'a> SolidIndex<'a> {
    fn new(world: &'a World) -> Self {
        let mut buckets: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
        for (i, s) in world.solids.iter().enumerate() {
            let b = |v: f64| (v / BUCKET_M).floor() as i64;
            for x in b(s.aabb[0])..=b(s.aabb[2]) {
                for y in b(s.aabb[1])..=b(s.aabb[3]) {
                    buckets.entry((x, y)).or_default().push(i);
                }
            }
        }
        SolidIndex { world, buckets }
    }

    fn solid_at(&self, p: [f64; 2]) -> bool {
        let key = (
            (p[0] / BUCKET_M).floor() as i64,
            (p[1] / BUCKET_M).floor() as i64,
        );
        self.buckets
            .get(&key)
            .is_some_and(|ids| ids.iter().any(|&i| self.world.solids[i].contains(p)))
    }
}

/// Every 5 cm along every tour segment, the centre line and lines 0.25 m to either side (the
/// robot is 0.38 m wide) are free of solids.
fn assert_tour_free(plan: &FloorPlan, world: &World) {
    let index = SolidIndex::new(world);
    let start = [plan.start[0], plan.start[1]];
    assert!(!world.is_inside_solid(start), "seed {}: start", plan.seed);
    let mut at = start;
    for (k, &next) in plan.tour_m.iter().enumerate() {
        let d = [next[0] - at[0], next[1] - at[1]];
        let len = d[0].hypot(d[1]);
        assert!(len > 0.0, "seed {}: waypoint {k} repeats", plan.seed);
        let n = [-d[1] / len, d[0] / len];
        let steps = (len / 0.05).ceil() as usize;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            for off in [-0.25, 0.0, 0.25] {
                let p = [at[0] + t * d[0] + off * n[0], at[1] + t * d[1] + off * n[1]];
                assert!(
                    !index.solid_at(p),
                    "seed {}: tour segment {k} ({at:?} → {next:?}) meets a solid at {p:?}",
                    plan.seed
                );
            }
        }
        at = next;
    }
}

fn inside(rect: [f64; 4], p: [f64; 2]) -> bool {
    p[0] > rect[0] && p[0] < rect[2] && p[1] > rect[1] && p[1] < rect[3]
}

#[test]
fn same_seed_same_bytes_different_seeds_differ() {
    let s = settings((40.0, 30.0));
    let a = FloorPlan::generate(&s, 11).unwrap();
    let b = FloorPlan::generate(&s, 11).unwrap();
    let c = FloorPlan::generate(&s, 12).unwrap();
    assert_eq!(a.world_ron(&[]), b.world_ron(&[]));
    assert_eq!(a.scenario_ron("w.ron", &[]), b.scenario_ron("w.ron", &[]));
    assert_ne!(a.world_ron(&[]), c.world_ron(&[]));
    assert_ne!(a.scenario_ron("w.ron", &[]), c.scenario_ron("w.ron", &[]));
}

#[test]
fn cli_writes_identical_files_for_the_same_seed() {
    let dirs = [tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap()];
    let files = ["floor.ron", "floor.scenario.ron", "floor.plan.json"];
    let mut contents = Vec::new();
    for (dir, seed) in dirs.iter().zip([5, 5]) {
        let out = Command::new(env!("CARGO_BIN_EXE_thinmap"))
            .args(["gen-world", "--seed", &seed.to_string(), "--size", "30x20"])
            .arg("--out")
            .arg(dir.path().join("floor.ron"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        contents.push(files.map(|f| std::fs::read(dir.path().join(f)).unwrap()));
    }
    assert_eq!(contents[0], contents[1]);
    // The scenario names its world next to it and loads as written.
    let scenario = Scenario::load(&dirs[0].path().join("floor.scenario.ron")).unwrap();
    assert!(scenario.config.duration_s > 60.0);
}

#[test]
fn worlds_load_and_validate_for_many_seeds_and_sizes() {
    let dir = tempfile::tempdir().unwrap();
    for size in [(40.0, 30.0), (12.0, 12.0), (25.0, 60.0), (90.0, 35.0)] {
        for seed in 0..50 {
            let plan = plan(size, seed);
            let world = load_world(dir.path(), &plan);
            let b = world.bounds();
            assert!(
                b[0] >= -0.11 && b[2] <= size.0 + 0.11,
                "{size:?} {seed}: {b:?}"
            );
            assert!(!plan.rooms.is_empty());
            assert!(!plan.indents.is_empty() || size.0 < 20.0, "{size:?} {seed}");
        }
    }
}

#[test]
fn wall_outlines_are_valid_voronoi_input_and_the_gvg_is_the_same_every_time() {
    // Walls of generated floors end flush with the far face of corridor walls; the outline
    // once held those caps twice, and boostvoronoi's answer on overlapping sites varied from
    // call to call (0 or about 350 GVG junctions for one floor).
    let dir = tempfile::tempdir().unwrap();
    for seed in [1, 11, 23] {
        let world = load_world(dir.path(), &plan((40.0, 30.0), seed));
        let frame = thinmap::geom::RasterFrame {
            width: 420,
            height: 320,
            resolution_m: 0.1,
            origin_m: [-1.0, -1.0],
        };
        let settings = thinmap::truth::GvgSettings::default();
        // The GVG refuses walls that touch other than at their ends (TruthError::Overlap).
        let first = world
            .gvg(&frame, &settings)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert!(
            first.nodes.len() > 100,
            "seed {seed}: {}",
            first.nodes.len()
        );
        for _ in 0..3 {
            assert!(
                world.gvg(&frame, &settings).unwrap() == first,
                "seed {seed}"
            );
        }
    }
}

#[test]
fn tours_stay_in_free_space_and_visit_every_room() {
    let dir = tempfile::tempdir().unwrap();
    for size in [(40.0, 30.0), (12.0, 12.0), (90.0, 35.0)] {
        for seed in 0..12 {
            let plan = plan(size, seed);
            let world = load_world(dir.path(), &plan);
            assert_tour_free(&plan, &world);
            for (r, room) in plan.rooms.iter().enumerate() {
                let visit = plan.tour_m[plan.room_visits[r]];
                assert!(inside(room.rect_m, visit), "{size:?} {seed}: room {r}");
            }
        }
    }
}

#[test]
fn extreme_options_still_give_valid_worlds_and_free_tours() {
    let dir = tempfile::tempdir().unwrap();
    for (corridor_width_m, door_width_m, spacing) in [(1.5, 0.8, 1.0), (5.0, 2.0, 3.0)] {
        for size_m in [(12.0, 12.0), (12.0, 40.0), (13.0, 40.0), (60.0, 14.0)] {
            let spec = GenSpec {
                size_m,
                corridor_width_m,
                door_width_m,
                indent_depths_m: vec![0.05, 1.0],
                indent_spacing_m: spacing,
                ..GenSpec::default()
            };
            let s = GenSettings::try_from(&spec).unwrap();
            for seed in 0..6 {
                let plan = FloorPlan::generate(&s, seed).unwrap();
                let world = load_world(dir.path(), &plan);
                assert_tour_free(&plan, &world);
            }
        }
    }
}

#[test]
fn a_200_m_floor_loads_and_its_tour_is_free() {
    let dir = tempfile::tempdir().unwrap();
    let plan = plan((200.0, 200.0), 3);
    assert!(plan.rooms.len() > 500, "{}", plan.rooms.len());
    let world = load_world(dir.path(), &plan);
    assert_tour_free(&plan, &world);
}

#[test]
fn truth_lists_rings_junctions_and_indent_depths() {
    let spec = GenSpec {
        indent_depths_m: vec![0.15, 0.6],
        indent_spacing_m: 2.0,
        ..GenSpec::default()
    };
    let plan = FloorPlan::generate(&GenSettings::try_from(&spec).unwrap(), 4).unwrap();
    // 40 m × 30 m: two horizontal corridors joined at both ends into a ring by vertical ones,
    // meeting at right-angle corners (degree 2, not junctions).
    assert_eq!(plan.corridors.len(), 4);
    assert!(plan.junctions.iter().all(|j| j.kind == JunctionKind::Door));
    assert!(plan.indents.len() >= 10, "{}", plan.indents.len());
    assert!(plan
        .indents
        .iter()
        .all(|i| i.depth_m == 0.15 || i.depth_m == 0.6));
    // Every door makes a tee on its corridor's centre line, or shares a crossing with the door
    // facing it.
    let door_branches: usize = plan
        .junctions
        .iter()
        .filter(|j| j.kind == JunctionKind::Door)
        .map(|j| j.degree - 2)
        .sum();
    assert_eq!(door_branches, plan.doors.len());
    // One corridor: no ring, so a room with two doors makes the loop.
    let narrow = FloorPlan::generate(&settings((30.0, 12.0)), 4).unwrap();
    assert_eq!(narrow.corridors.len(), 1);
    assert!(narrow.rooms.iter().any(|r| r.doors.len() == 2));
    // A wide floor has crossings of degree 4.
    let wide = plan_with_crossings();
    assert!(wide
        .junctions
        .iter()
        .any(|j| j.kind == JunctionKind::Corridors && j.degree == 4));
}

fn plan_with_crossings() -> FloorPlan {
    plan((120.0, 40.0), 2)
}

#[test]
fn indents_and_doors_are_where_the_truth_says() {
    let dir = tempfile::tempdir().unwrap();
    for seed in 0..10 {
        let plan = plan((40.0, 30.0), seed);
        let world = load_world(dir.path(), &plan);
        let at = |p: [f64; 2], dir: [f64; 2], d: f64| [p[0] + dir[0] * d, p[1] + dir[1] * d];
        for i in &plan.indents {
            let (m, into) = (i.mouth_center_m, i.into_wall);
            let along = [into[1].abs(), into[0].abs()];
            // Free to its true depth and across its true width; solid just beyond.
            assert!(
                !world.is_inside_solid(at(m, into, i.depth_m - 0.01)),
                "{i:?}"
            );
            assert!(
                world.is_inside_solid(at(m, into, i.depth_m + 0.01)),
                "{i:?}"
            );
            let inner = at(m, into, i.depth_m / 2.0);
            assert!(!world.is_inside_solid(at(inner, along, i.width_m / 2.0 - 0.01)));
            assert!(world.is_inside_solid(at(inner, along, i.width_m / 2.0 + 0.01)));
            assert!(world.is_inside_solid(at(inner, along, -i.width_m / 2.0 - 0.01)));
            // Beside the indent, the wall's face is at the mouth.
            let beside = at(m, along, i.width_m / 2.0 + 0.15);
            assert!(world.is_inside_solid(at(beside, into, 0.01)), "{i:?}");
        }
        for d in &plan.doors {
            let along = [d.into_room[1].abs(), d.into_room[0].abs()];
            assert!(!world.is_inside_solid(d.center_m));
            assert!(!world.is_inside_solid(at(d.center_m, along, d.width_m / 2.0 - 0.01)));
            assert!(world.is_inside_solid(at(d.center_m, along, d.width_m / 2.0 + 0.01)));
            assert!(world.is_inside_solid(at(d.center_m, along, -d.width_m / 2.0 - 0.01)));
        }
    }
}

#[test]
fn settings_outside_their_bounds_are_refused() {
    let bad = |spec: GenSpec| GenSettings::try_from(&spec).unwrap_err();
    assert!(matches!(
        bad(GenSpec {
            size_m: (0.0, 5.0),
            ..GenSpec::default()
        }),
        GenError::OutOfRange(e) if e.field == "size_m.0"
    ));
    assert!(matches!(
        bad(GenSpec {
            indent_depths_m: vec![0.2, 3.0],
            ..GenSpec::default()
        }),
        GenError::OutOfRange(e) if e.field == "indent_depths_m[1]"
    ));
    let s = GenSettings::try_from(&GenSpec {
        rooms: Some(10_000),
        ..GenSpec::default()
    })
    .unwrap();
    assert!(matches!(
        FloorPlan::generate(&s, 1),
        Err(GenError::Rooms { rooms: 10_000, .. })
    ));
    // The asked count is met exactly.
    let s = GenSettings::try_from(&GenSpec {
        rooms: Some(9),
        ..GenSpec::default()
    })
    .unwrap();
    assert_eq!(FloorPlan::generate(&s, 1).unwrap().rooms.len(), 9);
}

fn gen_world(args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .arg("gen-world")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn cli_refuses_to_overwrite_and_refuses_bad_options() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("floor.ron");
    std::fs::write(&out, "keep me").unwrap();
    let run = gen_world(&["--seed", "1"], &out);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("already exists"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    assert!(!dir.path().join("floor.scenario.ron").exists());
    // A companion in the way also stops it, before anything is written.
    let other = dir.path().join("other.ron");
    std::fs::write(dir.path().join("other.plan.json"), "{}").unwrap();
    assert_eq!(gen_world(&["--seed", "1"], &other).status.code(), Some(2));
    assert!(!other.exists());

    let fresh = dir.path().join("fresh.ron");
    for (args, says) in [
        (&["--seed", "1", "--size", "0x5"][..], "size_m.0"),
        (&["--seed", "1", "--rooms", "100000"][..], "rooms"),
        (&["--seed", "1", "--size", "forty"][..], "WIDTHxHEIGHT"),
        (
            &["--seed", "1", "--indent-depths", "0.2,5"][..],
            "indent_depths_m[1]",
        ),
    ] {
        let run = gen_world(args, &fresh);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!fresh.exists());
    }
}

#[test]
fn the_robot_drives_the_tour_without_a_collision() {
    let dir = tempfile::tempdir().unwrap();
    for seed in [1, 2] {
        let plan = plan((40.0, 30.0), seed);
        std::fs::write(dir.path().join("floor.ron"), plan.world_ron(&[])).unwrap();
        let path = dir.path().join("floor.scenario.ron");
        std::fs::write(&path, plan.scenario_ron("floor.ron", &[])).unwrap();
        let mut scenario = Scenario::load(&path).unwrap();
        scenario.config.laser.noise.enabled = false;
        scenario.config.odometry.noise = false;
        scenario.set_duration(40.0).unwrap();
        let mut sim = scenario.simulation().unwrap();
        let collisions: Vec<SimEvent> = sim
            .by_ref()
            .filter(|e| matches!(e, SimEvent::Collision(_)))
            .collect();
        assert!(collisions.is_empty(), "seed {seed}: {collisions:?}");
        assert!(sim.stats().distance_m > 10.0, "{:?}", sim.stats());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Any settings within their bounds give a world that loads, a free tour through every room
    /// and, when rooms are asked for, exactly that many or a `Rooms` error.
    #[test]
    fn any_valid_settings_give_a_valid_floor(
        seed in any::<u64>(),
        w in 12.0..120.0f64,
        h in 12.0..80.0f64,
        corridor_width_m in 1.5..5.0f64,
        door_width_m in 0.8..2.0f64,
        rooms in proptest::option::of(0usize..200),
    ) {
        let spec = GenSpec {
            size_m: (w, h),
            rooms,
            corridor_width_m,
            door_width_m,
            ..GenSpec::default()
        };
        let s = GenSettings::try_from(&spec).unwrap();
        match FloorPlan::generate(&s, seed) {
            Err(GenError::Rooms { min, max, .. }) => {
                let k = rooms.unwrap_or(0);
                prop_assert!(k < min || k > max);
            }
            Err(e) => prop_assert!(false, "{e}"),
            Ok(plan) => {
                if let Some(k) = rooms {
                    prop_assert_eq!(plan.rooms.len(), k);
                }
                let dir = tempfile::tempdir().unwrap();
                let world = load_world(dir.path(), &plan);
                assert_tour_free(&plan, &world);
                for (r, room) in plan.rooms.iter().enumerate() {
                    prop_assert!(inside(room.rect_m, plan.tour_m[plan.room_visits[r]]));
                }
            }
        }
    }
}
