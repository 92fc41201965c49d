//! Integration tests: mapping (local thinning merged into the global graph) on synthetic scans.

mod laws;
pub mod world;

use laws::{assert_ids_stable, assert_merge_laws, snapshot};
use thinmap::geom::Pose2;
use thinmap::grid::EvictedCells;
use thinmap::mapping::{GraphSummary, IncrementalVsBatch, Mapper};
use world::{config, drive, map_drive, World};

/// A 2 m corridor round a 10 m × 6 m block.
fn ring_world() -> World {
    World::default()
        .rect([0.0, 0.0], [14.0, 10.0])
        .rect([2.0, 2.0], [12.0, 8.0])
}

const RING_TOUR: [[f64; 2]; 6] = [
    [1.0, 1.0],
    [13.0, 1.0],
    [13.0, 9.0],
    [1.0, 9.0],
    [1.0, 1.0],
    [4.0, 1.0],
];

#[test]
fn a_loop_round_a_block_is_one_cycle_like_batch() {
    let world = ring_world();
    let poses = drive(&RING_TOUR, 0.1);
    let closed_at = poses.len() - 20;
    let (mut scan, mut flicker_after_close) = (0, 0);
    let mapper = map_drive(&world, &poses, config(false), |_, stats| {
        assert_eq!(stats.merge.repairs, 0);
        scan += 1;
        if scan > closed_at {
            flicker_after_close += stats.merge.nodes_appeared() + stats.merge.nodes_vanished();
        }
    });
    assert_merge_laws(&mapper);
    let graph = mapper.graph();
    let batch = mapper.batch_graph();
    let comparison = IncrementalVsBatch::compare(&graph, &batch);
    eprintln!(
        "{:?} {:?} {comparison:?}",
        GraphSummary::of(&graph),
        GraphSummary::of(&batch)
    );
    assert_eq!(graph.cycle_rank(), 1);
    assert!(comparison.cycle_rank_equal);
    // Once the loop has closed, driving on re-derives its node in place: no flicker.
    assert_eq!(flicker_after_close, 0, "nodes appeared or vanished");
    assert!(comparison.hausdorff_m <= 0.2, "{comparison:?}");
}

/// Drifted poses: the heading off by `deg_per_m` for every metre driven, the position
/// carried along with it, as odometry drifts.
pub fn drifted(truth: &[Pose2], deg_per_m: f64) -> Vec<Pose2> {
    let mut poses = vec![truth[0]];
    let mut theta_off = 0.0;
    for pair in truth.windows(2) {
        let step = pair[0].inverse().compose(&pair[1]);
        theta_off += deg_per_m.to_radians() * step.x.hypot(step.y);
        let last = *poses.last().unwrap();
        let mut next = last.compose(&step);
        next.theta = pair[1].theta + theta_off;
        poses.push(next);
    }
    poses
}

/// A drifted loop's two ends meet beside each other: the ring the first lap closed gets a
/// junction and a spur far from its node, which must then go (it once stayed: three nodes where
/// the skeleton has two).
#[test]
fn a_ring_whose_chain_gets_a_junction_loses_its_ring_node() {
    let world = ring_world();
    let truth = drive(&RING_TOUR, 0.1);
    let placed = drifted(&truth, 0.01);
    let mut mapper = Mapper::new(evicting(EvictedCells::RunLength));
    for (i, (&true_pose, &pose)) in truth.iter().zip(&placed).enumerate() {
        mapper.process(&world::frame(&world, true_pose, i as f64 * 0.1), pose);
        assert_merge_laws(&mapper);
    }
}

/// A scan that leaves the skeleton as it was re-traces nothing: the merge re-derives the nodes
/// around the cells that changed, not the whole zone the scan thinned.
#[test]
fn a_scan_that_changes_no_skeleton_cell_retraces_nothing() {
    let world = ring_world();
    let poses = drive(&RING_TOUR, 0.1);
    let mut mapper = map_drive(&world, &poses, config(false), |_, _| {});
    let last = *poses.last().unwrap();
    let before = snapshot(&mapper);
    // The same view again: the zone is thinned anew each time, and nothing in it changes.
    for i in 0..3 {
        let stats = mapper.process(&world::frame(&world, last, 1e4 + f64::from(i)), last);
        assert!(stats.zone.is_some());
        assert_eq!(stats.dirty, None, "scan {i} again");
    }
    assert_eq!(snapshot(&mapper), before, "no node moved or changed its id");
    assert_merge_laws(&mapper);
}

#[test]
fn merge_laws_hold_after_every_scan() {
    for (world, tour) in [
        (ring_world(), &RING_TOUR[..]),
        (two_block_world(), &TWO_BLOCK_TOUR[..]),
    ] {
        merge_laws_along(&world, tour);
    }
}

fn merge_laws_along(world: &World, tour: &[[f64; 2]]) {
    let world = world.clone();
    let poses = drive(tour, 0.25);
    let mut mapper = thinmap::mapping::Mapper::new(config(true));
    for (i, &pose) in poses.iter().enumerate() {
        let before = snapshot(&mapper);
        let stats = mapper.process(&world::frame(&world, pose, i as f64), pose);
        assert_eq!(stats.merge.repairs, 0, "scan {i}");
        assert_merge_laws(&mapper);
        assert_ids_stable(&before, &mapper, &stats);
    }
}

/// Two blocks in a 20 m × 12 m floor: a ring corridor and a cross corridor between the blocks,
/// so two T junctions and two independent cycles.
fn two_block_world() -> World {
    World::default()
        .rect([0.0, 0.0], [20.0, 12.0])
        .rect([2.0, 2.0], [8.0, 10.0])
        .rect([10.0, 2.0], [18.0, 10.0])
}

const TWO_BLOCK_TOUR: [[f64; 2]; 8] = [
    [1.0, 1.0],
    [19.0, 1.0],
    [19.0, 11.0],
    [1.0, 11.0],
    [1.0, 1.0],
    [9.0, 1.0],
    [9.0, 11.0],
    [12.0, 11.0],
];

fn shifted_tour(tour: &[[f64; 2]], offset: [f64; 2]) -> Vec<[f64; 2]> {
    tour.iter()
        .map(|p| [p[0] + offset[0], p[1] + offset[1]])
        .collect()
}

