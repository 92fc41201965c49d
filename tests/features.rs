//! Integration tests: scan segmentation, lines and corners, on scans ray-cast from hand-made rooms.

use std::f64::consts::{FRAC_PI_2, PI};

use proptest::prelude::*;
use thinmap::features::{
    Corner, CornerKind, CornerPoint, Extractor, FeatureParams, FeatureRun, FeatureTruth, Landmark,
    LandmarkParams, LandmarkSettings, LandmarkStore, ScanFeatures, ScanPoints, VisibleWall,
};
use thinmap::frame::{LaserScan, SensorFrame};
use thinmap::geom::{wrap_angle, Pose2, RasterFrame};
use thinmap::hybrid::{
    attach_feature_nodes, hybrid_map, HybridEdge, HybridKind, HybridMap, HybridNode,
};
use thinmap::io::graph_json::{parse_graph_json, GraphJson, NodeJson};
use thinmap::topology::NodeKind;
use thinmap::truth::true_corners as world_corners;
use thinmap::world::{Solid, SolidKind, World};

const BOTH: [Extractor; 2] = [Extractor::Paper, Extractor::SplitMerge];

/// Walls as segments in the world.
type Walls = Vec<[[f64; 2]; 2]>;

/// A closed polygon's edges.
fn polygon(vertices: &[[f64; 2]]) -> Walls {
    (0..vertices.len())
        .map(|i| [vertices[i], vertices[(i + 1) % vertices.len()]])
        .collect()
}

/// A ray-cast LMS200 scan: 361 beams at 0.5° from −90°, 8.192 m maximum, the laser at
/// `world_from_laser`.
fn lms200(walls: &Walls, world_from_laser: Pose2) -> LaserScan {
    cast(
        walls,
        world_from_laser,
        -FRAC_PI_2,
        0.5_f64.to_radians(),
        361,
    )
}

