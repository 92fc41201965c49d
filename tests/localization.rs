//! The pose estimator: the scan matcher's basin, the corner corrector on known landmarks, and
//! the estimator against odometry drift on synthetic scans.

use proptest::prelude::*;
use thinmap::features::{Extractor, FeatureParams, LandmarkParams, LandmarkStore};
use thinmap::geom::{wrap_angle, Pose2};
use thinmap::localization::{
    correct_with_corners, match_scan, thinned_points, CornerParams, CornerSettings, LocalMap,
    MatcherParams, MatcherSettings, ScanMatch,
};

use std::path::Path;

use thinmap::localization::{Corrector, LocalizationParams, LocalizationSettings};
use thinmap::scenario::{run_scenario, PoseSourceSpec, RunOptions, Scenario};

use crate::mapping::world::World;

/// A room with an alcove, a pillar and a wall stub: no symmetry a match could slide along.
fn room() -> World {
    World::default()
        .rect([0.0, 0.0], [8.0, 6.0])
        .rect([5.0, 3.5], [5.6, 4.1])
        .wall([2.0, 0.0], [2.0, 1.5])
        .wall([0.0, 4.0], [1.2, 4.0])
        .wall([6.5, 1.0], [7.5, 1.0])
}

fn robot_points(world: &World, pose: Pose2, params: &MatcherParams) -> Vec<[f64; 2]> {
    let scan = world.scan(pose);
    let points = thinmap::features::ScanPoints::from_scan(&scan);
    thinned_points(&points.points_m, params.point_spacing_m)
}

/// A local map rendered from `known` and from poses around the room.
fn rendered_map(world: &World, known: Pose2, params: &MatcherParams) -> LocalMap {
    let mut map = LocalMap::new(params);
    for pose in [
        known,
        Pose2::new(3.0, 2.5, 0.0),
        Pose2::new(4.0, 3.0, 1.6),
        Pose2::new(5.0, 2.0, 3.1),
        Pose2::new(2.5, 4.5, -1.5),
    ] {
        map.add_if_keyframe(
            &pose,
            &robot_points(world, pose, params),
            [0.0, 0.0],
            params,
        );
    }
    map
}

/// The scan at `truth` matched to a map rendered from it (and from others around the room)
/// from a prior `offset_m` away at `offset_angle` and `offset_deg` off in heading: the match
/// and how far it is off, metres and degrees.
fn match_from_offset(
    truth: Pose2,
    (offset_m, offset_angle, offset_deg): (f64, f64, f64),
) -> (ScanMatch, f64, f64) {
    let params = MatcherParams::try_from(&MatcherSettings::default()).unwrap();
    let world = room();
    let map = rendered_map(&world, truth, &params);
    let prior = Pose2::new(
        truth.x + offset_m * offset_angle.cos(),
        truth.y + offset_m * offset_angle.sin(),
        truth.theta + offset_deg.to_radians(),
    );
    let found = match_scan(&map, &robot_points(&world, truth, &params), &prior, &params);
    let error_m = (found.pose.x - truth.x).hypot(found.pose.y - truth.y);
    let error_deg = wrap_angle(found.pose.theta - truth.theta)
        .to_degrees()
        .abs();
    (found, error_m, error_deg)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A scan matched to a map rendered from its known pose (and from others around the room),
    /// from a prior off by up to 0.3 m and 5°, finds the pose within a cell (0.1 m) and 0.5°.
    #[test]
    fn the_matcher_finds_the_pose_from_a_prior_off_by_30_cm_and_5_degrees(
        x in 2.5..4.8f64, y in 1.8..3.3f64, theta in -3.1..3.1f64,
        offset_angle in -std::f64::consts::PI..std::f64::consts::PI, offset_m in 0.0..0.3f64, offset_deg in -5.0..5.0f64,
    ) {
        let (found, error_m, error_deg) =
            match_from_offset(Pose2::new(x, y, theta), (offset_m, offset_angle, offset_deg));
        prop_assert!(found.accepted, "score {}", found.score);
        prop_assert!(error_m < 0.1 && error_deg < 0.5, "off by {error_m:.3} m, {error_deg:.2}°");
    }
}