/// Junction positions, sorted, moved back by `offset`.
fn junctions(graph: &thinmap::topology::Graph, offset: [f64; 2]) -> Vec<[f64; 2]> {
    let mut points: Vec<[f64; 2]> = graph
        .nodes
        .iter()
        .filter(|n| n.kind == thinmap::topology::NodeKind::Junction)
        .map(|n| [n.position_m[0] - offset[0], n.position_m[1] - offset[1]])
        .collect();
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points
}

#[test]
fn shifting_the_world_moves_the_graph() {
    let world = two_block_world();
    let map = |offset: [f64; 2]| {
        let poses = drive(&shifted_tour(&TWO_BLOCK_TOUR, offset), 0.1);
        map_drive(&world.shifted(offset), &poses, config(true), |_, _| {}).graph()
    };
    let reference = map([0.0, 0.0]);
    let summary = GraphSummary::of(&reference);
    eprintln!("reference {summary:?}");
    assert_eq!(summary.cycles, 2);
    for offset in [[3.37, -7.91], [0.05, 0.05], [-12.34, 5.55], [9.96, 9.96]] {
        let graph = map(offset);
        let moved = GraphSummary::of(&graph);
        eprintln!("{offset:?} {moved:?}");
        assert_eq!(moved.junctions, summary.junctions, "{offset:?}");
        assert_eq!(moved.edges, summary.edges, "{offset:?}");
        assert_eq!(moved.cycles, summary.cycles, "{offset:?}");
        for (a, b) in junctions(&reference, [0.0, 0.0])
            .iter()
            .zip(junctions(&graph, offset))
        {
            let d = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(d <= 0.3, "{offset:?}: junction {a:?} moved to {b:?}");
        }
    }
}

/// Maps `world` along `tour` with eviction off; the incremental graph's summary, after checking
/// it against batch thinning of the same grid.
fn incremental_like_batch(world: &World, tour: &[[f64; 2]]) -> GraphSummary {
    let mapper = map_drive(world, &drive(tour, 0.1), config(false), |_, s| {
        assert_eq!(s.merge.repairs, 0)
    });
    assert_merge_laws(&mapper);
    let graph = mapper.graph();
    let batch = mapper.batch_graph();
    let comparison = IncrementalVsBatch::compare(&graph, &batch);
    eprintln!(
        "{:?} {:?} {comparison:?}",
        GraphSummary::of(&graph),
        GraphSummary::of(&batch)
    );
    assert!(comparison.cycle_rank_equal, "{comparison:?}");
    assert_eq!(comparison.junctions_incremental, comparison.junctions_batch);
    assert!(comparison.hausdorff_m <= 0.2, "{comparison:?}");
    GraphSummary::of(&graph)
}

#[test]
fn a_wall_on_a_window_seam_is_invisible() {
    // 10 m windows: the corridor's lower wall lies on the seam y = 10 m and it crosses x = 10 m.
    let corridor = World::default().rect([1.0, 10.0], [19.0, 12.0]);
    let tour = [[2.0, 11.0], [18.0, 11.0]];
    let on_seam = incremental_like_batch(&corridor, &tour);
    let offset = [0.43, 0.37];
    let off_seam = incremental_like_batch(&corridor.shifted(offset), &shifted_tour(&tour, offset));
    assert_eq!(on_seam, off_seam);
    assert_eq!((on_seam.junctions, on_seam.cycles), (0, 0));
}

/// Two 2 m corridors crossing at `centre`, 16 m long each.
fn crossing(centre: [f64; 2]) -> (World, Vec<[f64; 2]>) {
    let [cx, cy] = centre;
    let mut world = World::default();
    for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
        // Each quadrant's corner walls, and the corridor end caps.
        let corner = [cx + sx, cy + sy];
        world = world
            .wall(corner, [cx + 8.0 * sx, cy + sy])
            .wall(corner, [cx + sx, cy + 8.0 * sy]);
    }
    for (dx, dy) in [(8.0, 0.0), (-8.0, 0.0), (0.0, 8.0), (0.0, -8.0)] {
        let (ex, ey) = (cx + dx, cy + dy);
        let (px, py) = (dy.signum().abs(), dx.signum().abs());
        world = world.wall([ex - px, ey - py], [ex + px, ey + py]);
    }
    let tour = vec![
        [cx - 7.0, cy],
        [cx + 7.0, cy],
        [cx, cy],
        [cx, cy - 7.0],
        [cx, cy + 7.0],
    ];
    (world, tour)
}

#[test]
fn a_corridor_crossing_a_four_window_corner() {
    // The same crossing at the corner of four windows and inside one: the same meet point(s)
    // at the centre (the corridor caps' forks depend on how the caps fall on the cells).
    let central = |centre: [f64; 2]| {
        let (world, tour) = crossing(centre);
        let mapper = map_drive(&world, &drive(&tour, 0.1), config(false), |_, _| {});
        let graph = mapper.graph();
        eprintln!("{:?}", junctions(&graph, centre));
        let summary = incremental_like_batch(&world, &tour);
        assert_eq!(summary.cycles, 0);
        junctions(&graph, centre)
            .into_iter()
            .filter(|p| p[0].hypot(p[1]) < 2.0)
            .collect::<Vec<_>>()
    };
    let at_corner = central([10.0, 10.0]);
    let inside = central([15.55, 14.45]);
    assert!(!at_corner.is_empty());
    assert_eq!(at_corner.len(), inside.len());
    for (a, b) in at_corner.iter().zip(&inside) {
        assert!((a[0] - b[0]).hypot(a[1] - b[1]) <= 0.3, "{a:?} vs {b:?}");
    }
}

