//! Integration tests: mapping (local thinning merged into the global graph) on synthetic scans.

mod laws;
mod world;

use laws::{assert_ids_stable, assert_merge_laws, snapshot};
use thinmap::mapping::{GraphSummary, IncrementalVsBatch};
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
    let mapper = map_drive(&world, &drive(&RING_TOUR, 0.1), config(false), |m, stats| {
        assert_eq!(stats.merge.repairs, 0);
        let _ = m;
    });
    assert_merge_laws(&mapper);
    let graph = mapper.graph();
    let batch = mapper.batch_graph().unwrap();
    let comparison = IncrementalVsBatch::compare(&graph, &batch);
    eprintln!("{:?} {:?} {comparison:?}", GraphSummary::of(&graph), GraphSummary::of(&batch));
    assert_eq!(graph.cycle_rank(), 1);
    assert!(comparison.cycle_rank_equal);
    assert!(comparison.hausdorff_m <= 0.2, "{comparison:?}");
}

#[test]
fn merge_laws_hold_after_every_scan() {
    let world = ring_world();
    let poses = drive(&RING_TOUR, 0.25);
    let mut mapper = thinmap::mapping::Mapper::new(config(true));
    for (i, &pose) in poses.iter().enumerate() {
        let before = snapshot(&mapper);
        let stats = mapper.process(&world::frame(&world, pose, i as f64), pose);
        assert_eq!(stats.merge.repairs, 0, "scan {i}");
        assert_merge_laws(&mapper);
        assert_ids_stable(&before, &mapper, &stats);
    }
}