fn cast(walls: &Walls, world_from_laser: Pose2, start: f64, step: f64, beams: usize) -> LaserScan {
    let max_range_m = 8.192;
    let o = world_from_laser.translation();
    let ranges_m = (0..beams)
        .map(|i| {
            let (sin, cos) = (world_from_laser.theta + start + i as f64 * step).sin_cos();
            let d = [cos, sin];
            let hit = walls
                .iter()
                .filter_map(|[p, q]| {
                    let e = [q[0] - p[0], q[1] - p[1]];
                    let po = [p[0] - o[0], p[1] - o[1]];
                    let denom = cross(d, e);
                    if denom.abs() < 1e-12 {
                        return None;
                    }
                    let (t, s) = (cross(po, e) / denom, cross(po, d) / denom);
                    (t > 0.0 && (0.0..=1.0).contains(&s)).then_some(t)
                })
                .fold(f64::INFINITY, f64::min);
            if hit < max_range_m {
                hit
            } else {
                f64::INFINITY
            }
        })
        .collect();
    LaserScan {
        start_angle_rad: start,
        angle_step_rad: step,
        max_range_m,
        ranges_m,
        robot_from_laser: Pose2::IDENTITY,
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn intersection_params() -> FeatureParams {
    FeatureParams {
        corner_point: CornerPoint::Intersection,
        ..Default::default()
    }
}

/// The corners of a counter-clockwise room polygon as the extractor should report them:
/// position, free-space bisector and kind.
fn true_corners(vertices: &[[f64; 2]]) -> Vec<([f64; 2], f64, CornerKind)> {
    let n = vertices.len();
    (0..n)
        .map(|i| {
            let (a, v, b) = (
                vertices[(i + n - 1) % n],
                vertices[i],
                vertices[(i + 1) % n],
            );
            let unit = |p: [f64; 2]| {
                let d = [p[0] - v[0], p[1] - v[1]];
                let l = d[0].hypot(d[1]);
                [d[0] / l, d[1] / l]
            };
            let (u1, u2) = (unit(a), unit(b));
            let arms = [u1[0] + u2[0], u1[1] + u2[1]];
            // A left turn of a counter-clockwise room is one of its inner (concave) corners.
            if cross([v[0] - a[0], v[1] - a[1]], [b[0] - v[0], b[1] - v[1]]) > 0.0 {
                (v, arms[1].atan2(arms[0]), CornerKind::Concave)
            } else {
                (v, (-arms[1]).atan2(-arms[0]), CornerKind::Convex)
            }
        })
        .collect()
}

/// An L-shaped room, counter-clockwise: five concave corners, and the convex vertex (2, 1) that
/// pokes into it.
const L_VERTICES: [[f64; 2]; 6] = [
    [-2.0, -2.0],
    [6.0, -2.0],
    [6.0, 1.0],
    [2.0, 1.0],
    [2.0, 4.0],
    [-2.0, 4.0],
];

#[test]
fn an_l_corner_at_a_known_pose_and_angle() {
    let walls: Walls = vec![[[4.0, -3.0], [4.0, 2.0]], [[4.0, 2.0], [-1.0, 2.0]]];
    let world_from_laser = Pose2::new(1.0, 0.0, 0.5);
    let scan = lms200(&walls, world_from_laser);
    for extractor in BOTH {
        let exact = extractor.extract(&scan, &intersection_params());
        assert_eq!(exact.lines.len(), 2, "{extractor:?}");
        // From this pose no point lies across the corner in either line (both are exact), so the
        // corner is exact too; `every_corner_is_a_true_vertex` bounds the other case.
        assert!(exact.lines.iter().all(|l| l.rms_residual_m < 1e-9));
        let x_eq_4 = exact.lines[0].transformed(&world_from_laser);
        assert!(x_eq_4.normal_rad.abs() < 1e-9 && (x_eq_4.distance_m - 4.0).abs() < 1e-9);
        assert_eq!(exact.corners.len(), 1, "{extractor:?}");
        let c = exact.corners[0].transformed(&world_from_laser);
        assert!(dist(c.point_m(), [4.0, 2.0]) < 1e-9, "{extractor:?} {c:?}");
        assert!(
            wrap_angle(c.alpha_rad + 0.75 * PI).abs() < 1e-9,
            "{extractor:?} {c:?}"
        );
        assert_eq!((c.kind, c.lines), (CornerKind::Concave, [0, 1]));

        // The paper's eq. (7): the midpoint of the facing endpoints, inside the corner by about
        // a beam spacing (here about 4 cm), with the same α.
        let mid = extractor.extract(&scan, &FeatureParams::default());
        let m = mid.corners[0].transformed(&world_from_laser);
        assert!(
            m.x_m < 4.0 && m.y_m < 2.0 && dist(m.point_m(), [4.0, 2.0]) < 0.05,
            "{m:?}"
        );
        assert!(wrap_angle(m.alpha_rad - c.alpha_rad).abs() < 1e-9);
    }
}

#[test]
fn a_pillar_corner_is_convex_with_alpha_away_from_the_solid() {
    let walls = polygon(&[[3.0, -0.5], [4.0, -0.5], [4.0, 0.5], [3.0, 0.5]]);
    let world_from_laser = Pose2::new(0.0, -1.5, 0.4);
    let scan = lms200(&walls, world_from_laser);
    for extractor in BOTH {
        let f = extractor.extract(&scan, &intersection_params());
        assert_eq!(f.corners.len(), 1, "{extractor:?} {f:?}");
        let c = f.corners[0].transformed(&world_from_laser);
        assert_eq!(c.kind, CornerKind::Convex);
        assert!(dist(c.point_m(), [3.0, -0.5]) < 1e-9);
        assert!(wrap_angle(c.alpha_rad + 0.75 * PI).abs() < 1e-9, "{c:?}");
    }
}

#[test]
fn a_wall_at_a_grazing_angle_is_one_line_until_its_spacing_passes_eps_d() {
    // The wall y = 1 seen from the origin: at x = 5 its points are 0.23 m apart, under ε_d.
    let short: Walls = vec![[[-1.0, 1.0], [5.0, 1.0]]];
    for extractor in BOTH {
        let f = extractor.extract(&lms200(&short, Pose2::IDENTITY), &FeatureParams::default());
        assert_eq!(f.lines.len(), 1, "{extractor:?}");
        let line = f.lines[0];
        assert!((line.normal_rad - FRAC_PI_2).abs() < 1e-9 && (line.distance_m - 1.0).abs() < 1e-9);
        assert!(
            line.start_m[0] > 4.7 && line.end_m[0].abs() < 1e-9,
            "{line:?}"
        );
    }
    // Out to x = 8 the spacing reaches 0.56 m. ε_d applies raw, as in the paper: the far points,
    // each farther than ε_d from its neighbours, are left out, and the line stops where the
    // spacing first drops to ε_d.
    let long: Walls = vec![[[-1.0, 1.0], [8.0, 1.0]]];
    let scan = lms200(&long, Pose2::IDENTITY);
    let points = ScanPoints::from_scan(&scan);
    let params = FeatureParams::default();
    let first_joined = (1..points.len())
        .find(|&i| dist(points.points_m[i - 1], points.points_m[i]) <= params.point_gap_m)
        .unwrap();
    let expected_start_x = points.points_m[first_joined - 1][0];
    assert!((5.0..6.0).contains(&expected_start_x));
    for extractor in BOTH {
        let f = extractor.extract(&scan, &params);
        assert_eq!(f.lines.len(), 1, "{extractor:?}");
        assert!((f.lines[0].start_m[0] - expected_start_x).abs() < 1e-9);
        let loose = FeatureParams {
            point_gap_m: 0.6,
            ..params
        };
        assert!(extractor.extract(&scan, &loose).lines[0].start_m[0] > 7.5);
    }
}

#[test]
fn a_gap_between_collinear_walls_gives_two_lines() {
    let world_from_laser = Pose2::new(0.0, 0.0, FRAC_PI_2);
    let gap: Walls = vec![[[-3.0, 2.0], [-0.3, 2.0]], [[0.3, 2.0], [3.0, 2.0]]];
    let mut behind = gap.clone();
    behind.push([[-1.0, 5.0], [1.0, 5.0]]);
    for (walls, expected_lines) in [(gap, 2), (behind, 3)] {
        for extractor in BOTH {
            let f = extractor.extract(&lms200(&walls, world_from_laser), &FeatureParams::default());
            let world: Vec<_> = f
                .lines
                .iter()
                .map(|l| l.transformed(&world_from_laser))
                .collect();
            assert_eq!(world.len(), expected_lines, "{extractor:?} {world:?}");
            let (right, left) = (world[0], world[expected_lines - 1]);
            for wall in [right, left] {
                assert!((wall.normal_rad - FRAC_PI_2).abs() < 1e-9);
                assert!((wall.distance_m - 2.0).abs() < 1e-9);
            }
            // The facing ends are the returns nearest the gap, within a beam spacing (2 cm) of it.
            assert!((0.3..0.32).contains(&right.end_m[0]), "{right:?}");
            assert!((-0.32..=-0.3).contains(&left.start_m[0]), "{left:?}");
            assert!(f.corners.is_empty());
        }
    }
}

#[test]
fn a_wall_whose_slopes_straddle_the_seam_stays_one_segment() {
    // Beams from 0° to 180° over the wall y = 2, run in −x: every slope is near ±180°. A zig-zag
    // of ±0.5 mm in range makes consecutive slopes alternate between the two sides of the seam.
    let walls: Walls = vec![[[-3.0, 2.0], [3.0, 2.0]]];
    let mut scan = cast(&walls, Pose2::IDENTITY, 0.0, 0.5_f64.to_radians(), 361);
    for (i, r) in scan.ranges_m.iter_mut().enumerate() {
        *r += if i % 2 == 0 { 5e-4 } else { -5e-4 };
    }
    let points = ScanPoints::from_scan(&scan);
    let slopes: Vec<f64> = points
        .points_m
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]))
        .collect();
    let flips = slopes
        .windows(2)
        .filter(|s| s[0] * s[1] < 0.0 && s[0].abs() > 3.0 && s[1].abs() > 3.0)
        .count();
    assert!(
        flips > 50,
        "the test must cross the seam, crossed it {flips} times"
    );
    let tight = FeatureParams {
        slope_tolerance_rad: 10_f64.to_radians(),
        ..Default::default()
    };
    for extractor in BOTH {
        let f = extractor.extract(&scan, &tight);
        assert_eq!(f.lines.len(), 1, "{extractor:?}");
        assert_eq!(f.lines[0].point_count, points.len());
    }
}