#[test]
fn eviction_bounds_grid_memory_and_a_revisit_lays_no_second_corridor() {
    // A 100 m corridor, driven to the far end and back: every window leaves the robot's
    // neighbourhood (20 m) and drops its grid, then is seen again with an empty grid.
    let world = World::default().rect([0.0, 0.0], [100.0, 2.0]);
    let tour = [[1.0, 1.0], [99.0, 1.0], [1.0, 1.0]];
    let mut scans = 0;
    let mapper = map_drive(&world, &drive(&tour, 0.2), config(true), |m, s| {
        assert_eq!(s.merge.repairs, 0);
        scans += 1;
        if scans % 50 == 0 {
            assert_merge_laws(m);
        }
    });
    assert_merge_laws(&mapper);
    let memory = mapper.memory();
    eprintln!("{memory:?} {:?}", GraphSummary::of(&mapper.graph()));
    // Within 20 m of the robot along a corridor of windows one high: at most 6 windows a row,
    // the corridor's two rows (y < 0 holds the lower wall's far side).
    assert!(memory.windows_with_grid_max <= 12, "{memory:?}");
    assert!(memory.windows_total >= 20, "{memory:?}");
    assert!(
        memory.grid_bytes_peak * 2 <= memory.grid_bytes_full,
        "{memory:?}"
    );
    assert!(
        memory.topology_bytes * 20 <= memory.grid_bytes_full,
        "{memory:?}"
    );
    let band = thinmap::grid::CellRect {
        min: thinmap::grid::CellIndex::new(50, 0),
        max: thinmap::grid::CellIndex::new(950, 19),
    };
    assert!(
        laws::max_cells_per_column(&mapper, band) <= 2,
        "one corridor line"
    );
    let summary = GraphSummary::of(&mapper.graph());
    assert_eq!((summary.junctions, summary.cycles), (0, 0), "{summary:?}");
}

mod random {
    //! The merge laws on random worlds and random poses: scans from anywhere, through walls
    //! included, so the skeleton changes in every way a scan can change it.

    use proptest::prelude::*;

    use super::laws::{assert_ids_stable, assert_merge_laws, snapshot};
    use super::world::{config, drive, frame, map_drive, World};
    use thinmap::geom::Pose2;
    use thinmap::grid::EvictedCells;
    use thinmap::mapping::{IncrementalVsBatch, Mapper, MappingConfig, MappingSettings};

    /// Boxes in a 20 × 14 m room and a drive through it.
    fn world_and_waypoints() -> impl Strategy<Value = (World, Vec<[f64; 2]>)> {
        let boxes =
            prop::collection::vec((1.0..18.0f64, 1.0..12.0f64, 0.3..3.0f64, 0.3..3.0f64), 0..6);
        let waypoints = prop::collection::vec((0.5..19.5f64, 0.5..13.5f64), 2..6);
        (boxes, waypoints).prop_map(|(boxes, waypoints)| {
            let mut world = World::default().rect([0.0, 0.0], [20.0, 14.0]);
            for (x, y, w, h) in boxes {
                world = world.rect([x, y], [x + w, y + h]);
            }
            (world, waypoints.into_iter().map(|(x, y)| [x, y]).collect())
        })
    }

    fn world_and_poses() -> impl Strategy<Value = (World, Vec<Pose2>)> {
        let boxes =
            prop::collection::vec((1.0..18.0f64, 1.0..12.0f64, 0.3..3.0f64, 0.3..3.0f64), 0..6);
        let poses = prop::collection::vec((0.5..19.5f64, 0.5..13.5f64, -3.1..3.1f64), 5..25);
        (boxes, poses).prop_map(|(boxes, poses)| {
            let mut world = World::default().rect([0.0, 0.0], [20.0, 14.0]);
            for (x, y, w, h) in boxes {
                world = world.rect([x, y], [x + w, y + h]);
            }
            let poses = poses
                .into_iter()
                .map(|(x, y, t)| Pose2::new(x, y, t))
                .collect();
            (world, poses)
        })
    }

    /// A 60 m floor and poses anywhere on it: windows drop their grids and are seen again.
    fn long_world_and_poses() -> impl Strategy<Value = (World, Vec<Pose2>)> {
        let boxes = prop::collection::vec(
            (1.0..58.0f64, 1.0..12.0f64, 0.3..3.0f64, 0.3..3.0f64),
            0..10,
        );
        let poses = prop::collection::vec((0.5..59.5f64, 0.5..13.5f64, -3.1..3.1f64), 5..30);
        (boxes, poses).prop_map(|(boxes, poses)| {
            let mut world = World::default().rect([0.0, 0.0], [60.0, 14.0]);
            for (x, y, w, h) in boxes {
                world = world.rect([x, y], [x + w, y + h]);
            }
            let poses = poses
                .into_iter()
                .map(|(x, y, t)| Pose2::new(x, y, t))
                .collect();
            (world, poses)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

        #[test]
        fn merge_laws_hold_across_evictions_and_revisits(
            (world, poses) in long_world_and_poses(),
            // Windows of every size the store packs, so that chains cross many seams and the
            // decoded windows change often; cells forgotten or kept as states.
            window_cells in prop::sample::select(vec![16u32, 37, 100, 256]),
            states in any::<bool>(),
        ) {
            let mut settings = MappingSettings::default();
            settings.grid.evict_far_windows = true;
            settings.grid.window_cells = window_cells;
            if states {
                settings.grid.evicted_cells = EvictedCells::States;
            }
            let mut mapper = Mapper::new(MappingConfig::try_from(settings).expect("valid settings"));
            for (i, &pose) in poses.iter().enumerate() {
                let before = snapshot(&mapper);
                let stats = mapper.process(&frame(&world, pose, i as f64), pose);
                prop_assert_eq!(stats.merge.repairs, 0);
                assert_merge_laws(&mapper);
                assert_ids_stable(&before, &mapper, &stats);
            }
        }

        #[test]
        fn merge_laws_hold_for_any_scan_sequence((world, poses) in world_and_poses()) {
            let mut mapper = Mapper::new(config(true));
            for (i, &pose) in poses.iter().enumerate() {
                let before = snapshot(&mapper);
                let stats = mapper.process(&frame(&world, pose, i as f64), pose);
                prop_assert_eq!(stats.merge.repairs, 0);
                assert_merge_laws(&mapper);
                assert_ids_stable(&before, &mapper, &stats);
            }
        }
    }

    proptest! {
        // A fixed sample: see the test's note.
        #![proptest_config(ProptestConfig {
            cases: 48,
            rng_seed: proptest::test_runner::RngSeed::Fixed(19),
            ..ProptestConfig::default()
        })]

