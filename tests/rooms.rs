//! Rooms and doors from the skeleton, and the room segmentation benchmark's scores.

use std::path::Path;

use thinmap::navigation::NavMap;
use thinmap::ron_file::RonFile;
use thinmap::rooms::{
    score_segmentation, segment_rooms, truth_rooms, RoomGraph, RoomSettings, RoomsJson,
};
use thinmap::study::{run_rooms_study, RoomsRow};
use thinmap::world::{World, WorldSpec};

fn world(ron: &str) -> World {
    let path = Path::new("test world");
    let spec: WorldSpec = RonFile::from_text(path, ron)
        .parse(&ron::Options::default())
        .expect("the test world parses");
    World::from_spec(&spec, path).expect("the test world is valid")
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
    let rooms = segment_rooms(
        &map.free,
        &map.occupied,
        &map.frame,
        RoomGraph::Thinning,
        &RoomSettings::default(),
    )
    .unwrap();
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

/// The shared plans: the bars, reported. Known failures (docs/findings.md, rooms):
/// precision stays under 95 % without furniture and 94 % with, as the thinning graph cuts no
/// open-fronted cubicle from the corridor before it.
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
    assert!(mean(false, |r| r.score.recall) >= 0.95);
    assert!(mean(true, |r| r.score.recall) >= 0.87);
    let precision = (
        mean(false, |r| r.score.precision),
        mean(true, |r| r.score.precision),
    );
    assert!(
        precision.0 < 0.95 && precision.1 < 0.94,
        "fixed? precision {precision:?}"
    );
    assert!(
        precision.0 > 0.90 && precision.1 > 0.88,
        "worse: precision {precision:?}"
    );
}