#[test]
fn degenerate_scans_give_no_corners_and_no_panic() {
    let room = polygon(&L_VERTICES);
    let good = lms200(&room, Pose2::new(0.0, -1.0, 0.2));
    let with = |f: &dyn Fn(&mut LaserScan)| {
        let mut scan = good.clone();
        f(&mut scan);
        scan
    };
    let nothing = [
        with(&|s| s.ranges_m.clear()),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = f64::NAN)),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = f64::INFINITY)),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = s.max_range_m)),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = -*r)),
        with(&|s| s.ranges_m.truncate(1)),
        with(&|s| s.angle_step_rad = f64::NAN),
        // Every third reading NaN: no run is long enough for a line.
        with(&|s| s.ranges_m.iter_mut().step_by(3).for_each(|r| *r = f64::NAN)),
    ];
    let no_corners = [
        // All the points on one ray: radial and collinear.
        with(&|s| s.angle_step_rad = 0.0),
        // One straight wall.
        lms200(&vec![[[3.0, -5.0], [3.0, 5.0]]], Pose2::IDENTITY),
        // Ranges beyond any float's square, with an unlimited maximum.
        with(&|s| {
            s.max_range_m = f64::INFINITY;
            s.ranges_m.iter_mut().for_each(|r| *r *= 1e300);
        }),
    ];
    for extractor in BOTH {
        for scan in &nothing {
            assert_eq!(
                extractor.extract(scan, &FeatureParams::default()),
                ScanFeatures::default(),
                "{extractor:?}"
            );
        }
        for scan in &no_corners {
            let f = extractor.extract(scan, &FeatureParams::default());
            assert!(f.corners.is_empty(), "{extractor:?} {f:?}");
        }
    }
}

#[test]
fn split_and_merge_finds_the_papers_lines_on_a_clean_room() {
    let room = polygon(&L_VERTICES);
    for pose in [
        Pose2::new(0.0, -1.0, 0.2),
        Pose2::new(-1.0, 2.5, -0.7),
        Pose2::new(1.0, 0.0, 2.8),
    ] {
        let scan = lms200(&room, pose);
        let paper = Extractor::Paper.extract(&scan, &intersection_params());
        let baseline = Extractor::SplitMerge.extract(&scan, &intersection_params());
        assert!(paper.lines.len() >= 3);
        assert_eq!(paper.lines.len(), baseline.lines.len(), "{pose:?}");
        for (a, b) in paper.lines.iter().zip(&baseline.lines) {
            // A point at a vertex lies on both walls, and the two extractors may give it to
            // different sides: one point, at most ε_d from the true end.
            assert!(
                wrap_angle(a.normal_rad - b.normal_rad).abs() < 2_f64.to_radians(),
                "{a:?} {b:?}"
            );
            assert!((a.distance_m - b.distance_m).abs() < 0.02);
            assert!(a.point_count.abs_diff(b.point_count) <= 2);
            let tolerance_m = FeatureParams::default().point_gap_m;
            assert!(
                dist(a.start_m, b.start_m) < tolerance_m && dist(a.end_m, b.end_m) < tolerance_m
            );
        }
        assert_eq!(paper.corners.len(), baseline.corners.len());
    }
}

#[test]
fn with_lms200_noise_corners_stay_true_and_close() {
    use rand::SeedableRng;
    use rand_distr::Distribution;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let Ok(noise) = rand_distr::Normal::new(0.0, 0.005) else {
        unreachable!("a valid deviation")
    };
    let room = polygon(&L_VERTICES);
    let truth = true_corners(&L_VERTICES);
    for extractor in BOTH {
        let (mut clean, mut found, mut matched, mut error_m) = (0, 0, 0, 0.0);
        for k in 0..40 {
            let pose = Pose2::new(
                -1.0 + 0.1 * k as f64,
                -1.0 + 0.05 * k as f64,
                0.3 + 0.05 * k as f64,
            );
            let mut scan = lms200(&room, pose);
            clean += extractor
                .extract(&scan, &intersection_params())
                .corners
                .len();
            scan.ranges_m
                .iter_mut()
                .for_each(|r| *r += noise.sample(&mut rng));
            for c in extractor.extract(&scan, &intersection_params()).corners {
                let c = c.transformed(&pose);
                found += 1;
                if let Some((p, _, _)) = truth.iter().find(|(p, alpha, kind)| {
                    dist(*p, c.point_m()) < 0.1
                        && wrap_angle(alpha - c.alpha_rad).abs() < 5_f64.to_radians()
                        && *kind == c.kind
                }) {
                    matched += 1;
                    error_m += dist(*p, c.point_m());
                }
            }
        }
        assert!(
            matched as f64 >= 0.98 * found as f64,
            "{extractor:?}: {matched}/{found}"
        );
        assert!(
            found as f64 >= 0.85 * clean as f64,
            "{extractor:?}: {found}/{clean}"
        );
        assert!(
            error_m / (matched as f64) < 0.005,
            "{extractor:?}: {error_m}"
        );
    }
}