/// The case of the basin law that CI drew on 12-24: the fine stage's pull to a prior 4.1° off
/// left the match 0.57° away while its cost was (1 − M)², flat at the peak.
#[test]
fn a_prior_four_degrees_off_does_not_hold_the_match_back() {
    let truth = Pose2::new(3.828, 3.251, 0.0271);
    let (_, error_m, error_deg) = match_from_offset(truth, (0.198, 1.110, -4.11));
    assert!(
        error_m < 0.1 && error_deg < 0.5,
        "off by {error_m:.3} m, {error_deg:.2}°"
    );
}

/// The landmarks a run would have built from scans at the true poses, confirmed.
fn true_landmarks(world: &World, poses: &[Pose2], features: &FeatureParams) -> LandmarkStore {
    let mut store = LandmarkStore::new(LandmarkParams::default());
    for pose in poses {
        for corner in Extractor::Paper
            .extract(&world.scan(*pose), features)
            .corners
        {
            store.observe(&corner.transformed(pose));
        }
    }
    store
}

#[test]
fn corners_seen_again_pull_a_drifted_pose_back_to_the_truth() {
    let world = room();
    let features = FeatureParams::default();
    let poses = [
        Pose2::new(3.0, 2.5, 0.3),
        Pose2::new(3.2, 2.6, 0.5),
        Pose2::new(3.4, 2.4, 0.1),
        Pose2::new(3.1, 2.3, -0.2),
        Pose2::new(3.3, 2.2, 0.0),
    ];
    let store = true_landmarks(&world, &poses, &features);
    assert!(store.confirmed().count() >= 2, "the room shows corners");
    let params = CornerParams::try_from(&CornerSettings::default()).unwrap();
    let truth = Pose2::new(3.05, 2.45, 0.28);
    let corners = Extractor::Paper
        .extract(&world.scan(truth), &features)
        .corners;
    let mut pose = Pose2::new(3.25, 2.3, 0.28 + 4f64.to_radians());
    let mut covariance =
        nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(0.04, 0.04, 0.01));
    let update = correct_with_corners(&mut pose, &mut covariance, &corners, &store, &params);
    assert!(update.used >= 2, "{update:?}");
    let error_m = (pose.x - truth.x).hypot(pose.y - truth.y);
    let error_deg = wrap_angle(pose.theta - truth.theta).to_degrees().abs();
    assert!(
        error_m < 0.05 && error_deg < 1.0,
        "off by {error_m:.3} m, {error_deg:.2}°"
    );
}

#[test]
fn a_corner_of_the_other_kind_or_beyond_the_gate_is_not_used() {
    let world = room();
    let features = FeatureParams::default();
    let store = true_landmarks(&world, &[Pose2::new(3.0, 2.5, 0.3); 3], &features);
    let params = CornerParams::try_from(&CornerSettings::default()).unwrap();
    let truth = Pose2::new(3.0, 2.5, 0.3);
    let corners = Extractor::Paper
        .extract(&world.scan(truth), &features)
        .corners;
    // Off by 2 m with a confident covariance: nothing passes the gates, nothing moves.
    let far = Pose2::new(5.0, 2.5, 0.3);
    let mut pose = far;
    let mut covariance =
        nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1e-4, 1e-4, 1e-4));
    let update = correct_with_corners(&mut pose, &mut covariance, &corners, &store, &params);
    assert_eq!((update.used, pose), (0, far));
}

