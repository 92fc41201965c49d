//! Scenario files: which world, where the robot starts, how it drives, its sensors; later
//! sections (mapping settings, checks) join [`ScenarioSpec`] as further defaulted fields.

mod error;
mod setup;
mod spec;

pub use error::ScenarioError;
pub use setup::Scenario;
pub use spec::{ScenarioSpec, StartSpec};
