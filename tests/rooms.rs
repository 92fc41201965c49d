//! Rooms and doors from the skeleton, and the room segmentation benchmark's scores.

use thinmap::navigation::NavMap;
use thinmap::ron_file::RonFile;
use thinmap::rooms::{
    score_segmentation, segment_rooms, truth_rooms, Door, RoomGraph, RoomSettings, Rooms, RoomsJson,
};
use thinmap::study::{run_rooms_study, RoomsRow};
use thinmap::world::{World, WorldSpec};

use crate::world_of as world;

/// The rooms of the thinning graph with the default settings.
fn thinning_rooms(map: &NavMap) -> Rooms {
    segment_rooms(
        &map.free,
        &map.occupied,
        &map.frame,
        RoomGraph::Thinning,
        &RoomSettings::default(),
    )
    .unwrap()
}

fn door_middle(door: &Door) -> [f64; 2] {
    let [a, b] = door.ends_m;
    [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
}

#[test]
fn two_rooms_and_one_door_of_its_width() {
    // Two 5 m × 4 m rooms; the wall between them has a 1 m door at y 1.5 to 2.5.
    let two = world(
        "(walls: [(points: [(0, 0), (10, 0), (10, 4), (0, 4)], thickness: 0.2, closed: true), \
         (points: [(5, 0), (5, 1.5)]), (points: [(5, 2.5), (5, 4)])])",
    );
    let map = NavMap::of_world(&two, 0.05);
    for graph in [RoomGraph::Thinning, RoomGraph::GridGvd] {
        let rooms = segment_rooms(
            &map.free,
            &map.occupied,
            &map.frame,
            graph,
            &RoomSettings::default(),
        )
        .unwrap();
        assert_eq!(rooms.count, 2, "{graph:?}");
        assert_eq!(rooms.doors.len(), 1, "{graph:?}: {:?}", rooms.doors);
        let door = &rooms.doors[0];
        assert!(
            (door.width_m - 1.0).abs() <= 0.1,
            "{graph:?}: {} m",
            door.width_m
        );
        let middle = [
            (door.ends_m[0][0] + door.ends_m[1][0]) / 2.0,
            (door.ends_m[0][1] + door.ends_m[1][1]) / 2.0,
        ];
        assert!(
            (middle[0] - 5.0).abs() <= 0.2 && (middle[1] - 2.0).abs() <= 0.2,
            "{middle:?}"
        );
        let json = RoomsJson::of(&rooms);
        assert_eq!(
            json.doors[0].rooms.iter().filter(|&&r| r != 0).count(),
            2,
            "the door joins both rooms"
        );
        // Inside the walls (0.2 m outer, 0.1 m between): 4.85 m × 3.8 m.
        for room in &json.rooms {
            assert!((room.area_m2 - 18.43).abs() < 0.3, "{} m²", room.area_m2);
            assert_eq!(room.doors, vec![0]);
        }
    }
}

#[test]
fn an_open_hall_is_one_room_with_no_door() {
    let hall = world("(walls: [(points: [(0, 0), (12, 0), (12, 8), (0, 8)], thickness: 0.2, closed: true)], boxes: [(center: (6, 4), size: (1, 1))])");
    let map = NavMap::of_world(&hall, 0.05);
    let rooms = thinning_rooms(&map);
    assert_eq!((rooms.count, rooms.doors.len()), (1, 0));
}

#[test]
fn the_benchmarks_scores_are_its_overlap_shares() {
    // Truth: two rooms of 200 pixels. Found: one room over both: recall 1/2 + 1/2 over the
    // truth's rooms... each truth room is wholly in the found one (recall 1), the found room is
    // half in its best truth room (precision 0.5). A 50-pixel scrap counts on neither side.
    let truth: Vec<u32> = (0..450)
        .map(|i| {
            if i < 200 {
                1
            } else if i < 400 {
                2
            } else {
                3
            }
        })
        .collect();
    let found: Vec<u32> = (0..450).map(|i| if i < 400 { 7 } else { 9 }).collect();
    let score = score_segmentation(&truth, &found);
    assert_eq!((score.truth_rooms, score.found_rooms), (2, 1));
    assert!((score.recall - 1.0).abs() < 1e-12);
    assert!((score.precision - 0.5).abs() < 1e-12);
    // And the other way round.
    let score = score_segmentation(&found, &truth);
    assert!((score.recall - 0.5).abs() < 1e-12 && (score.precision - 1.0).abs() < 1e-12);
}

#[test]
fn ground_truth_rooms_are_8_connected_white_regions() {
    // Two white squares touching at a corner are one room; a grey line splits the other.
    let art = ["WW..WW.WW", "WW..WWgWW", "..WW..gWW", "..WW....."];
    let w = art[0].len();
    let grey: Vec<u8> = art
        .iter()
        .flat_map(|row| {
            row.chars().map(|c| match c {
                'W' => 255,
                'g' => 250,
                _ => 0,
            })
        })
        .collect();
    let labels = truth_rooms(&grey, w, art.len());
    let at = |c: usize, r: usize| labels[r * w + c];
    assert_eq!(at(0, 0), at(2, 2), "diagonal neighbours join");
    assert_eq!(at(4, 0), at(2, 2));
    assert_ne!(at(7, 0), at(4, 0), "250 is not white");
    assert_eq!(at(6, 1), 0);
}

/// The shared plans: the bars (at or above Voronoi segmentation as Bormann et al.
/// publish it): recall 95 % and precision 95 % without furniture, 87 % and 94 % with.
#[test]
fn the_shared_plans_segment_fast_with_high_recall() {
    let rows =
        run_rooms_study(&crate::shared_path("data/rooms"), &RoomSettings::default()).unwrap();
    let mean = |furniture: bool, f: fn(&RoomsRow) -> f64| {
        let of: Vec<&RoomsRow> = rows
            .iter()
            .filter(|r| r.graph == RoomGraph::Thinning && r.furniture == furniture)
            .collect();
        assert_eq!(of.len(), 10);
        of.iter().map(|r| f(r)).sum::<f64>() / of.len() as f64
    };
    let plain = (
        mean(false, |r| r.score.recall),
        mean(false, |r| r.score.precision),
    );
    let furnished = (
        mean(true, |r| r.score.recall),
        mean(true, |r| r.score.precision),
    );
    assert!(
        plain.0 >= 0.95 && plain.1 >= 0.95,
        "without furniture: {plain:?}"
    );
    assert!(
        furnished.0 >= 0.87 && furnished.1 >= 0.94,
        "with furniture: {furnished:?}"
    );
}

/// The world's doorways, from its file: where an open wall's end looks, along the wall, onto
/// another solid 0.7 to 1.6 m away, the doorway is the gap between (its middle returned).
fn doorways(spec: &WorldSpec, world: &World) -> Vec<[f64; 2]> {
    let mut found: Vec<[f64; 2]> = Vec::new();
    for wall in spec
        .walls
        .iter()
        .filter(|w| !w.closed && w.points.len() >= 2)
    {
        let p: Vec<[f64; 2]> = wall.points.iter().map(|&(x, y)| [x, y]).collect();
        let n = p.len();
        for (end, before) in [(p[0], p[1]), (p[n - 1], p[n - 2])] {
            let d = [end[0] - before[0], end[1] - before[1]];
            let len = d[0].hypot(d[1]);
            let d = [d[0] / len, d[1] / len];
            let hit = (world.solids.iter().flat_map(|s| &s.boundary))
                .filter_map(|seg| ray_hit(end, d, seg.a, seg.b))
                .filter(|&t| t > 1e-6)
                .fold(f64::INFINITY, f64::min);
            if (0.7..=1.6).contains(&hit) {
                let middle = [end[0] + d[0] * hit / 2.0, end[1] + d[1] * hit / 2.0];
                if !found
                    .iter()
                    .any(|m| (m[0] - middle[0]).hypot(m[1] - middle[1]) < 0.3)
                {
                    found.push(middle);
                }
            }
        }
    }
    found
}

/// Where the ray `from + t·d` crosses the segment `a`–`b`, as `t`.
fn ray_hit(from: [f64; 2], d: [f64; 2], a: [f64; 2], b: [f64; 2]) -> Option<f64> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let denominator = d[0] * e[1] - d[1] * e[0];
    if denominator.abs() < 1e-12 {
        return None;
    }
    let w = [a[0] - from[0], a[1] - from[1]];
    let t = (w[0] * e[1] - w[1] * e[0]) / denominator;
    let u = (w[0] * d[1] - w[1] * d[0]) / denominator;
    (t >= 0.0 && (-1e-9..=1.0 + 1e-9).contains(&u)).then_some(t)
}