/// The noisy scenario's run with each pose source: (ATE m, thinning's cycles, the GVG's).
fn noisy_run(pose_source: PoseSourceSpec, correctors: &[Corrector]) -> (f64, usize, usize) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/noisy.ron");
    let mut scenario = Scenario::load(&path).unwrap();
    scenario.spec.pose_source = pose_source;
    let settings = LocalizationSettings {
        correctors: correctors.to_vec(),
        ..LocalizationSettings::default()
    };
    scenario.localization = LocalizationParams::try_from(&settings).unwrap();
    let report = run_scenario(&scenario, &RunOptions::default())
        .unwrap()
        .report;
    let claims = report.claims.unwrap();
    let ate_m = report.localization.ate_m.unwrap();
    (ate_m, claims.thinning.cycles, claims.gvg.unwrap().cycles)
}

/// The noisy scenario (the LMS200 at its worst, odometry at twice the default drift): by
/// odometry its walls smear into copies; estimated, its graph has the world's one loop, as
/// with the true poses, and the corners alone already pull the poses toward the truth.
#[test]
fn slam_gives_the_noisy_scenario_the_worlds_cycle_rank() {
    use Corrector::{Corners, ScanMatching};
    let (odometry_m, _, _) = noisy_run(PoseSourceSpec::Odometry, &[]);
    let (slam_m, cycles, gvg_cycles) = noisy_run(PoseSourceSpec::Slam, &[ScanMatching, Corners]);
    let (corners_m, _, _) = noisy_run(PoseSourceSpec::Slam, &[Corners]);
    assert!(slam_m <= 0.05, "ATE {slam_m} m");
    assert_eq!((cycles, gvg_cycles), (1, 1));
    assert!(
        corners_m < 0.5 * odometry_m,
        "corners {corners_m} m, odometry {odometry_m} m"
    );
}

/// The office's tour with odometry equal to the truth, exact ranges and nothing moving: what
/// error is left is the scan matcher's own. Measured 0.074 m (12-24); the 5 cm for the
/// noisy office is not met, and this bound only keeps the matcher from getting worse where
/// its input is perfect (docs/findings.md, "Why the office misses 5 cm").
#[test]
fn given_perfect_inputs_the_matcher_stays_within_10_cm_where_nothing_moves() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/localization/office_static_perfect_inputs.ron");
    let mut scenario = Scenario::load(&path).unwrap();
    scenario.spec.pose_source = PoseSourceSpec::Slam;
    let settings = LocalizationSettings {
        loop_closure: false,
        ..LocalizationSettings::default()
    };
    scenario.localization = LocalizationParams::try_from(&settings).unwrap();
    let report = run_scenario(&scenario, &RunOptions::default())
        .unwrap()
        .report;
    let ate_m = report.localization.ate_m.unwrap();
    assert!(ate_m <= 0.10, "ATE {ate_m} m");
}