/// How far a corner extracted from a clean scan of the L room may lie from its vertex (metres)
/// and α from its bisector (degrees), for the paper's extractor and split-and-merge. Measured by
/// `sweep_worst_clean_corner_errors` over 107,352 poses: 2.8 mm and 0.092° (paper), 5.1 mm and
/// 0.135° (split-and-merge, whose vertex point may go to the wrong side). Before the paper's
/// segmentation moved the first point past a corner back to its wall, the paper's worst case was
/// 2.1 cm and 2.03° (the seed in `features.proptest-regressions`).
const CLEAN_CORNER_BOUNDS: [(f64, f64); 2] = [(0.004, 0.15), (0.006, 0.15)];

/// Poses inside the L room's lower part, any heading.
fn room_pose() -> impl Strategy<Value = Pose2> {
    (-1.5..5.5_f64, -1.5..0.5_f64, -PI..PI).prop_map(|(x, y, theta)| Pose2::new(x, y, theta))
}

fn any_pose() -> impl Strategy<Value = Pose2> {
    (-50.0..50.0_f64, -50.0..50.0_f64, -PI..PI).prop_map(|(x, y, theta)| Pose2::new(x, y, theta))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Extraction commutes with rigid motions: the features of moved points are the moved
    /// features. Rotations carry the slopes across ±π and flip every sign the kind test uses.
    #[test]
    fn features_of_moved_points_are_moved_features(pose in room_pose(), moved_from_laser in any_pose()) {
        let points = ScanPoints::from_scan(&lms200(&polygon(&L_VERTICES), pose));
        for extractor in BOTH {
            let here = extractor.extract_points(&points, &intersection_params());
            let there = extractor.extract_points(&points.transformed(&moved_from_laser), &intersection_params());
            prop_assert_eq!(here.lines.len(), there.lines.len());
            prop_assert_eq!(here.corners.len(), there.corners.len());
            for (a, b) in here.lines.iter().zip(&there.lines) {
                let a = a.transformed(&moved_from_laser);
                prop_assert!(dist(a.start_m, b.start_m) < 1e-6 && dist(a.end_m, b.end_m) < 1e-6);
                prop_assert!(wrap_angle(a.normal_rad - b.normal_rad).abs() < 1e-6);
                prop_assert!((a.distance_m - b.distance_m).abs() < 1e-6);
            }
            for (a, b) in here.corners.iter().zip(&there.corners) {
                let a = a.transformed(&moved_from_laser);
                prop_assert!(dist(a.point_m(), b.point_m()) < 1e-6, "{:?} {:?}", a, b);
                prop_assert!(wrap_angle(a.alpha_rad - b.alpha_rad).abs() < 1e-6);
                prop_assert_eq!((a.kind, a.lines), (b.kind, b.lines));
            }
        }
    }

    /// On clean scans from anywhere in the room, every corner is a true vertex, with its
    /// free-space bisector and its kind.
    #[test]
    fn every_corner_is_a_true_vertex(pose in room_pose()) {
        let truth = true_corners(&L_VERTICES);
        let scan = lms200(&polygon(&L_VERTICES), pose);
        for (extractor, (tolerance_m, tolerance_deg)) in BOTH.into_iter().zip(CLEAN_CORNER_BOUNDS) {
            for c in extractor.extract(&scan, &intersection_params()).corners {
                let c = c.transformed(&pose);
                let matched = truth.iter().any(|(p, alpha, kind)| {
                    dist(*p, c.point_m()) < tolerance_m
                        && wrap_angle(alpha - c.alpha_rad).abs() < f64::to_radians(tolerance_deg)
                        && *kind == c.kind
                });
                prop_assert!(matched, "{:?}: {:?} from {:?}", extractor, c, pose);
            }
        }
    }
}

/// The sweep `CLEAN_CORNER_BOUNDS` comes from: every 0.1 m of the room's lower part, every 5° of
/// heading. Slow in a debug build: `cargo test --release --test tests sweep -- --ignored`.
#[test]
#[ignore]
fn sweep_worst_clean_corner_errors() {
    let truth = true_corners(&L_VERTICES);
    let room = polygon(&L_VERTICES);
    for (extractor, (bound_m, bound_deg)) in BOTH.into_iter().zip(CLEAN_CORNER_BOUNDS) {
        let (mut worst_m, mut worst_deg, mut n) = (0.0_f64, 0.0_f64, 0);
        let mut worst_pose = Pose2::IDENTITY;
        for ix in 0..=70 {
            for iy in 0..=20 {
                for it in 0..72 {
                    let pose = Pose2::new(
                        -1.5 + 0.1 * ix as f64,
                        -1.5 + 0.1 * iy as f64,
                        -PI + it as f64 * 5_f64.to_radians() + 0.013,
                    );
                    let scan = lms200(&room, pose);
                    for c in extractor.extract(&scan, &intersection_params()).corners {
                        let c = c.transformed(&pose);
                        let Some((p, alpha, _)) = truth
                            .iter()
                            .filter(|(_, _, k)| *k == c.kind)
                            .min_by(|a, b| {
                                dist(a.0, c.point_m()).total_cmp(&dist(b.0, c.point_m()))
                            })
                        else {
                            continue;
                        };
                        n += 1;
                        let e_deg = wrap_angle(alpha - c.alpha_rad).abs().to_degrees();
                        worst_m = worst_m.max(dist(*p, c.point_m()));
                        if e_deg > worst_deg {
                            worst_deg = e_deg;
                            worst_pose = pose;
                        }
                    }
                }
            }
        }
        println!(
            "{extractor:?}: {n} corners, worst {worst_m:.4} m, {worst_deg:.3}° at {worst_pose:?}"
        );
        assert!(worst_m < bound_m && worst_deg < bound_deg, "{extractor:?}");
    }
}

