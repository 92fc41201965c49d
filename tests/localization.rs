//! The pose estimator: the scan matcher's basin, the corner corrector on known landmarks, and
//! the estimator against odometry drift on synthetic scans.

use proptest::prelude::*;
use thinmap::features::{Extractor, FeatureParams, LandmarkParams, LandmarkStore};
use thinmap::geom::{wrap_angle, Pose2};
use thinmap::localization::{
    correct_with_corners, match_scan, thinned_points, CornerParams, CornerSettings, LocalMap,
    MatcherParams, MatcherSettings,
};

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

/// A local map of scans taken at known poses around the room.
fn rendered_map(world: &World, params: &MatcherParams) -> LocalMap {
    let mut map = LocalMap::new(params);
    for pose in [
        Pose2::new(3.0, 2.5, 0.0),
        Pose2::new(4.0, 3.0, 1.6),
        Pose2::new(5.0, 2.0, 3.1),
        Pose2::new(2.5, 4.5, -1.5),
    ] {
        map.add_if_keyframe(&pose, &robot_points(world, pose, params), params);
    }
    map
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// From a prior off by up to 0.3 m and 5°, the matcher finds the true pose within a cell
    /// (0.1 m) and 0.5°.
    #[test]
    fn the_matcher_finds_the_pose_from_a_prior_off_by_30_cm_and_5_degrees(
        x in 2.5..4.8f64, y in 1.8..3.3f64, theta in -3.1..3.1f64,
        offset_angle in -3.14..3.14f64, offset_m in 0.0..0.3f64, offset_deg in -5.0..5.0f64,
    ) {
        let params = MatcherParams::try_from(&MatcherSettings::default()).unwrap();
        let world = room();
        let map = rendered_map(&world, &params);
        let truth = Pose2::new(x, y, theta);
        let prior = Pose2::new(
            x + offset_m * offset_angle.cos(),
            y + offset_m * offset_angle.sin(),
            theta + offset_deg.to_radians(),
        );
        let found = match_scan(&map, &robot_points(&world, truth, &params), &prior, &params);
        let error_m = (found.pose.x - x).hypot(found.pose.y - y);
        let error_deg = wrap_angle(found.pose.theta - theta).to_degrees().abs();
        prop_assert!(found.accepted, "score {}", found.score);
        prop_assert!(error_m < 0.1 && error_deg < 0.5, "off by {error_m:.3} m, {error_deg:.2}°");
    }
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