        /// Along a drive, with the optional `open_free_space` stage on or off, incremental
        /// equals batch (the law: cycle rank equal, Hausdorff within 0.2 m), eviction off,
        /// wherever no scan's zone or margin stopped at its cap: the mapper's regions open and
        /// close holes as the batch does the whole grid. Not a law of every drive: about one
        /// in a thousand fails uncapped (`a_wide_rooms_skeleton_moves_past_the_check_ring`),
        /// so the sample is fixed, and a change of the mapper is judged on the same drives.
        #[test]
        fn incremental_equals_batch_along_a_drive_unless_growth_was_capped(
            (world, waypoints) in world_and_waypoints(),
            opened in any::<bool>(),
        ) {
            let mut settings = MappingSettings::default();
            settings.grid.evict_far_windows = false;
            settings.holes.open_free_space_m = opened.then_some(0.3);
            let config = MappingConfig::try_from(settings).expect("valid settings");
            let mut capped = false;
            let mapper = map_drive(&world, &drive(&waypoints, 0.2), config, |_, stats| {
                assert_eq!(stats.merge.repairs, 0);
                capped |= stats.capped;
            });
            assert_merge_laws(&mapper);
            let versus = IncrementalVsBatch::compare(&mapper.graph(), &mapper.batch_graph());
            prop_assert!(capped || versus.holds(), "{:?}", versus);
        }
    }
}

mod report {
    use std::time::Duration;

    use thinmap::geom::RasterFrame;
    use thinmap::mapping::{hausdorff_m, IncrementalVsBatch, ScanTiming};
    use thinmap::thinning::BitGrid;
    use thinmap::topology::{extract_graph, ClearanceMap, Graph};

    fn graph_of(art: &str, origin_m: [f64; 2]) -> Graph {
        let skeleton = BitGrid::from_ascii(art, "o");
        let frame = RasterFrame {
            width: skeleton.width(),
            height: skeleton.height(),
            resolution_m: 0.1,
            origin_m,
        };
        let none = BitGrid::new(skeleton.width(), skeleton.height());
        extract_graph(&skeleton, &frame, &ClearanceMap::from_obstacles(&none, 0.1))
    }

    #[test]
    fn hausdorff_is_the_farthest_cell_from_the_other_graph() {
        let line = graph_of("ooooo\n.....\n.....", [0.0, 0.0]);
        let spur = graph_of("ooooo\n..o..\n..o..", [0.0, 0.0]);
        assert_eq!(hausdorff_m(&line, &line), 0.0);
        assert!((hausdorff_m(&line, &spur) - 0.2).abs() < 1e-9);
        // Frames at different origins on the same lattice compare in world metres.
        let moved = graph_of("ooooo", [0.3, 0.2]);
        let comparison = IncrementalVsBatch::compare(&line, &moved);
        assert!(
            (comparison.hausdorff_m - 0.3).abs() < 1e-9,
            "{comparison:?}"
        );
        assert!(comparison.cycle_rank_equal);
        let ring = graph_of("ooo\no.o\nooo", [0.0, 0.0]);
        assert!(!IncrementalVsBatch::compare(&line, &ring).cycle_rank_equal);
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let times: Vec<Duration> = (1..=100).rev().map(Duration::from_millis).collect();
        let timing = ScanTiming::of(&times);
        assert_eq!(timing.scans, 100);
        assert!((timing.per_scan_ms_p50 - 50.0).abs() < 1e-9);
        assert!((timing.per_scan_ms_p99 - 99.0).abs() < 1e-9);
        assert_eq!(ScanTiming::of(&[]).per_scan_ms_p99, 0.0);
    }
}

/// A 2 m corridor round a 46 m × 26 m block and one lap of it, ending 20 m into the next.
fn big_loop() -> (World, Vec<thinmap::geom::Pose2>) {
    let world = World::default()
        .rect([0.0, 0.0], [50.0, 30.0])
        .rect([2.0, 2.0], [48.0, 28.0]);
    let lap = [
        [1.0, 1.0],
        [49.0, 1.0],
        [49.0, 29.0],
        [1.0, 29.0],
        [1.0, 1.0],
        [20.0, 1.0],
    ];
    (world, drive(&lap, 0.2))
}

#[test]
fn a_dropped_window_remembers_only_free_space_and_most_of_it() {
    // The big loop with eviction, beside the same drive without: until the first revisit both
    // grids hold the same cells, so as each window drops its grid the free space its skeleton
    // vouches for (what a revisit is seeded with) can be checked against the cells it had.
    let (world, poses) = big_loop();
    let mut forgetting = thinmap::mapping::Mapper::new(config(true));
    let mut keeping = thinmap::mapping::Mapper::new(config(false));
    let geometry = *forgetting.grid().geometry();
    let n = geometry.window_cells() as i64;
    let mut checked = std::collections::BTreeSet::new();
    for (i, &pose) in poses.iter().enumerate() {
        let frame = world::frame(&world, pose, i as f64);
        let stats = forgetting.process(&frame, pose);
        keeping.process(&frame, pose);
        if stats.insert.windows_dropped == 0 {
            continue;
        }
        for info in forgetting.grid().windows() {
            if info.drops != 1 || info.has_grid || checked.contains(&info.key) {
                continue;
            }
            let remembered = forgetting.remembered_free(info.key);
            let first = geometry.first_cell(info.key);
            let (mut free, mut kept, mut wrong) = (0, 0, 0);
            for (offset, &r) in remembered.iter().enumerate() {
                let o = offset as i64;
                let cell = thinmap::grid::CellIndex::new(first.x + o % n, first.y + o / n);
                let is_free = keeping.grid().state(cell) == thinmap::geom::CellState::Free;
                free += usize::from(is_free);
                kept += usize::from(is_free && r);
                wrong += usize::from(r && !is_free);
            }
            assert_eq!(
                wrong, 0,
                "scan {i}, window {:?}: remembered cells not free",
                info.key
            );
            // Most of it: the discs miss only corners and the edges of what was seen.
            assert!(
                kept * 10 >= free * 8,
                "scan {i}, window {:?}: {kept} of {free} free cells remembered",
                info.key
            );
            if free > 0 {
                checked.insert(info.key);
            }
        }
        // Past the first return the two grids differ.
        if forgetting
            .grid()
            .windows()
            .iter()
            .any(|w| w.drops > 0 && w.has_grid)
        {
            break;
        }
    }
    assert!(checked.len() >= 3, "{checked:?} checked");
}