/// A 6 m × 4 m room of four walls, inner faces on x = 0, x = 6, y = 0, y = 4, and `boxes`.
fn walled_room(boxes: &[[f64; 4]]) -> World {
    let rect = |[x0, y0, x1, y1]: [f64; 4]| {
        Solid::polygon(
            String::new(),
            SolidKind::Box,
            vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
        )
    };
    let mut solids: Vec<Solid> = [
        [-0.1, -0.1, 6.1, 0.0],
        [-0.1, 4.0, 6.1, 4.1],
        [-0.1, 0.0, 0.0, 4.0],
        [6.0, 0.0, 6.1, 4.0],
    ]
    .into_iter()
    .map(rect)
    .collect();
    solids.extend(boxes.iter().copied().map(rect));
    World::new("test".into(), solids, Vec::new())
}

#[test]
fn a_corner_behind_a_box_is_not_visible() {
    // From (3, 1.5) facing (6, 4): the box hides (6, 4); (0, 0) is behind the laser, (0, 4)
    // outside its 180°.
    let world = walled_room(&[[4.5, 2.7, 5.1, 3.3]]);
    let corners = world_corners(&world);
    let concave = corners.iter().filter(|c| c.kind == CornerKind::Concave);
    assert_eq!(concave.count(), 4, "{corners:?}");
    assert_eq!(
        corners.len(),
        12,
        "the room's inner and outer corners, the box's"
    );
    let room_corner = corners
        .iter()
        .find(|c| dist(c.point_m, [6.0, 0.0]) < 1e-9)
        .unwrap();
    assert!(wrap_angle(room_corner.alpha_rad - 0.75 * PI).abs() < 1e-9);
    let box_corner = corners
        .iter()
        .find(|c| dist(c.point_m, [4.5, 2.7]) < 1e-9)
        .unwrap();
    assert_eq!(box_corner.kind, CornerKind::Convex);
    assert!(wrap_angle(box_corner.alpha_rad + 0.75 * PI).abs() < 1e-9);

    let pose = Pose2::new(3.0, 1.5, 2.5_f64.atan2(3.0));
    let scan = lms200(&Vec::new(), pose);
    let seen = world.visible(&corners, &pose, &scan, 0.0, &FeatureParams::default());
    let seen_points: Vec<[f64; 2]> = seen.corners.iter().map(|&i| corners[i].point_m).collect();
    let visible = |p: [f64; 2]| seen_points.iter().any(|q| dist(*q, p) < 1e-9);
    assert!(visible([6.0, 0.0]), "{seen_points:?}");
    assert!(!visible([6.0, 4.0]), "behind the box");
    assert!(!visible([0.0, 0.0]) && !visible([0.0, 4.0]), "out of view");
    // The box's near corner is seen; its far corner is not.
    assert!(
        visible([4.5, 2.7]) && !visible([5.1, 3.3]),
        "{seen_points:?}"
    );
    // Both walls at (6, 4) are seen, but not near it.
    let near_hidden =
        |w: &&VisibleWall| dist(w.start_m, [6.0, 4.0]).min(dist(w.end_m, [6.0, 4.0])) < 0.5;
    assert!(
        seen.walls.iter().filter(near_hidden).count() == 0,
        "{:?}",
        seen.walls
    );
    assert!(seen
        .walls
        .iter()
        .any(|w| w.is_line && (w.start_m[1] - 4.0).abs() < 1e-9));

    // With the box gone, (6, 4) is in plain view.
    let open = walled_room(&[]);
    let open_corners = world_corners(&open);
    let seen = open.visible(&open_corners, &pose, &scan, 0.0, &FeatureParams::default());
    assert!(seen
        .corners
        .iter()
        .any(|&i| dist(open_corners[i].point_m, [6.0, 4.0]) < 1e-9));
}

fn corner_at(x_m: f64, y_m: f64, alpha_deg: f64, kind: CornerKind) -> Corner {
    Corner {
        x_m,
        y_m,
        alpha_rad: alpha_deg.to_radians(),
        kind,
        lines: [0, 1],
        spread_m: 0.0,
    }
}

