//! Scenario files: which world, where the robot starts, how it drives, its sensors; later
//! sections (mapping settings, checks) join [`ScenarioSpec`] as further defaulted fields.

pub mod check;
mod error;
mod graphs;
mod report;
mod runner;
mod score;
mod setup;
mod shift;
mod spec;

pub use check::{Check, CheckOutcome, GraphKind};
pub use error::ScenarioError;
pub use graphs::{Claims, RunGraphs};
pub use report::{peak_rss_mib, Report, RunFacts, ShiftStability, StabilityReport, Timing};
pub use runner::{mapping_metric, run_scenario, RunOptions, RunOutput};
pub use score::{score_graph, ScoreReport, ScoredMap};
pub use setup::Scenario;
pub use spec::{PoseSourceSpec, ScenarioSpec, StartSpec};
