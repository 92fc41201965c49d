use serde::{Deserialize, Serialize};

use super::check::CheckSpec;
use crate::features::{FeatureSettings, LandmarkSettings};
use crate::grid::EvictedCells;
use crate::localization::LocalizationSettings;
use crate::mapping::MappingSettings;
use crate::sim::{DriveSpec, LaserSpec, OdometrySpec, RobotSpec};
use crate::truth::{ClaimSpec, GvgSpec};

/// A scenario file (`scenarios/*.ron`). Every field has a default; add sections as fields.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioSpec {
    /// The world file, relative to the scenario file (default: none, which is an error).
    pub world: String,
    /// The robot's true pose at time 0 (default: the origin, heading +x).
    pub start: StartSpec,
    /// How the robot drives (default: it stands still).
    pub drive: DriveSpec,
    /// The robot (default: a Pioneer 2 DX).
    pub robot: RobotSpec,
    /// The laser (default: an LMS200, 361 beams at 5 Hz, 8.192 m).
    pub laser: LaserSpec,
    /// Odometry (default: 10 Hz with mild noise).
    pub odometry: OdometrySpec,
    /// Robot time to simulate, seconds (default: 60).
    pub duration_s: f64,
    /// Seed of every random stream (default: 1).
    pub seed: u64,
    /// Physics time step, seconds (default: 0.01).
    pub physics_dt_s: f64,
    /// Which pose the mapper places scans by (default: truth).
    pub pose_source: PoseSourceSpec,
    /// How `pose_source: slam` estimates the poses: its correctors and their settings
    /// (default: scan matching and corners; see `LocalizationSettings`).
    pub localization: LocalizationSettings,
    /// The mapping pipeline: grid, local thinning and merge (default: the paper's 10 cm cells in
    /// 10 m windows; see `MappingSettings`).
    pub mapping: MappingSettings,
    /// Line and corner extraction thresholds (default: see `FeatureSettings`).
    pub features: FeatureSettings,
    /// Landmark association and confirmation (default: see `LandmarkSettings`).
    pub landmarks: LandmarkSettings,
    /// The tolerances of the claim metrics, δ and τ (default: see `ClaimSpec`).
    pub claims: ClaimSpec,
    /// How the GVG baseline of the true walls is drawn (default: see `GvgSpec`).
    pub gvg: GvgSpec,
    /// Scans between the snapshots of the global graph that stability (flicker) is measured on;
    /// 0 takes none (default: 10).
    pub snapshot_every_scans: usize,
    /// Nodes of consecutive snapshots within this distance are the same node (m) (default: 0.3).
    pub stability_tolerance_m: f64,
    /// What the run must show: each a metric, a graph and a bound (default: none).
    pub checks: Vec<CheckSpec>,
    /// Other ways for evicted windows to keep their cells, each mapped beside the run's own
    /// from the same frames and compared with the same batch thinning, in report.json's
    /// `evicted_cells_beside`: a stage's effect beside the paper's way (default: none).
    pub evicted_cells_beside: Vec<EvictedCells>,
    /// The scenario mapped a second time with its world, start and drive moved by this many
    /// metres (as `--shift` does), and the two graphs compared in report.json's
    /// `stability.shift`: a shift by a fraction of a cell rasterizes the same walls another way,
    /// and a stable graph moves with them (default: none).
    pub shift_beside: Option<[f64; 2]>,
}

/// The pose a run maps with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseSourceSpec {
    /// The simulator's true pose: mapping without localization error.
    #[default]
    Truth,
    /// Odometry, which drifts: what a robot without localization would do.
    Odometry,
    /// Estimated online from odometry and the scans (`thinmap::localization`).
    Slam,
}

impl PoseSourceSpec {
    /// The name the scenario file and report.json give it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Truth => "truth",
            Self::Odometry => "odometry",
            Self::Slam => "slam",
        }
    }
}

impl Default for ScenarioSpec {
    fn default() -> Self {
        Self {
            world: String::new(),
            start: StartSpec::default(),
            drive: DriveSpec::default(),
            robot: RobotSpec::default(),
            laser: LaserSpec::default(),
            odometry: OdometrySpec::default(),
            duration_s: 60.0,
            seed: 1,
            physics_dt_s: 0.01,
            pose_source: PoseSourceSpec::default(),
            localization: LocalizationSettings::default(),
            mapping: MappingSettings::default(),
            features: FeatureSettings::default(),
            landmarks: LandmarkSettings::default(),
            claims: ClaimSpec::default(),
            gvg: GvgSpec::default(),
            snapshot_every_scans: 10,
            stability_tolerance_m: 0.3,
            checks: Vec::new(),
            evicted_cells_beside: Vec::new(),
            shift_beside: None,
        }
    }
}

/// A start pose in file units.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartSpec {
    /// Metres (default: 0).
    pub x: f64,
    /// Metres (default: 0).
    pub y: f64,
    /// Degrees counter-clockwise from +x (default: 0).
    pub heading_deg: f64,
}