#[test]
fn landmarks_fuse_by_position_orientation_and_kind() {
    let mut store = LandmarkStore::new(LandmarkParams::default());
    // Four sightings of one concave corner, scattered ±1 cm and ±1°.
    let sightings = [
        (2.01, 3.0, 134.0),
        (1.99, 3.0, 136.0),
        (2.0, 3.01, 135.0),
        (2.0, 2.99, 135.0),
    ];
    for (k, &(x, y, a)) in sightings.iter().enumerate() {
        assert_eq!(
            store.observe(&corner_at(x, y, a, CornerKind::Concave)),
            Some(0)
        );
        let confirmed = store.confirmed().count();
        assert_eq!(confirmed, usize::from(k + 1 >= 3), "confirmed after 3");
    }
    // The same place but convex, a turned α, and 0.4 m away: three new landmarks.
    assert_eq!(
        store.observe(&corner_at(2.0, 3.0, -45.0, CornerKind::Convex)),
        Some(1)
    );
    assert_eq!(
        store.observe(&corner_at(2.0, 3.0, 170.0, CornerKind::Concave)),
        Some(2)
    );
    assert_eq!(
        store.observe(&corner_at(2.4, 3.0, 135.0, CornerKind::Concave)),
        Some(3)
    );
    assert_eq!(
        store.observe(&corner_at(f64::NAN, 3.0, 135.0, CornerKind::Concave)),
        None
    );
    let l = store.all()[0];
    assert_eq!((l.observations, l.kind), (4, CornerKind::Concave));
    assert!(dist(l.point_m(), [2.0, 3.0]) < 1e-12);
    assert!((l.alpha_rad.to_degrees() - 135.0).abs() < 1e-9);
    // Sample covariance of the four positions: 0.0001·2/3 on each axis, none across.
    let var = 2e-4 / 3.0;
    assert!(
        (l.covariance_m2[0][0] - var).abs() < 1e-12 && (l.covariance_m2[1][1] - var).abs() < 1e-12
    );
    assert!(l.covariance_m2[0][1].abs() < 1e-12);
    assert_eq!(store.confirmed().count(), 1);

    // α near ±180° fuses across the seam.
    let mut seam = LandmarkStore::new(LandmarkParams::default());
    seam.observe(&corner_at(0.0, 0.0, 179.0, CornerKind::Convex));
    seam.observe(&corner_at(0.0, 0.0, -179.0, CornerKind::Convex));
    assert_eq!(seam.all().len(), 1);
    assert!((seam.all()[0].alpha_rad.abs() - PI).abs() < 1e-9);

    let settings: LandmarkSettings = ron::from_str("(confirm_observations: 0)").unwrap();
    assert!(LandmarkParams::try_from(settings).is_err());
    assert_eq!(
        LandmarkParams::try_from(LandmarkSettings::default()),
        Ok(LandmarkParams::default())
    );
}

#[test]
fn landmarks_weigh_each_sighting_by_its_spread() {
    // One vertex at (2, 3): a sighting with a tight gap 1 cm off, one from afar (spread 10 cm)
    // 8 cm off the other way. Weights 1/(0.01² + s²): 1/2e-4 and 1/1.01e-2, so the mean
    // lands 1/51.5 of the way toward the far sighting.
    let params = LandmarkParams::default();
    let sighting = |x: f64, spread_m: f64| Corner {
        spread_m,
        ..corner_at(x, 3.0, 135.0, CornerKind::Concave)
    };
    let mut store = LandmarkStore::new(params);
    store.observe(&sighting(2.01, 0.01));
    store.observe(&sighting(1.93, 0.1));
    let (w_near, w_far) = (1.0 / 2e-4, 1.0 / 1.01e-2);
    let expected = (2.01 * w_near + 1.93 * w_far) / (w_near + w_far);
    let l = store.all()[0];
    assert_eq!(l.observations, 2);
    assert!((l.x_m - expected).abs() < 1e-12, "{} vs {expected}", l.x_m);
    assert!((l.x_m - 2.0).abs() < 0.01, "the tight sighting dominates");
    // Weighted sample covariance: n / (n − 1) · Σ w (x − mean)² / Σ w, on x only.
    let scatter = w_near * (2.01 - expected).powi(2) + w_far * (1.93 - expected).powi(2);
    let var = 2.0 * scatter / (w_near + w_far);
    assert!(
        (l.covariance_m2[0][0] - var).abs() < 1e-12,
        "{:?}",
        l.covariance_m2
    );
    assert!(l.covariance_m2[1][1].abs() < 1e-15 && l.covariance_m2[0][1].abs() < 1e-15);
    // Order does not matter, and equal spreads give the plain mean.
    let mut reversed = LandmarkStore::new(params);
    reversed.observe(&sighting(1.93, 0.1));
    reversed.observe(&sighting(2.01, 0.01));
    assert!((reversed.all()[0].x_m - expected).abs() < 1e-12);
    let mut equal = LandmarkStore::new(params);
    equal.observe(&sighting(2.01, 0.05));
    equal.observe(&sighting(1.93, 0.05));
    assert!((equal.all()[0].x_m - 1.97).abs() < 1e-12);

    for bad in ["0", "1e-200", "-0.01"] {
        let text = format!("(position_noise_m: {bad})");
        let settings: LandmarkSettings = ron::from_str(&text).unwrap();
        assert!(LandmarkParams::try_from(settings).is_err(), "{bad}");
    }
    // A sighting with no finite spread is ignored, like one with no finite place.
    let mut ignored = LandmarkStore::new(params);
    assert_eq!(ignored.observe(&sighting(2.0, f64::NAN)), None);
    assert!(ignored.all().is_empty());
}

fn node(id: u32, x: f64, y: f64) -> HybridNode {
    HybridNode {
        id,
        kind: HybridKind::Topology(NodeKind::End),
        position_m: [x, y],
        clearance_m: Some(0.5),
    }
}

fn edge(id: u32, from: u32, to: u32, polyline_m: Vec<[f64; 2]>) -> HybridEdge {
    let length_m = polyline_m.windows(2).map(|w| dist(w[0], w[1])).sum();
    HybridEdge {
        id,
        from,
        to,
        length_m,
        min_clearance_m: 0.4,
        mean_clearance_m: 0.6,
        polyline_m,
    }
}

fn hybrid_of(nodes: Vec<HybridNode>, edges: Vec<HybridEdge>) -> HybridMap {
    HybridMap {
        frame: RasterFrame {
            width: 0,
            height: 0,
            resolution_m: 0.1,
            origin_m: [0.0, 0.0],
        },
        nodes,
        edges,
    }
}

