//! Loop closure: the pose-graph wrapper against graphs of known solution, the verifier against
//! a false loop, and loops closed on a simulated office driven twice round.

use proptest::prelude::*;
use thinmap::features::{FeatureParams, LandmarkParams, LandmarkStore};
use thinmap::geom::{wrap_angle, Pose2};
use thinmap::localization::{
    Constraint, LocalizationParams, LocalizationSettings, LoopDetector, LoopSettings, LoopTally,
    LoopTruth, MatcherSettings, PoseEstimator, PoseGraph,
};

use std::path::Path;
use thinmap::scenario::{run_scenario, PoseSourceSpec, RunOptions, Scenario};

use crate::mapping::world::{drive, frame, World};

/// A random walk of `n` poses, each step up to 1 m and 30°.
fn walk(steps: &[(f64, f64, f64)]) -> Vec<Pose2> {
    let mut poses = vec![Pose2::new(1.0, -2.0, 0.3)];
    for &(dx, dy, dtheta) in steps {
        let last = *poses.last().unwrap();
        poses.push(last.compose(&Pose2::new(dx, dy, dtheta)));
    }
    poses
}

fn between(truth: &[Pose2], from: usize, to: usize, robust: bool) -> Constraint {
    Constraint {
        from,
        to,
        measured: truth[from].inverse().compose(&truth[to]),
        sigma: [0.05, 0.05, 0.02],
        robust,
    }
}

fn worst_error(a: &[Pose2], b: &[Pose2]) -> (f64, f64) {
    (a.iter().zip(b)).fold((0.0, 0.0), |(m, r), (a, b)| {
        let d = (a.x - b.x).hypot(a.y - b.y);
        (m.max(d), f64::max(r, wrap_angle(a.theta - b.theta).abs()))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Exact constraints along a walk and between random pairs of its poses, from poses drifted
    /// by a heading bias: the solve finds the walk again, the first pose held where it was.
    #[test]
    fn exact_constraints_give_back_the_poses_they_were_measured_on(
        steps in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -0.5..0.5f64), 5..60),
        pairs in prop::collection::vec((0usize..1000, 0usize..1000), 0..10),
        bias in -0.05..0.05f64,
    ) {
        let truth = walk(&steps);
        let n = truth.len();
        let drifted = walk(&steps.iter().map(|&(x, y, t)| (x, y, t + bias)).collect::<Vec<_>>());
        let mut graph = PoseGraph::new();
        for pose in &drifted {
            graph.add_node(*pose);
        }
        for i in 1..n {
            graph.add_constraint(between(&truth, i - 1, i, false));
        }
        for &(a, b) in &pairs {
            let (a, b) = (a % n, b % n);
            if a != b {
                graph.add_constraint(between(&truth, a, b, true));
            }
        }
        let solve = graph.optimize(50).unwrap();
        let (m, rad) = worst_error(graph.poses(), &truth);
        prop_assert!(m < 1e-6 && rad < 1e-6, "off by {m} m, {rad} rad after {solve:?}");
        prop_assert!(solve.error_after <= solve.error_before);
    }

    /// A square loop driven with a heading bias and closed by exact loop constraints, with one
    /// false loop among them: the Cauchy kernel keeps the false one from pulling the solution
    /// far (every pose within 0.1 m of the truth), where without the kernel it does.
    #[test]
    fn the_robust_kernel_outweighs_one_false_loop(
        bias in 0.01..0.03f64,
        false_at in 0usize..4,
    ) {
        let side: Vec<_> = (0..40)
            .map(|i| if i % 10 == 9 { (0.5, 0.0, std::f64::consts::FRAC_PI_2) } else { (0.5, 0.0, 0.0) })
            .collect();
        let truth = walk(&side);
        let drifted = walk(&side.iter().map(|&(x, y, t)| (x, y, t + bias)).collect::<Vec<_>>());
        let solve = |robust: bool| {
            let mut graph = PoseGraph::new();
            for pose in &drifted {
                graph.add_node(*pose);
            }
            for i in 1..truth.len() {
                graph.add_constraint(between(&truth, i - 1, i, false));
            }
            // The loop closes at the start, seen again at each of the last poses.
            for k in 0..4 {
                graph.add_constraint(between(&truth, k, 40 - 3 + k, robust));
            }
            let mut wrong = between(&truth, 5 + 5 * false_at, 20 + 5 * false_at, robust);
            wrong.measured = Pose2::new(wrong.measured.x + 2.0, wrong.measured.y - 1.5, wrong.measured.theta + 0.4);
            graph.add_constraint(wrong);
            graph.optimize(50).unwrap();
            worst_error(graph.poses(), &truth).0
        };
        let (with_kernel, without) = (solve(true), solve(false));
        prop_assert!(with_kernel < 0.1, "robust: {with_kernel} m");
        prop_assert!(without > 0.3, "plain: {without} m");
    }
}