#[test]
fn the_offices_doors_are_its_doorways() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/office.ron");
    let spec: WorldSpec = RonFile::read(&path)
        .unwrap()
        .parse(&ron::Options::default())
        .unwrap();
    let office = World::from_spec(&spec, &path).unwrap();
    // The map is the world at time 0, when door_b is still shut: its doorway is no way through.
    let (truth, shut): (Vec<[f64; 2]>, Vec<[f64; 2]>) =
        (doorways(&spec, &office).into_iter()).partition(|&m| !office.is_inside_solid_at(m, 0.0));
    assert!(
        truth.len() >= 4 && shut.len() == 1,
        "the office's doorways: {truth:?}, {shut:?}"
    );
    let map = NavMap::of_world(&office, 0.05);
    let rooms = thinning_rooms(&map);
    let middles: Vec<[f64; 2]> = rooms.doors.iter().map(door_middle).collect();
    let near = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) <= 0.2;
    let missed: Vec<_> = truth
        .iter()
        .filter(|t| !middles.iter().any(|m| near(m, t)))
        .collect();
    let stray: Vec<_> = middles
        .iter()
        .filter(|m| !truth.iter().any(|t| near(m, t)))
        .collect();
    assert!(
        missed.is_empty(),
        "doorways without a door within 0.2 m: {missed:?}"
    );
    // No door in the corridor (y 5 to 7) or anywhere else: the 0.9 m gaps between desk_a and
    // room A's wall and between sofa_c and room C's wall are a doorway's width, but the free
    // space goes round the desk and the sofa, so they join no two rooms.
    assert!(stray.is_empty(), "doors at no doorway: {stray:?}");
}

