//! The sweep file (`sweeps/*.ron`) as written: worlds, parameters, seeds and a duration.

use serde::Deserialize;

use crate::gen::GenSpec;

/// A sweep file. `worlds` is required; every other field has a default.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The worlds each parameter set runs in (required, not empty).
    pub worlds: Vec<WorldEntry>,
    /// The parameter sets (default: one set that changes nothing).
    #[serde(default)]
    pub parameters: ParametersSpec,
    /// Seeds each (world, parameter set) runs with; unset runs each scenario's own seed
    /// (default: unset).
    #[serde(default)]
    pub seeds: Option<Vec<u64>>,
    /// Robot time of every run, seconds; unset keeps each scenario's own (default: unset).
    #[serde(default)]
    pub duration_s: Option<f64>,
}

/// Where a world and the scenario driving it come from.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WorldEntry {
    /// A scenario file, relative to the sweep file; it names its world.
    Scenario(String),
    /// An office floor generated from `seed` (the floor's, not the run's) and `floor` (default:
    /// gen's defaults), driven by its touring scenario; `name` tells apart two floors of one seed
    /// (default: `gen:<seed>`).
    Generated {
        seed: u64,
        #[serde(default)]
        floor: GenSpec,
        #[serde(default)]
        name: Option<String>,
    },
}

impl WorldEntry {
    /// The world's name in run keys and rows: `name` if given, else the scenario path or
    /// `gen:<seed>`.
    pub fn label(&self) -> String {
        match self {
            WorldEntry::Scenario(path) => path.clone(),
            WorldEntry::Generated {
                name: Some(name), ..
            } => name.clone(),
            WorldEntry::Generated { seed, .. } => format!("gen:{seed}"),
        }
    }
}

/// Parameter sets: every combination of some values (`Grid`), or sets spelled out (`List`).
/// A parameter is a dotted path into the scenario spec (`claims.indent_tolerance_m`,
/// `laser.noise.sigma_m`; list items by index: `drive.waypoints.0.speed_m_s`); values are
/// numbers, booleans, strings (enum names, e.g. `"odometry"`), lists or maps.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ParametersSpec {
    Grid(Vec<ParameterSpec>),
    List(Vec<std::collections::BTreeMap<String, serde_json::Value>>),
}

impl Default for ParametersSpec {
    fn default() -> Self {
        ParametersSpec::Grid(Vec::new())
    }
}

/// One axis of a grid.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    pub path: String,
    pub values: Vec<serde_json::Value>,
}