/// A room of 5 m × 4 m at `x0` with its door at the top, a pillar and a wall stub inside: no
/// symmetry a match could slide along.
fn room(world: World, x0: f64) -> World {
    let at = |x: f64, y: f64| [x0 + x, y];
    world
        .wall(at(0.0, 0.0), at(5.0, 0.0))
        .wall(at(5.0, 0.0), at(5.0, 4.0))
        .wall(at(0.0, 4.0), at(0.0, 0.0))
        .wall(at(0.0, 4.0), at(2.0, 4.0))
        .wall(at(3.0, 4.0), at(5.0, 4.0))
        .rect(at(1.0, 1.0), at(1.4, 1.4))
        .wall(at(3.5, 1.0), at(4.5, 1.0))
}

/// Two identical rooms 7 m apart on one corridor: from inside the second, the first looks
/// the same.
fn twin_rooms() -> World {
    room(room(World::default(), 0.0), 7.0)
        .wall([-1.0, 4.0], [0.0, 4.0])
        .wall([5.0, 4.0], [7.0, 4.0])
        .wall([12.0, 4.0], [13.0, 4.0])
        .wall([-1.0, 6.0], [13.0, 6.0])
        .wall([-1.0, 4.0], [-1.0, 6.0])
        .wall([13.0, 4.0], [13.0, 6.0])
}

/// The twin rooms toured, the first, the corridor, then the second, with loop detection
/// reaching 8 m (the other room) and the gate at `gate_chi2`: each loop detector's tally and
/// the loops accepted, against the truth. `max_ambiguity` at 1 lets a match through however well
/// a rival place scores.
fn twin_room_tour(
    gate_chi2: f64,
    max_ambiguity: f64,
    overlap_tolerance_m: Option<f64>,
) -> (LoopTally, LoopTruth) {
    let world = twin_rooms();
    let poses = drive(
        &[
            [1.0, 3.0],
            [4.0, 3.0],
            [4.0, 2.0],
            [2.5, 2.5],
            [2.5, 5.0],
            [9.5, 5.0],
            [9.5, 2.5],
            [8.0, 3.0],
            [11.0, 3.0],
            [11.0, 2.0],
        ],
        0.1,
    );
    let settings = LocalizationSettings {
        loops: LoopSettings {
            min_path_m: 5.0,
            min_radius_m: 8.0,
            max_radius_m: 8.0,
            min_search_deg: 2.0,
            max_search_deg: 2.0,
            gate_chi2,
            max_ambiguity,
            ..LoopSettings::default()
        },
        scan_matching: MatcherSettings {
            overlap_tolerance_m,
            ..MatcherSettings::default()
        },
        ..LocalizationSettings::default()
    };
    let params = LocalizationParams::try_from(&settings).unwrap();
    let mut estimator = PoseEstimator::new(params, FeatureParams::default());
    let landmarks = LandmarkStore::new(LandmarkParams::default());
    for (k, pose) in poses.iter().enumerate() {
        estimator.estimate(&frame(&world, *pose, 0.1 * k as f64), &landmarks);
    }
    let loops = estimator.loops().unwrap();
    let scan_of = estimator.keyframe_scans();
    let truth = LoopTruth::of((loops.accepted().iter()).map(|&(from, to, measured)| {
        (
            Some(poses[scan_of[from]]),
            Some(poses[scan_of[to]]),
            measured,
        )
    }))
    .unwrap_or(LoopTruth {
        checked: 0,
        false_loops: 0,
        worst_m: 0.0,
        worst_deg: 0.0,
    });
    (loops.tallies()[&LoopDetector::ScanToSubmap], truth)
}