#[test]
fn a_window_dropped_after_its_neighbour_remembers_its_free_space_up_to_their_seam() {
    // A 4 m corridor driven along x: each 10 m window drops its grid after the one before it,
    // which then reads as unknown. Measured against that, the radii of the skeleton cells near
    // their seam would stop at it, and with the neighbour's discs only reaching 2 m into the
    // window, the corners of the free space past the seam would be lost.
    let world = World::default().rect([0.0, 0.0], [70.0, 4.0]);
    let poses = drive(&[[0.5, 2.0], [69.5, 2.0]], 0.2);
    let mut forgetting = thinmap::mapping::Mapper::new(config(true));
    let mut keeping = thinmap::mapping::Mapper::new(config(false));
    let key = thinmap::grid::WindowKey { x: 1, y: 0 };
    let geometry = *forgetting.grid().geometry();
    let n = geometry.window_cells() as i64;
    let first = geometry.first_cell(key);
    for (i, &pose) in poses.iter().enumerate() {
        let frame = world::frame(&world, pose, i as f64);
        forgetting.process(&frame, pose);
        keeping.process(&frame, pose);
        if forgetting
            .grid()
            .window_info(key)
            .is_some_and(|w| w.drops == 1)
        {
            break;
        }
    }
    let before = forgetting
        .grid()
        .window_info(thinmap::grid::WindowKey { x: 0, y: 0 });
    assert!(before.is_some_and(|w| !w.has_grid), "{before:?}");
    let remembered = forgetting.remembered_free(key);
    let (mut free, mut kept) = (0, 0);
    // The first 2 m of the window past the seam.
    for (offset, &r) in remembered.iter().enumerate() {
        let o = offset as i64;
        let cell = thinmap::grid::CellIndex::new(first.x + o % n, first.y + o / n);
        let is_free = keeping.grid().state(cell) == thinmap::geom::CellState::Free;
        assert!(!r || is_free, "{cell:?} remembered, not free");
        if o % n < 20 {
            free += usize::from(is_free);
            kept += usize::from(is_free && r);
        }
    }
    eprintln!("{kept} of {free}");
    assert!(free > 500 && kept * 100 >= free * 97, "{kept} of {free}");
}

#[test]
fn a_big_loop_driven_twice_with_eviction_stays_one_loop() {
    // A 2 m corridor round a 46 m × 26 m block: on each lap the far side of the loop leaves the
    // robot's 20 m neighbourhood and drops its grid, and is mapped again from empty cells. Each
    // lap ends 20 m into the next, so the start is seen again in full.
    let (world, poses) = big_loop();
    let mut mapper = thinmap::mapping::Mapper::new(config(true));
    let mut summaries = Vec::new();
    for round in 0..2 {
        for (i, &pose) in poses.iter().enumerate() {
            let stats = mapper.process(&world::frame(&world, pose, i as f64), pose);
            assert_eq!(stats.merge.repairs, 0, "round {round}, scan {i}");
        }
        assert_merge_laws(&mapper);
        summaries.push(GraphSummary::of(&mapper.graph()));
    }
    let memory = mapper.memory();
    eprintln!("{summaries:?} {memory:?}");
    assert!(memory.windows_with_grid_max < memory.windows_total);
    // Where the topology's bytes go: every part counted once; a forgetting store chain-codes
    // each skeleton cell with its clearance and free radius in under 12 bits.
    let parts = memory.topology_parts;
    assert_eq!(
        parts.skeleton_bytes + parts.node_bytes + parts.window_index_bytes,
        memory.topology_bytes
    );
    assert!(parts.skeleton_bytes * 8 < 12 * parts.skeleton_cells && parts.skeleton_cells > 0);
    assert_eq!(parts.nodes, summaries[1].nodes);
    assert_eq!(summaries[0], summaries[1], "the second lap changes nothing");
    // One loop, neither cut nor laid twice. (Ahead of the final pose, in the window being seen
    // again, free cells between a grazed wall's sparse hits are skeleton bits of their own
    // until a nearer scan closes the wall: isolated nodes, no cycle.)
    assert_eq!(summaries[1].cycles, 1, "{summaries:?}");
    assert_eq!(summaries[1].junctions, 0, "{summaries:?}");
    let band = thinmap::grid::CellRect {
        min: thinmap::grid::CellIndex::new(50, 0),
        max: thinmap::grid::CellIndex::new(200, 19),
    };
    assert!(
        laws::max_cells_per_column(&mapper, band) <= 2,
        "one corridor line"
    );
}

/// The tests' mapping settings with eviction on, evicted cells kept as `kept` says.
fn evicting(kept: EvictedCells) -> thinmap::mapping::MappingConfig {
    let mut config = config(true);
    config.grid.evicted_cells = kept;
    config
}

#[test]
fn evicted_windows_kept_run_length_coded_map_exactly_as_without_eviction() {
    // The loop of the test above, twice: its far side drops its grid on every lap. Kept as runs,
    // the cells come back as they were, so the graph is the one no eviction gives, scan by scan.
    let (world, mut poses) = big_loop();
    poses.extend(poses.clone());
    let mut reference = thinmap::mapping::Mapper::new(config(false));
    let mut mapper = thinmap::mapping::Mapper::new(evicting(EvictedCells::RunLength));
    for (i, &pose) in poses.iter().enumerate() {
        let frame = world::frame(&world, pose, i as f64);
        reference.process(&frame, pose);
        mapper.process(&frame, pose);
        if i % 100 == 0 {
            assert!(mapper.graph() == reference.graph(), "scan {i}");
        }
    }
    assert!(mapper.graph_with_ids() == reference.graph_with_ids());
    let memory = mapper.memory();
    eprintln!("{memory:?}");
    assert!(
        memory.windows_with_grid_max < memory.windows_total,
        "{memory:?}"
    );
    assert!(memory.evicted_bytes_peak > 0, "{memory:?}");
    // Runs of clamped free, clamped occupied and unobserved cells: a fraction of the cells.
    assert!(
        memory.evicted_bytes_peak * 3 < memory.grid_bytes_full,
        "{memory:?}"
    );
    assert_eq!(reference.memory().evicted_bytes_peak, 0);
}