#[test]
fn a_replay_with_rooms_on_writes_them_beside_its_graph_and_into_it() {
    let dir = tempfile::tempdir().unwrap();
    let settings = dir.path().join("rooms.ron");
    std::fs::write(&settings, "(rooms: true)").unwrap();
    let log = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/carmen/intel_first_200.log.gz");
    let narrow = dir.path().join("narrow.ron");
    std::fs::write(&narrow, "(rooms: true, room_settings: (door_max_m: 0.75))").unwrap();
    let replay = |out: &std::path::Path, with: Option<&std::path::Path>| {
        let mut args = vec![
            "replay",
            log.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-mcap",
        ];
        if let Some(settings) = with {
            args.extend(["--settings", settings.to_str().unwrap()]);
        }
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_thinmap"))
            .args(&args)
            .output()
            .unwrap();
        assert!(
            run.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    };
    let (on, off) = (dir.path().join("on"), dir.path().join("off"));
    replay(&on, Some(&settings));
    replay(&off, None);
    // The room settings reach the stage: doors no wider than 0.75 m, fewer of them.
    replay(&dir.path().join("narrow"), Some(&narrow));
    let doors_of = |out: &str| -> Vec<f64> {
        let text = std::fs::read_to_string(dir.path().join(out).join("rooms.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        (json["doors"].as_array().unwrap().iter())
            .map(|d| d["width_m"].as_f64().unwrap())
            .collect()
    };
    let (wide, narrow) = (doors_of("on"), doors_of("narrow"));
    assert!(
        narrow.len() < wide.len() && narrow.iter().all(|&w| w <= 0.75),
        "{narrow:?} against {wide:?}"
    );
    assert!(!off.join("rooms.json").exists(), "rooms are asked for");
    // rooms.png: 16-bit grey labels, the size of map.pgm.
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(on.join("rooms.png")).unwrap(),
    ));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Grayscale, png::BitDepth::Sixteen)
    );
    let map = thinmap::io::map_server::load_map_server(&on.join("map.yaml")).unwrap();
    assert_eq!(
        (info.width as usize, info.height as usize),
        (map.frame.width, map.frame.height)
    );
    assert!(on.join("rooms_overlay.png").exists());
    let rooms: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(on.join("rooms.json")).unwrap()).unwrap();
    let graph: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(on.join("graph.json")).unwrap()).unwrap();
    crate::check_graph_schema(&graph).expect("graph.json with rooms meets its schema");
    let kind_count = |kind: &str| {
        graph["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|n| n["kind"] == kind)
            .count()
    };
    assert_eq!(kind_count("room"), rooms["rooms"].as_array().unwrap().len());
    assert_eq!(kind_count("door"), rooms["doors"].as_array().unwrap().len());
    assert!(kind_count("room") >= 1);
    // Without rooms the graph is the same but for them.
    let plain: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(off.join("graph.json")).unwrap()).unwrap();
    let skeleton = |g: &serde_json::Value| {
        (g["nodes"].as_array().unwrap().iter())
            .filter(|n| n["kind"] != "room" && n["kind"] != "door")
            .cloned()
            .collect::<Vec<_>>()
    };
    assert_eq!(skeleton(&graph), skeleton(&plain));
}

