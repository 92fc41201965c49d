use std::path::{Path, PathBuf};

use super::{ScenarioError, ScenarioSpec};
use crate::geom::Pose2;
use crate::sim::settings::in_range;
use crate::sim::{DriveScript, Laser, Odometry, Robot, SettingsError, SimConfig, Simulation};
use crate::world::{syntax_message, World};

/// A loaded scenario: its spec (for the sections later stages read), its world and the
/// validated simulation settings. The CLI may override the seed and duration before starting.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub path: PathBuf,
    pub spec: ScenarioSpec,
    pub world: World,
    pub config: SimConfig,
}

impl Scenario {
    /// Reads a scenario file and the world it names.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_owned(),
            source,
        })?;
        let spec: ScenarioSpec = ron::from_str(&text).map_err(|e| ScenarioError::Syntax {
            path: path.to_owned(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: syntax_message(&text, &e),
        })?;
        Scenario::from_spec(spec, path)
    }

    /// Validates a spec; `path` names the file in errors and anchors the world's path.
    pub fn from_spec(spec: ScenarioSpec, path: &Path) -> Result<Scenario, ScenarioError> {
        let setting = |source: SettingsError| ScenarioError::Setting {
            path: path.to_owned(),
            source,
        };
        let start = Pose2::new(
            in_range("start.x", spec.start.x, -1e3, 1e3).map_err(setting)?,
            in_range("start.y", spec.start.y, -1e3, 1e3).map_err(setting)?,
            in_range("start.heading_deg", spec.start.heading_deg, -360.0, 360.0)
                .map_err(setting)?
                .to_radians(),
        );
        let config = SimConfig {
            robot: Robot::try_from(&spec.robot).map_err(setting)?,
            laser: Laser::try_from(&spec.laser).map_err(setting)?,
            odometry: Odometry::try_from(&spec.odometry).map_err(setting)?,
            drive: DriveScript::try_from(&spec.drive).map_err(setting)?,
            start,
            duration_s: check_duration(spec.duration_s).map_err(setting)?,
            dt_s: in_range("physics_dt_s", spec.physics_dt_s, 1e-4, 0.1).map_err(setting)?,
            seed: spec.seed,
        };
        if spec.world.is_empty() {
            return Err(ScenarioError::NoWorld {
                path: path.to_owned(),
            });
        }
        let world_path = path.parent().unwrap_or(Path::new("")).join(&spec.world);
        if world_path.extension().and_then(|e| e.to_str()) != Some("ron") {
            return Err(ScenarioError::UnsupportedWorld {
                path: path.to_owned(),
                world: world_path,
            });
        }
        let world = World::load(&world_path).map_err(|source| ScenarioError::World {
            path: path.to_owned(),
            source,
        })?;
        Ok(Scenario {
            path: path.to_owned(),
            spec,
            world,
            config,
        })
    }

    /// Overrides the duration (seconds), with the file's bounds.
    pub fn set_duration(&mut self, duration_s: f64) -> Result<(), ScenarioError> {
        self.config.duration_s =
            check_duration(duration_s).map_err(|source| ScenarioError::Setting {
                path: self.path.clone(),
                source,
            })?;
        Ok(())
    }

    /// A simulation of this scenario from its start.
    pub fn simulation(&self) -> Result<Simulation, ScenarioError> {
        Simulation::new(&self.world, self.config.clone()).map_err(|source| ScenarioError::Start {
            path: self.path.clone(),
            source,
        })
    }
}

/// Longest run: about 11.5 days of robot time.
const MAX_DURATION_S: f64 = 1e6;

fn check_duration(duration_s: f64) -> Result<f64, SettingsError> {
    in_range("duration_s", duration_s, 0.0, MAX_DURATION_S)
}