#[test]
fn evicted_windows_kept_as_states_map_the_loop_as_without_eviction() {
    // The loop driven twice again, the cells kept only as states: each comes back at its
    // state's clamp, so the graph is the no-eviction one in shape, scan by scan, and within a
    // cell of it in place, from a copy a tenth of the run-length one's size or less (coded row
    // against row, the states take 726 bytes here against the runs' 19,188).
    let (world, mut poses) = big_loop();
    poses.extend(poses.clone());
    let mut reference = thinmap::mapping::Mapper::new(config(false));
    let mut mapper = thinmap::mapping::Mapper::new(evicting(EvictedCells::States));
    let mut run_length = thinmap::mapping::Mapper::new(evicting(EvictedCells::RunLength));
    for (i, &pose) in poses.iter().enumerate() {
        let frame = world::frame(&world, pose, i as f64);
        reference.process(&frame, pose);
        mapper.process(&frame, pose);
        run_length.process(&frame, pose);
        if i % 100 == 0 || i + 1 == poses.len() {
            let (graph, expected) = (mapper.graph(), reference.graph());
            let comparison = IncrementalVsBatch::compare(&graph, &expected);
            assert_eq!(
                GraphSummary::of(&graph),
                GraphSummary::of(&expected),
                "scan {i}"
            );
            assert!(comparison.hausdorff_m <= 0.15, "scan {i}: {comparison:?}");
        }
    }
    let (memory, runs) = (mapper.memory(), run_length.memory());
    eprintln!("{memory:?} {runs:?}");
    // No free radii where the cells are kept: the chain codes take under a byte a cell.
    let parts = memory.topology_parts;
    assert!(
        parts.skeleton_cells > 0 && parts.skeleton_bytes < parts.skeleton_cells,
        "{parts:?}"
    );
    assert!(memory.windows_with_grid_max < memory.windows_total);
    assert!(
        memory.evicted_bytes_peak > 0 && memory.evicted_bytes_peak * 10 < runs.evicted_bytes_peak,
        "{memory:?} {runs:?}"
    );
}

#[test]
fn the_simulated_office_tour_maps_like_batch_from_truth_and_keeps_the_laws_from_odometry() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/office.ron"));
    let scenario = thinmap::scenario::Scenario::load(path).unwrap();
    let frames: Vec<_> = scenario.simulation().unwrap().frames().collect();
    let mut from_truth = thinmap::mapping::Mapper::new(config(false));
    let mut from_odometry = thinmap::mapping::Mapper::new(config(true));
    for frame in &frames {
        let truth = frame.truth.unwrap();
        assert_eq!(from_truth.process(frame, truth).merge.repairs, 0);
        assert_eq!(from_odometry.process(frame, frame.odom).merge.repairs, 0);
    }
    assert_merge_laws(&from_truth);
    assert_merge_laws(&from_odometry);
    let graph = from_truth.graph();
    let comparison = IncrementalVsBatch::compare(&graph, &from_truth.batch_graph());
    eprintln!(
        "{} scans {:?} {comparison:?}",
        frames.len(),
        GraphSummary::of(&graph)
    );
    assert!(comparison.cycle_rank_equal, "{comparison:?}");
}

/// The incremental graph against batch thinning on `world` along `tour`, eviction off, with
/// the zone and margin adaptive or fixed at their settings.
fn versus_batch(world: &World, tour: &[[f64; 2]], adaptive: bool) -> IncrementalVsBatch {
    let mut settings = thinmap::mapping::MappingSettings::default();
    settings.grid.evict_far_windows = false;
    if !adaptive {
        settings.influence_max_m = settings.influence_m;
        settings.margin_max_m = settings.thinned_margin_m();
    }
    let config = thinmap::mapping::MappingConfig::try_from(settings).unwrap();
    let mut grew = 0;
    let mapper = map_drive(world, &drive(tour, 0.1), config, |_, s| {
        grew += s.zone_growths + s.margin_growths;
    });
    assert_merge_laws(&mapper);
    // Fixed, nothing grows.
    assert_eq!(grew > 0, adaptive);
    let versus = IncrementalVsBatch::compare(&mapper.graph(), &mapper.batch_graph());
    eprintln!("adaptive {adaptive}: {versus:?}, {grew} growths");
    versus
}

/// A 16 m × 12 m hall round a 2 m pillar: 5 m clearance, beyond the fixed 1 m zone and 3.1 m
/// margin. Fixed, the region's border draws branches and cuts the loop; adaptive, the margin
/// and the zone grow until the hall's skeleton is the batch one.
#[test]
fn a_wide_hall_needs_the_adaptive_zone_and_margin() {
    let hall = World::default()
        .rect([0.0, 0.0], [16.0, 12.0])
        .rect([7.0, 5.0], [9.0, 7.0]);
    let tour = [
        [2.0, 2.0],
        [14.0, 2.0],
        [14.0, 10.0],
        [2.0, 10.0],
        [2.0, 2.0],
    ];
    let fixed = versus_batch(&hall, &tour, false);
    assert!(
        !fixed.cycle_rank_equal || fixed.hausdorff_m > 0.2,
        "the fixed margin holds here now: {fixed:?}"
    );
    let adaptive = versus_batch(&hall, &tour, true);
    assert!(adaptive.cycle_rank_equal, "{adaptive:?}");
    assert!(adaptive.hausdorff_m <= 0.2, "{adaptive:?}");
    assert_eq!(adaptive.junctions_incremental, adaptive.junctions_batch);
}

mod following {
    //! The map following moved poses (loop closure): the windows of the scans that moved are
    //! rebuilt from every scan reaching them at its pose now, and the skeleton redone there.

    use proptest::prelude::*;

    use super::drifted;
    use super::laws::assert_merge_laws;
    use super::world::{drive, frame, World};
    use thinmap::geom::Pose2;
    use thinmap::grid::{CellIndex, EvictedCells, OccupancyGrid, UNOBSERVED};
    use thinmap::mapping::{map_frames, MapRun, MappingConfig, MappingSettings, Moved, Placed};

    fn settings(evicted_cells: EvictedCells) -> MappingConfig {
        let mut settings = MappingSettings::default();
        settings.grid.evict_far_windows = true;
        settings.grid.evicted_cells = evicted_cells;
        MappingConfig::try_from(settings).expect("valid settings")
    }

    /// Maps the scans taken at `truth` at the poses `placed` and, after the scans of `moves`
    /// (index, tolerance, poses; the last given for an index counts), gives those poses so far
    /// as the poses now; the merge laws are checked after every scan. Returns the run and the
    /// log-odds of every cell of the mapper's grid at the end and of a grid of every scan
    /// inserted at its true pose, side by side.
    fn follow(
        world: &World,
        truth: &[Pose2],
        placed: &[Pose2],
        moves: &[(usize, f64, &[Pose2])],
        config: MappingConfig,
    ) -> (MapRun, Vec<(CellIndex, i16, i16)>) {
        let frames = (truth.iter().zip(placed).enumerate()).map(|(i, (&true_pose, &pose))| {
            let moved = (moves.iter().rfind(|m| m.0 == i)).map(|&(_, tolerance_m, poses)| Moved {
                poses: poses[..=i].to_vec(),
                tolerance_m,
            });
            Ok::<_, std::convert::Infallible>(Placed {
                frame: frame(world, true_pose, i as f64 * 0.1),
                pose,
                moved,
            })
        });
        let mut batch = config.grid.clone();
        batch.evict_far_windows = false;
        let mut expected = OccupancyGrid::new(batch);
        for (i, &pose) in truth.iter().enumerate() {
            expected.insert_scan(&pose, &frame(world, pose, i as f64).scan);
        }
        let Ok(run) = map_frames(frames, config, true, |_, _, mapper, _| {
            assert_merge_laws(mapper);
            Ok(())
        });
        let cells = side_by_side(&run.grid, &expected);
        (run, cells)
    }