/// A generated floor's segmentation against the generator's truth.
struct FloorScore {
    recall: f64,
    precision: f64,
    /// Doors of the plan with no door found within 0.2 m of their middle.
    missed: usize,
    /// Doors found in a corridor (0.3 m or more inside its walls) at no door of the plan.
    in_corridors: usize,
    /// Rooms found that no door of rooms.json leads into.
    doorless: usize,
}

/// Floors nobody tuned on: generated offices (rooms off corridors, doors of the generator's
/// widths), with furniture and without. Truth: each room's free cells a room, the corridors' one
/// more; the doorways' own cells belong to neither.
fn generated_floor(seed: u64, furniture: bool, door_width_m: f64) -> FloorScore {
    use thinmap::gen::{FloorPlan, GenSettings, GenSpec};
    let spec = GenSpec {
        size_m: (30.0, 20.0),
        door_width_m,
        furniture,
        ..GenSpec::default()
    };
    let plan = FloorPlan::generate(&GenSettings::try_from(&spec).unwrap(), seed).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("floor.ron");
    std::fs::write(&path, plan.world_ron(&[])).unwrap();
    let map = NavMap::of_world(&World::load(&path).unwrap(), 0.05);
    let rooms = thinning_rooms(&map);
    let f = &map.frame;
    let inside = |r: &[f64; 4], p: [f64; 2], margin: f64| {
        (r[0] + margin..=r[2] - margin).contains(&p[0])
            && (r[1] + margin..=r[3] - margin).contains(&p[1])
    };
    let truth: Vec<u32> = (0..f.width * f.height)
        .map(|i| {
            let (c, r) = (i % f.width, i / f.width);
            if !map.free.get(c, r) {
                return 0;
            }
            let p = f.cell_center_in_world(c, r);
            match plan
                .rooms
                .iter()
                .position(|room| inside(&room.rect_m, p, 0.0))
            {
                Some(k) => k as u32 + 1,
                None if plan.corridors.iter().any(|c| inside(&c.rect_m, p, 0.0)) => {
                    plan.rooms.len() as u32 + 1
                }
                None => 0,
            }
        })
        .collect();
    let score = score_segmentation(&truth, &rooms.labels);
    let middles: Vec<[f64; 2]> = rooms.doors.iter().map(door_middle).collect();
    let near = |a: &[f64; 2], b: &[f64; 2], within: f64| (a[0] - b[0]).hypot(a[1] - b[1]) <= within;
    let json = RoomsJson::of(&rooms);
    FloorScore {
        doorless: json.rooms.iter().filter(|r| r.doors.is_empty()).count(),
        recall: score.recall,
        precision: score.precision,
        missed: (plan.doors.iter())
            .filter(|d| !middles.iter().any(|m| near(m, &d.center_m, 0.2)))
            .count(),
        in_corridors: (middles.iter())
            .filter(|m| plan.corridors.iter().any(|c| inside(&c.rect_m, **m, 0.3)))
            .filter(|m| !plan.doors.iter().any(|d| near(m, &d.center_m, 0.3)))
            .count(),
    }
}