/// The false-loop trap: seen from the second of two identical rooms, the first matches
/// perfectly 7 m away. The detector proposes it; the verifier refuses it, since the pose
/// cannot be that far off after 20 m of matched scans, even with the ambiguity check off.
/// Without the gate and that check it is accepted: the trap is real. It springs with every
/// return matched; with the overlap rule (the default) the wrong room's candidates do not
/// agree with one another on this tour, so the ungated tour accepts none of them either.
#[test]
fn the_verifier_refuses_the_twin_room() {
    let defaults = LoopSettings::default();
    let overlap = MatcherSettings::default().overlap_tolerance_m;
    for (max_ambiguity, overlap) in [
        (defaults.max_ambiguity, overlap),
        (1.0, overlap),
        (defaults.max_ambiguity, None),
        (1.0, None),
    ] {
        let (tally, truth) = twin_room_tour(defaults.gate_chi2, max_ambiguity, overlap);
        assert!(tally.proposed > 0, "{tally:?}");
        assert_eq!(truth.false_loops, 0, "{max_ambiguity}: {tally:?} {truth:?}");
    }
    let (ungated, wrong) = twin_room_tour(1e6, 1.0, None);
    assert!(
        ungated.accepted > 0 && wrong.false_loops > 0,
        "{ungated:?} {wrong:?}"
    );
    assert!(wrong.worst_m > 5.0, "{wrong:?}");
}

/// The office of scenarios/office.ron driven twice round (350 s) with the default odometry
/// noise and `seed`, placed by `pose_source` (loop closure `on` with slam): the ATE, the loops
/// accepted and the thinning graph's cycle rank.
fn office_twice(seed: u64, pose_source: PoseSourceSpec, on: bool) -> (f64, usize, usize) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/office.ron");
    let loaded = Scenario::load(&path).unwrap();
    let mut spec = loaded.spec.clone();
    spec.pose_source = pose_source;
    spec.duration_s = 350.0;
    spec.seed = seed;
    spec.checks.clear();
    let mut scenario = Scenario::with_world(spec, &path, loaded.world.clone()).unwrap();
    let settings = LocalizationSettings {
        loop_closure: on,
        ..LocalizationSettings::default()
    };
    scenario.localization = LocalizationParams::try_from(&settings).unwrap();
    let report = run_scenario(&scenario, &RunOptions::default())
        .unwrap()
        .report;
    let localization = report.localization;
    let accepted = (localization.loops.iter().flat_map(|t| t.values()))
        .map(|t| t.accepted)
        .sum();
    let cycles = report.claims.unwrap().thinning.cycles;
    (localization.ate_m.unwrap(), accepted, cycles)
}

/// The office driven twice round closes its loops: on each of three seeds the loops bring the
/// ATE below the front end's, and the map, following every solve to the last one's poses, has
/// the cycle rank the true poses give (docs/findings.md, "Loop closure").
#[test]
fn loops_closed_round_the_office_lower_the_ate() {
    use PoseSourceSpec::{Slam, Truth};
    let seeds = [7, 1, 2];
    // Per seed: (ATE, loops accepted, cycle rank) with true poses, the front end alone, and
    // loop closure.
    let runs: Vec<_> = (seeds.iter())
        .map(|&seed| {
            let truth = office_twice(seed, Truth, false);
            (
                truth,
                office_twice(seed, Slam, false),
                office_twice(seed, Slam, true),
            )
        })
        .collect();
    assert!(runs.iter().all(|r| r.2 .0 < r.1 .0), "{runs:?}");
    assert!(runs.iter().all(|r| r.2 .1 > 0 && r.1 .1 == 0), "{runs:?}");
    assert!(runs.iter().all(|r| r.2 .2 == r.0 .2), "{runs:?}");
}