    /// The log-odds of every cell of `expected`'s windows in `got` and in `expected`.
    fn side_by_side(got: &OccupancyGrid, expected: &OccupancyGrid) -> Vec<(CellIndex, i16, i16)> {
        let geometry = *expected.geometry();
        let mut cells = Vec::new();
        for info in expected.windows() {
            let rect = geometry.cells_of(info.key);
            for y in rect.min.y..=rect.max.y {
                for x in rect.min.x..=rect.max.x {
                    let cell = CellIndex::new(x, y);
                    cells.push((cell, got.log_odds(cell), expected.log_odds(cell)));
                }
            }
        }
        cells
    }

    fn ring() -> (World, Vec<Pose2>) {
        (super::ring_world(), drive(&super::RING_TOUR, 0.1))
    }

    #[test]
    fn a_loop_closed_at_the_end_moves_the_map_onto_the_true_poses() {
        let (world, truth) = ring();
        let placed = drifted(&truth, 0.5);
        let config = settings(EvictedCells::RunLength);
        // Drifted, the loop does not close where it began: the map has more than one cycle.
        let (drifting, _) = follow(&world, &truth, &placed, &[], config.clone());
        assert_ne!(drifting.summary.cycles, 1, "{:?}", drifting.summary);
        assert!(drifting.rebuilds.is_empty());
        let last = truth.len() - 1;
        let (run, cells) = follow(&world, &truth, &placed, &[(last, 0.05, &truth)], config);
        assert_eq!(run.summary.cycles, 1, "{:?}", run.summary);
        let law = run.incremental_vs_batch;
        assert!(law.cycle_rank_equal && law.hausdorff_m <= 0.2, "{law:?}");
        // The move at the last scan, then the exact one of the end.
        let rebuilt: Vec<f64> = run.rebuilds.iter().map(|r| r.tolerance_m).collect();
        assert_eq!(rebuilt.first(), Some(&0.05), "{:?}", run.rebuilds);
        assert!(run
            .rebuilds
            .iter()
            .all(|r| r.windows > 0 && r.scans_reinserted >= r.moved_scans));
        let off: Vec<_> = cells.iter().filter(|(_, got, want)| got != want).collect();
        assert!(
            off.is_empty(),
            "{} cells off, e.g. {:?}",
            off.len(),
            &off[..off.len().min(5)]
        );
    }

    #[test]
    fn poses_moved_less_than_the_tolerance_rebuild_nothing_until_the_end() {
        let (world, truth) = ring();
        let placed = drifted(&truth, 0.01);
        let halfway = truth.len() / 2;
        let (run, _) = follow(
            &world,
            &truth,
            &placed,
            &[(halfway, 1.0, &truth)],
            settings(EvictedCells::RunLength),
        );
        // At most 0.01°/m over half the loop moves no cell a metre: only the end's exact
        // rebuild runs.
        let rebuilt: Vec<(usize, f64)> = run
            .rebuilds
            .iter()
            .map(|r| (r.scan, r.tolerance_m))
            .collect();
        assert_eq!(rebuilt, vec![(truth.len() - 1, 0.0)]);
    }

    #[test]
    fn a_scan_moved_online_takes_its_cells_with_it() {
        // Where the insertion reads nothing of the map before it (no no-return stopped at a
        // wall, no wedge kept off a wall) and no cell saturates, taking a scan's updates back
        // and making them again at its pose now is the map of the poses now, cell for cell.
        let world = World::default()
            .rect([0.0, 0.0], [12.0, 8.0])
            .rect([5.0, 3.0], [6.0, 4.0]);
        let truth = [
            Pose2::new(2.0, 2.0, 0.3),
            Pose2::new(3.0, 5.0, -0.4),
            Pose2::new(8.0, 6.0, -2.0),
        ];
        let mut placed = truth;
        placed[1] = Pose2::new(3.4, 4.7, -0.35);
        let mut settings = MappingSettings::default();
        settings.grid.no_return_stops_at_occupied = false;
        settings.grid.free_wedge = false;
        let config = MappingConfig::try_from(settings).expect("valid settings");
        let frames = (truth.iter().zip(&placed).enumerate()).map(|(i, (&true_pose, &pose))| {
            Ok::<_, std::convert::Infallible>(Placed {
                frame: frame(&world, true_pose, i as f64 * 0.1),
                pose,
                moved: (i == 2).then(|| Moved {
                    poses: truth.to_vec(),
                    tolerance_m: 0.05,
                }),
            })
        });
        let mut expected = OccupancyGrid::new(config.grid.clone());
        for (i, pose) in truth.iter().enumerate() {
            expected.insert_scan(pose, &frame(&world, *pose, i as f64 * 0.1).scan);
        }
        let mut scans = 0;
        let mut off = None;
        let Ok(run) = map_frames(frames, config, true, |_, _, mapper, _| {
            scans += 1;
            if scans == truth.len() {
                // After the last scan and the move it came with, before the end's rebuild.
                let cells = side_by_side(mapper.grid(), &expected).into_iter();
                // A cell observed, then taken back, holds 0: the unknown it was.
                let off_cells: Vec<CellIndex> = cells
                    .filter(|&(_, got, want)| got != want && !(got == 0 && want == UNOBSERVED))
                    .map(|(cell, _, _)| cell)
                    .collect();
                off = Some(off_cells);
            }
            Ok(())
        });
        let online = &run.rebuilds[0];
        assert_eq!(
            (online.moved_scans, online.scans_reinserted),
            (1, 1),
            "{online:?}"
        );
        let off = off.expect("the hook saw the last scan");
        assert!(
            off.is_empty(),
            "{} cells off, e.g. {:?}",
            off.len(),
            &off[..off.len().min(5)]
        );
    }

