//! Loop closure: the pose-graph wrapper against graphs of known solution.

use proptest::prelude::*;
use thinmap::geom::{wrap_angle, Pose2};
use thinmap::localization::{Constraint, PoseGraph};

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