/// The laws on floors the defaults were not chosen on: every door found, none in a corridor,
/// and every room found entered by one of them; without furniture the rooms are the plan's; with it, no room found spans two
/// (precision), though furniture may split a room where it leaves a doorway's gap to a wall.
#[test]
fn generated_floors_segment_into_their_rooms() {
    let mut furnished_recall = Vec::new();
    for seed in 1..=6 {
        for door_width_m in [0.8, 1.0, 1.4] {
            for furniture in [false, true] {
                let s = generated_floor(seed, furniture, door_width_m);
                let case = format!("seed {seed}, doors {door_width_m} m, furniture {furniture}");
                assert_eq!(
                    (s.missed, s.in_corridors, s.doorless),
                    (0, 0, 0),
                    "{case}: doors missed, in corridors; rooms without a door"
                );
                assert!(s.precision >= 0.99, "{case}: precision {}", s.precision);
                match furniture {
                    false => assert!(s.recall >= 0.99, "{case}: recall {}", s.recall),
                    true => furnished_recall.push(s.recall),
                }
            }
        }
    }
    let mean = furnished_recall.iter().sum::<f64>() / furnished_recall.len() as f64;
    assert!(mean >= 0.9, "furnished floors' recall {mean}");
}

/// `thinmap rooms`'s flags set what a door is: a 1.2 m doorway between two rooms is a door by
/// default and none with `--door-max 1`.
#[test]
fn the_rooms_commands_flags_set_the_door_range() {
    // Two 4 m × 3 m rooms at 5 cm, a one-pixel wall round them and between them with a 1.2 m
    // (24 pixel) gap.
    let (w, h) = (161, 61);
    let mut text = format!("P2 {w} {h} 255\n");
    for row in 0..h {
        let line: Vec<&str> = (0..w)
            .map(|col| {
                let border = row == 0 || col == 0 || row == h - 1 || col == w - 1;
                let divider = col == 80 && !(18..42).contains(&row);
                match border || divider {
                    true => "0",
                    false => "255",
                }
            })
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("two.pgm");
    std::fs::write(&map, text).unwrap();
    let rooms_with = |flags: &[&str]| -> (usize, usize) {
        let out = dir.path().join(format!("out{}", flags.len()));
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_thinmap"))
            .args([
                "rooms",
                map.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .args(flags)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let text = std::fs::read_to_string(out.join("rooms.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        (
            json["rooms"].as_array().unwrap().len(),
            json["doors"].as_array().unwrap().len(),
        )
    };
    assert_eq!(rooms_with(&[]), (2, 1));
    assert_eq!(rooms_with(&["--door-max", "1"]), (1, 0));
}