    fn world_and_moves() -> impl Strategy<Value = (World, Vec<Pose2>, Vec<Pose2>)> {
        let boxes =
            prop::collection::vec((1.0..18.0f64, 1.0..12.0f64, 0.3..3.0f64, 0.3..3.0f64), 0..6);
        let poses = prop::collection::vec(
            (
                (0.5..19.5f64, 0.5..13.5f64, -3.1..3.1f64),
                // Some scans are off their true pose, some not: the cells of those that are not
                // are rebuilt too, in the windows of those that are.
                (
                    0.01..0.5f64,
                    -0.5..0.5f64,
                    -0.1..0.1f64,
                    any::<bool>(),
                    any::<bool>(),
                ),
            ),
            5..20,
        );
        (boxes, poses).prop_map(|(boxes, poses)| {
            let mut world = World::default().rect([0.0, 0.0], [20.0, 14.0]);
            for (x, y, w, h) in boxes {
                world = world.rect([x, y], [x + w, y + h]);
            }
            let (truth, placed) = poses
                .into_iter()
                .map(|((x, y, t), (dx, dy, dt, left, off))| {
                    let dx = if left { -dx } else { dx };
                    let placed = match off {
                        true => Pose2::new(x + dx, y + dy, t + dt),
                        false => Pose2::new(x, y, t),
                    };
                    (Pose2::new(x, y, t), placed)
                })
                .unzip();
            (world, truth, placed)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        /// Whatever moved, by however much, and whatever the tolerances: at the end every cell
        /// is what inserting every scan at its final pose gives, whatever the eviction kept,
        /// and the merge laws hold after every scan and its rebuild.
        #[test]
        fn after_the_end_every_cell_is_the_final_poses_one(
            (world, truth, placed) in world_and_moves(),
            moves in prop::collection::vec((0usize..20, 0.0..0.5f64), 0..4),
            last_tolerance_m in 0.0..0.5f64,
            evicted in prop::sample::select(vec![EvictedCells::RunLength, EvictedCells::States, EvictedCells::Forget]),
        ) {
            // Nothing off, nothing rebuilt: what eviction dropped stays dropped.
            prop_assume!(truth != placed);
            let halfway: Vec<Pose2> = (truth.iter().zip(&placed))
                .map(|(t, p)| Pose2::new((t.x + p.x) / 2.0, (t.y + p.y) / 2.0, (t.theta + p.theta) / 2.0))
                .collect();
            let mut all: Vec<(usize, f64, &[Pose2])> = (moves.into_iter())
                .map(|(i, t)| (i % truth.len(), t, halfway.as_slice()))
                .collect();
            // The last solve gives the true poses, within its tolerance: the end makes it exact.
            all.push((truth.len() - 1, last_tolerance_m, &truth));
            let (run, cells) = follow(&world, &truth, &placed, &all, settings(evicted));
            let off: Vec<_> = cells.iter().filter(|(_, got, want)| got != want).collect();
            prop_assert!(off.is_empty(), "{} cells off, e.g. {:?}", off.len(), &off[..off.len().min(5)]);
            // Something was off: the end rebuilt every window.
            prop_assert!(run.rebuilds.last().is_some_and(|r| r.tolerance_m == 0.0));
        }
    }
}

/// A 20 × 14 m room round one box, driven past it once: as the box's far side comes into view
/// the loop round it closes, and the batch skeleton changes 5 m from the robot. With the zone
/// capped at `influence_max_m` 4 m the incremental graph misses the loop, and the scans that
/// stopped at the cap say so (`ScanStats::capped`); with the cap at 6 m no scan is capped and
/// the law holds. (Found by the property test above.)
#[test]
fn a_capped_zone_is_where_incremental_and_batch_part() {
    let world = World::default()
        .rect([0.0, 0.0], [20.0, 14.0])
        .rect([10.08, 8.90], [12.35, 9.59]);
    let tour = drive(&[[15.90, 6.30], [2.45, 9.39]], 0.2);
    let run = |influence_max_m: f64| {
        let mut settings = thinmap::mapping::MappingSettings::default();
        settings.grid.evict_far_windows = false;
        settings.influence_max_m = influence_max_m;
        let config = thinmap::mapping::MappingConfig::try_from(settings).unwrap();
        let mut capped = 0;
        let mapper = map_drive(&world, &tour, config, |_, s| {
            capped += usize::from(s.capped)
        });
        let versus = IncrementalVsBatch::compare(&mapper.graph(), &mapper.batch_graph());
        (capped, versus)
    };
    let (capped, versus) = run(4.0);
    assert!(
        capped > 0 && !versus.cycle_rank_equal,
        "{capped} {versus:?}"
    );
    let (capped, versus) = run(6.0);
    assert_eq!(capped, 0);
    assert!(versus.holds(), "{versus:?}");
}

/// A known failure of the law, found by the property test: an empty 20 × 14 m room driven
/// north up its middle. The part seen behind the robot is wider than it is deep, and as more of
/// the room is seen its skeleton's southern end moves, 2 to 3 m behind the robot, while the
/// edge leading to it crosses the check ring unchanged: thinning carries the change there
/// through cells it erodes, not along the skeleton, so no check fails and no growth is capped,
/// and the stored end stays behind (0.28 m off at 6.4 m, 1.13 m at the end). A wider ring (6 or
/// 10 cells) only moves the failure a few scans on. If this starts holding, the ring check has
/// been made to see it: update the test's note and docs/findings.md.
#[test]
fn a_wide_rooms_skeleton_moves_past_the_check_ring() {
    let world = World::default().rect([0.0, 0.0], [20.0, 14.0]);
    let tour = drive(&[[11.54, 0.5], [11.67, 11.14]], 0.2);
    let mut settings = thinmap::mapping::MappingSettings::default();
    settings.grid.evict_far_windows = false;
    let config = thinmap::mapping::MappingConfig::try_from(settings).unwrap();
    let mut capped = 0;
    let mapper = map_drive(&world, &tour, config, |_, s| {
        capped += usize::from(s.capped)
    });
    let versus = IncrementalVsBatch::compare(&mapper.graph(), &mapper.batch_graph());
    assert_eq!(capped, 0);
    assert!(versus.cycle_rank_equal && !versus.holds(), "{versus:?}");
}