/// `replay --poses slam --relations` on the first scans of the raw Intel log: poses.txt gives
/// every scan's stamp as the log wrote it, and the relations within those scans score the poses.
#[test]
fn replay_with_slam_writes_the_logs_stamps_and_scores_the_relations() {
    use std::io::{BufRead, Write};
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("intel_head.clf");
    let gz = std::fs::File::open(crate::shared_path("data/intel/intel.clf.gz")).unwrap();
    let lines = std::io::BufReader::new(flate2::read::MultiGzDecoder::new(gz)).lines();
    let head: Vec<String> = lines.take(3000).map(Result::unwrap).collect();
    let mut file = std::fs::File::create(&log).unwrap();
    for line in &head {
        writeln!(file, "{line}").unwrap();
    }
    drop(file);
    let out = dir.path().join("out");
    let relations = crate::shared_path("data/intel/intel.relations");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args([
            "replay",
            log.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-mcap",
        ])
        .args([
            "--poses",
            "slam",
            "--relations",
            relations.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let stamps: Vec<&str> = (head.iter())
        .filter(|l| l.starts_with("FLASER"))
        .map(|l| l.split_whitespace().rev().nth(2).unwrap())
        .collect();
    let poses = std::fs::read_to_string(out.join("poses.txt")).unwrap();
    let written: Vec<&str> = (poses.lines())
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(written, stamps);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let scored = &report["localization"]["relations"];
    assert!(scored["used"].as_u64().unwrap() > 20, "{scored}");
    assert!(
        scored["translation_m_mean"].as_f64().unwrap() < 0.15,
        "{scored}"
    );
    assert_eq!(report["localization"]["poses"], "slam");
    // Loop closure is on by default: its loops are a relations file of their own, and the map,
    // following each solve's poses, keeps incremental = batch of the final poses.
    assert_eq!(report["incremental_vs_batch"]["cycle_rank_equal"], true);
    let rebuild = &report["localization"]["rebuild"];
    assert_eq!(rebuild["tolerance_m"], 0.1, "{rebuild}");
    let each = rebuild["each"].as_array().unwrap();
    assert_eq!(rebuild["rebuilds"].as_u64().unwrap(), each.len() as u64);
    assert!(
        each.iter().all(|r| r["windows"].as_u64().unwrap() > 0),
        "{rebuild}"
    );
    let loops = thinmap::localization::Relations::read(&out.join("loops.txt")).unwrap();
    let tallies = report["localization"]["loops"].as_object().unwrap();
    let accepted: u64 = tallies
        .values()
        .map(|t| t["accepted"].as_u64().unwrap())
        .sum();
    assert_eq!(loops.relations().len() as u64, accepted);
    let graph = &report["localization"]["pose_graph"];
    assert!(graph["nodes"].as_u64().unwrap() > 100, "{graph}");
    assert_eq!(
        graph["loop_constraints"].as_u64().unwrap(),
        accepted,
        "{graph}"
    );
}

/// Relocalization in the corrected Intel log, every 30th scan held out: where a scan holds a
/// corner of a mapped kind, its corners find the pose (within 0.3 m and 5°) far more often than
/// not; the brute-force search always answers.
#[test]
fn corners_relocalize_the_scans_that_hold_them() {
    use thinmap::study::{run_relocalization_study, RelocalizationStudy};
    let study = RelocalizationStudy {
        log: crate::shared_path("data/intel/intel-corrected.log.gz"),
        hold_out_every: 30,
        search_step_m: 1.0,
        search_step_deg: 5.0,
    };
    let [corners, search] = run_relocalization_study(&study).unwrap();
    assert_eq!((corners.scans, search.scans), (31, 31));
    assert!(corners.answered >= 5, "{corners:?}");
    assert!(
        corners.succeeded * 10 >= corners.answered * 7,
        "{corners:?}"
    );
    assert_eq!(search.answered, search.scans, "{search:?}");
}

/// What a local map counts as seen, from one keyframe in the room at (3, 2.5) facing east
/// (+x), its pillar spanning x 5 to 5.6 and y 3.5 to 4.1.
#[test]
fn a_local_map_keeps_the_returns_its_keyframes_saw_and_those_where_none_looked() {
    let params = MatcherParams::try_from(&MatcherSettings {
        overlap_tolerance_m: Some(0.1),
        ..MatcherSettings::default()
    })
    .unwrap();
    let world = room();
    let keyframe = Pose2::new(3.0, 2.5, 0.0);
    let mut map = LocalMap::new(&params);
    map.add_if_keyframe(
        &keyframe,
        &robot_points(&world, keyframe, &params),
        [0.0, 0.0],
        &params,
    );
    // In the robot frame of the keyframe's own pose.
    let on_the_east_wall = [5.0, 0.0];
    let behind_the_pillar = [3.5, 1.5]; // (6.5, 4.0): the pillar's south face hides it
    let where_the_laser_never_looked = [-2.0, 0.0]; // behind the 180° laser
    let points = [
        on_the_east_wall,
        behind_the_pillar,
        where_the_laser_never_looked,
    ];
    assert_eq!(
        map.seen(&points, &keyframe, 0.1),
        vec![on_the_east_wall, where_the_laser_never_looked]
    );
    // A return beyond the pillar by less than the tolerance still counts: that way the
    // keyframe's beam stopped at the pillar 2.5 m away, and the point is 3.8 m away.
    assert_eq!(map.seen(&points, &keyframe, 3.0).len(), 3);
}
