//! The pose graph under the map: one node per keyframe, constraints between them from the front
//! end (consecutive keyframes) and from loop detection, solved by `factrs`.
//!
//! Crates looked at: `factrs` (factor graphs on SE(2), sparse Gauss-Newton and Levenberg-Marquardt
//! on faer, robust kernels; MIT, 0.3) and `apex-solver` (the same kind, heavier: its CLI, I/O and
//! camera models come along, and it needs Rust 1.93). `factrs` builds in about 75 s in release
//! on two cores and solved a 3,000-node SE(2) loop in 65 ms with Gauss-Newton.

use factrs::core::{BetweenResidual, GaussNewton, Graph, PriorResidual, Values, SE2};
use factrs::linalg::Vector3 as FactrsVector3;
use factrs::noise::GaussianNoise;
use factrs::optimizers::{BaseOptParams, OptError};
use factrs::robust::Cauchy;
use factrs::traits::Optimizer;
use factrs::{assign_symbols, fac};

use crate::geom::Pose2;

assign_symbols!(X: SE2);

/// A measured relative pose between two nodes: `measured` is `from⁻¹ ∘ to`, with standard
/// deviations of its x, y (in `from`'s frame) and θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constraint {
    pub from: usize,
    pub to: usize,
    pub measured: Pose2,
    pub sigma: [f64; 3],
    /// Whether a Cauchy kernel bounds its pull: a loop closure can be wrong, an odometry step
    /// is not treated as such.
    pub robust: bool,
}

/// How a solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solve {
    /// The weighted squared error before and after.
    pub error_before: f64,
    pub error_after: f64,
    /// Whether it stopped by its tolerances rather than its iteration cap.
    pub converged: bool,
}

/// Why a solve failed; the poses are left as they were.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum PoseGraphError {
    #[error("the pose graph's linear system is singular")]
    InvalidSystem,
    #[error("the pose graph's solver could not take a step")]
    FailedToStep,
}

/// Nodes (world poses) and the constraints between them; the first node is held fixed.
#[derive(Clone, Debug, Default)]
pub struct PoseGraph {
    poses: Vec<Pose2>,
    constraints: Vec<Constraint>,
}

/// The Cauchy kernel's scale, in standard deviations of the whitened residual.
const CAUCHY_SCALE: f64 = 1.0;

impl PoseGraph {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a node at `pose` and returns its index.
    pub fn add_node(&mut self, pose: Pose2) -> usize {
        self.poses.push(pose);
        self.poses.len() - 1
    }

    pub fn add_constraint(&mut self, constraint: Constraint) {
        debug_assert!(constraint.from < self.poses.len() && constraint.to < self.poses.len());
        self.constraints.push(constraint);
    }

    pub fn poses(&self) -> &[Pose2] {
        &self.poses
    }

    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// The weighted squared error of the constraints at the current poses (no kernel).
    pub fn error(&self) -> f64 {
        (self.constraints.iter())
            .map(|c| {
                let predicted = self.poses[c.from].inverse().compose(&self.poses[c.to]);
                let residual = predicted.inverse().compose(&c.measured);
                let r = [
                    residual.x,
                    residual.y,
                    crate::geom::wrap_angle(residual.theta),
                ];
                (0..3).map(|i| (r[i] / c.sigma[i]).powi(2)).sum::<f64>()
            })
            .sum()
    }

    /// Moves the poses to the least-squares solution of the constraints (Gauss-Newton, at most
    /// `max_iterations`), the first node fixed.
    pub fn optimize(&mut self, max_iterations: usize) -> Result<Solve, PoseGraphError> {
        if self.poses.len() < 2 || self.constraints.is_empty() {
            let error = self.error();
            return Ok(Solve {
                error_before: error,
                error_after: error,
                converged: true,
            });
        }
        let error_before = self.error();
        let mut values = Values::new();
        for (i, pose) in self.poses.iter().enumerate() {
            values.insert(X(key(i)), se2(pose));
        }
        let mut graph = Graph::new();
        graph.add_factor(fac![
            PriorResidual::new(se2(&self.poses[0])),
            X(0),
            1e-9 as cov
        ]);
        for c in &self.constraints {
            // factrs orders SE(2)'s tangent rotation first.
            let sigma = FactrsVector3::new(c.sigma[2], c.sigma[0], c.sigma[1]);
            let noise = GaussianNoise::<3>::from_vec_sigma(sigma.as_view());
            let between = BetweenResidual::new(se2(&c.measured));
            let (from, to) = (X(key(c.from)), X(key(c.to)));
            if c.robust {
                graph.add_factor(fac![between, (from, to), noise, Cauchy::new(CAUCHY_SCALE)]);
            } else {
                graph.add_factor(fac![between, (from, to), noise]);
            }
        }
        let params = BaseOptParams {
            max_iterations,
            error_tol_relative: 1e-6,
            error_tol_absolute: 1e-9,
            error_tol: 0.0,
        };
        let mut solver = GaussNewton::new(params, graph);
        let (solved, converged) = match solver.optimize(values) {
            Ok(values) => (values, true),
            Err(OptError::MaxIterations(values)) => (values, false),
            Err(OptError::InvalidSystem) => return Err(PoseGraphError::InvalidSystem),
            Err(OptError::FailedToStep) => return Err(PoseGraphError::FailedToStep),
        };
        for (i, pose) in self.poses.iter_mut().enumerate() {
            let x: &SE2 = solved.get(X(key(i))).expect("every node was given a value");
            *pose = Pose2::new(x.x(), x.y(), x.theta());
        }
        Ok(Solve {
            error_before,
            error_after: self.error(),
            converged,
        })
    }
}

fn se2(pose: &Pose2) -> SE2 {
    SE2::new(pose.theta, pose.x, pose.y)
}

fn key(index: usize) -> u32 {
    u32::try_from(index).expect("fewer than 2³² keyframes")
}