/// Confirmed landmarks at `points`, all concave.
fn landmarks_at(points: &[[f64; 2]]) -> Vec<Landmark> {
    let mut store = LandmarkStore::new(LandmarkParams {
        confirm_observations: 1,
        ..Default::default()
    });
    for p in points {
        store.observe(&corner_at(p[0], p[1], 45.0, CornerKind::Concave));
    }
    store.confirmed().copied().collect()
}

#[test]
fn feature_nodes_split_the_nearest_edge_at_the_closest_point() {
    // An L-shaped edge 0 → 1 and a short edge 1 → 2.
    let base = hybrid_of(
        vec![node(0, 0.0, 0.0), node(1, 2.0, 2.0), node(7, 3.0, 2.0)],
        vec![
            edge(0, 0, 1, vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]),
            edge(3, 1, 7, vec![[2.0, 2.0], [3.0, 2.0]]),
        ],
    );
    let landmarks = landmarks_at(&[[2.5, 1.5], [1.0, -0.4]]);
    let hybrid = attach_feature_nodes(&base, &landmarks);
    assert_eq!(hybrid.feature_node_count(), 2);
    let (file, base_file) = (
        GraphJson::from_hybrid(&hybrid),
        GraphJson::from_hybrid(&base),
    );
    let features: Vec<&NodeJson> = file.nodes.iter().filter(|n| n.corner.is_some()).collect();
    // Ids after the largest node id, in landmark order; each node on the edge, its corner apart.
    assert_eq!(
        (features[0].id, features[0].x, features[0].y),
        (8, 2.0, 1.5)
    );
    assert_eq!(
        (features[1].id, features[1].x, features[1].y),
        (9, 1.0, 0.0)
    );
    let corner = features[0].corner.unwrap();
    assert_eq!(
        (
            corner.x,
            corner.y,
            corner.alpha,
            corner.kind,
            corner.observations
        ),
        (2.5, 1.5, 45.0, CornerKind::Concave, 1)
    );
    // Edge 0 is cut into three pieces along it: 0 → 9 → 8 → 1, each with its polyline part.
    let pieces: Vec<(u32, u32, u32, Vec<[f64; 2]>)> = hybrid
        .edges
        .iter()
        .map(|e| (e.id, e.from, e.to, e.polyline_m.clone()))
        .collect();
    assert_eq!(
        pieces,
        vec![
            (0, 0, 9, vec![[0.0, 0.0], [1.0, 0.0]]),
            (3, 1, 7, vec![[2.0, 2.0], [3.0, 2.0]]),
            (4, 9, 8, vec![[1.0, 0.0], [2.0, 0.0], [2.0, 1.5]]),
            (5, 8, 1, vec![[2.0, 1.5], [2.0, 2.0]]),
        ]
    );
    let lengths: f64 = [0, 2, 3].iter().map(|&k| hybrid.edges[k].length_m).sum();
    assert!((lengths - 4.0).abs() < 1e-9);
    assert_eq!(file.edges[2].min_clearance_m, Some(0.4));
    assert_eq!(file.cycle_rank(), base_file.cycle_rank());
    assert_eq!(file.component_count(), base_file.component_count());

    // The file: feature nodes carry their kind and corner; topology nodes are unchanged.
    let text = file.to_json_string();
    assert!(text.contains(r#"{"id":8,"kind":"feature","x":2.0,"y":1.5,"clearance_m":null,"corner":{"x":2.5,"y":1.5,"alpha":45.0,"kind":"concave","observations":1}}"#), "{text}");
    assert!(text.contains(r#"{"id":0,"kind":"end","x":0.0,"y":0.0,"clearance_m":0.5}"#));
    assert_eq!(
        parse_graph_json(&text, std::path::Path::new("h.json")).unwrap(),
        file
    );
    // A graph with no edge has nowhere to put a feature node.
    let bare = hybrid_of(vec![node(0, 0.0, 0.0)], Vec::new());
    assert_eq!(attach_feature_nodes(&bare, &landmarks), bare);
}

#[test]
fn feature_nodes_reattach_after_a_merge_replaces_the_edge() {
    let landmarks = landmarks_at(&[[1.0, 0.3], [3.0, -0.3], [5.0, 0.2]]);
    let before = hybrid_of(
        vec![node(0, 0.0, 0.0), node(1, 6.0, 0.0)],
        vec![edge(0, 0, 1, vec![[0.0, 0.0], [6.0, 0.0]])],
    );
    // The merge replaces the stretch: a junction at (3, 0.1) with a new branch north, the edge
    // gone and two new ones in its place.
    let after = hybrid_of(
        vec![
            node(0, 0.0, 0.0),
            node(1, 6.0, 0.0),
            node(4, 3.0, 0.1),
            node(5, 3.0, 3.0),
        ],
        vec![
            edge(2, 0, 4, vec![[0.0, 0.0], [3.0, 0.1]]),
            edge(3, 4, 1, vec![[3.0, 0.1], [6.0, 0.0]]),
            edge(4, 4, 5, vec![[3.0, 0.1], [3.0, 3.0]]),
        ],
    );
    for graph in [&before, &after] {
        let hybrid = attach_feature_nodes(graph, &landmarks);
        assert_eq!(hybrid.feature_node_count(), landmarks.len());
        for l in &landmarks {
            let holding = (hybrid.nodes.iter())
                .filter(|n| n.kind == HybridKind::Feature(*l))
                .count();
            assert_eq!(holding, 1, "{l:?}");
        }
        // Every feature node has degree 2: it sits inside an edge of this graph.
        let features = hybrid.nodes.iter();
        for n in features.filter(|n| matches!(n.kind, HybridKind::Feature(_))) {
            let degree = hybrid.edges.iter().filter(|e| e.from == n.id).count()
                + hybrid.edges.iter().filter(|e| e.to == n.id).count();
            assert_eq!(degree, 2, "{n:?}");
        }
        let rank = |map: &HybridMap| GraphJson::from_hybrid(map).cycle_rank();
        assert_eq!(rank(&hybrid), rank(graph));
    }
}

fn frame_at(scan: LaserScan, pose: Pose2, time_s: f64) -> SensorFrame {
    SensorFrame {
        time_s,
        time_decimals: 6,
        scan_odom: None,
        scan,
        odom: pose,
        truth: Some(pose),
        corrected: None,
    }
}

#[test]
fn a_feature_run_on_clean_scans_finds_what_it_sees_and_survives_degenerate_ones() {
    let world = walled_room(&[[4.5, 2.7, 5.1, 3.3]]);
    let walls: Walls = world.wall_segments().iter().map(|s| [s.a, s.b]).collect();
    let params = intersection_params();
    let mut run = FeatureRun::new(&params, &LandmarkParams::default());
    let poses: Vec<Pose2> = (0..10)
        .map(|k| Pose2::new(1.0 + 0.3 * k as f64, 1.2, 0.4 + 0.2 * k as f64))
        .collect();
    for (k, pose) in poses.iter().enumerate() {
        let frame = frame_at(lms200(&walls, *pose), *pose, k as f64);
        run.observe(&frame, pose, Some(&world));
    }
    let report = run.report();
    let per_scan = report.corners.per_scan;
    assert_eq!(per_scan.precision, Some(1.0), "{report:?}");
    assert!(per_scan.recall.unwrap() >= 0.9, "{report:?}");
    assert!(per_scan.mean_position_error_m.unwrap() < 0.005);
    assert!(report.lines.paper.true_pos.unwrap() >= 0.9, "{report:?}");
    assert!(report.lines.paper.false_pos.unwrap() <= 0.1, "{report:?}");
    let landmarks = report.corners.landmarks;
    assert_eq!(landmarks.duplicates, Some(0));
    assert_eq!(landmarks.matched, Some(landmarks.count));
    assert!(landmarks.count >= 3 && landmarks.true_visible >= Some(landmarks.count));
    assert!(report.features.scans_per_s.is_some());

    // Degenerate frames add scans but no corners, and nothing panics.
    let good = lms200(&walls, poses[0]);
    let with = |f: &dyn Fn(&mut LaserScan)| {
        let mut scan = good.clone();
        f(&mut scan);
        scan
    };
    let before = run.landmarks().to_vec();
    for scan in [
        with(&|s| s.ranges_m.clear()),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = f64::INFINITY)),
        with(&|s| s.ranges_m.truncate(1)),
        with(&|s| s.angle_step_rad = 0.0),
        with(&|s| s.angle_step_rad = f64::NAN),
        with(&|s| s.ranges_m.iter_mut().for_each(|r| *r = f64::NAN)),
    ] {
        run.observe(&frame_at(scan, poses[0], 20.0), &poses[0], Some(&world));
    }
    let nan_pose = Pose2::new(f64::NAN, 0.0, 0.0);
    run.observe(&frame_at(good, nan_pose, 21.0), &nan_pose, Some(&world));
    assert_eq!(run.landmarks(), &before[..]);
    let after = run.report().corners.per_scan;
    assert_eq!(after.precision, per_scan.precision);
}

/// The office tour with true poses and default LMS200 noise, fed to a [`FeatureRun`] the way the
/// runner feeds the mapper, with the paper's corner point (eq. 7, the default) and with the
/// lines' intersection. Prints the feature reports and checks the issue's targets:
/// `cargo test --release --test tests office_feature_figures -- --ignored --nocapture`.
#[test]
#[ignore]
fn office_feature_figures() {
    use thinmap::mapping::Mapper;
    use thinmap::scenario::Scenario;
    use thinmap::sim::{SimEvent, Simulation};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/office.ron");
    let scenario = Scenario::load(&path).unwrap();
    for corner_point in [CornerPoint::Midpoint, CornerPoint::Intersection] {
        let params = FeatureParams {
            corner_point,
            ..scenario.features
        };
        let mut sim = Simulation::new(&scenario.world, scenario.config.clone()).unwrap();
        let mut run = FeatureRun::new(&params, &LandmarkParams::default());
        let mut mapper = Mapper::new(scenario.mapping.clone());
        for event in sim.by_ref() {
            let SimEvent::Scan { frame, .. } = event else {
                continue;
            };
            let world_from_robot = frame.truth.unwrap_or(frame.odom);
            run.observe(&frame, &world_from_robot, Some(&scenario.world));
            mapper.process(&frame, world_from_robot);
        }
        let (graph, ids) = mapper.graph_with_ids();
        let hybrid = hybrid_map(&graph, &ids, &run.confirmed_landmarks());
        let report = run.report();
        let metrics = run.metrics(Some(hybrid.feature_node_count()));
        println!(
            "{corner_point:?}: {}",
            serde_json::to_string_pretty(&report).unwrap()
        );
        println!("{metrics:?}");
        let landmarks = report.corners.landmarks;
        assert!(metrics.corner_precision.unwrap() >= 0.95);
        assert!(metrics.corner_recall.unwrap() >= 0.85);
        assert_eq!(metrics.landmark_duplicates, Some(0.0));
        assert!(metrics.feature_nodes.unwrap() >= 4.0);
        assert!(landmarks.mean_orientation_error_deg.unwrap() <= 2.0);
        // The paper's midpoint lies inside the corner by half the facing gap; fusion weighted by
        // that spread keeps it to 2.5 cm on this tour (3.2 cm with equal weights).
        assert!(landmarks.mean_position_error_m.unwrap() <= 0.03);
    }
}
