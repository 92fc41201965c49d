use std::path::{Path, PathBuf};

use super::check::{Check, CheckError};
use super::{ScenarioError, ScenarioSpec};
use crate::features::{FeatureParams, LandmarkParams};
use crate::geom::{CellState, Pose2};
use crate::io::map_server::load_map_server;
use crate::localization::LocalizationParams;
use crate::mapping::MappingConfig;
use crate::out_of_range::OutOfRange;
use crate::ron_file::RonFile;
use crate::sim::settings::in_range;
use crate::sim::{DriveScript, Laser, Odometry, Robot, SettingsError, SimConfig, Simulation};
use crate::truth::{ClaimSettings, GvgSettings, TruthError};
use crate::world::World;

/// A loaded scenario: its spec (for the sections later stages read), its world and the
/// validated simulation settings. The CLI may override the seed and duration before starting.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub path: PathBuf,
    pub spec: ScenarioSpec,
    pub world: World,
    pub config: SimConfig,
    pub mapping: MappingConfig,
    pub features: FeatureParams,
    pub landmarks: LandmarkParams,
    pub localization: LocalizationParams,
    pub claims: ClaimSettings,
    pub gvg: GvgSettings,
    pub checks: Vec<Check>,
}

impl Scenario {
    /// Reads a scenario file and the world it names.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = RonFile::read(path).map_err(ScenarioError::File)?;
        let spec: ScenarioSpec = file
            .parse(&crate::ron_file::implicit_some())
            .map_err(ScenarioError::File)?;
        Scenario::from_spec(spec, path).map_err(|e| e.located(&file))
    }

    /// Validates a spec; `path` names the file in errors and anchors the world's path.
    pub fn from_spec(spec: ScenarioSpec, path: &Path) -> Result<Scenario, ScenarioError> {
        if spec.world.is_empty() {
            return Err(ScenarioError::NoWorld {
                path: path.to_owned(),
            });
        }
        let world = load_world(path, &spec.world)?;
        Scenario::with_world(spec, path, world)
    }

    /// Validates a spec that runs in `world`, built in code (the spec's `world` is not read);
    /// `path` names the scenario in errors.
    pub fn with_world(
        spec: ScenarioSpec,
        path: &Path,
        world: World,
    ) -> Result<Scenario, ScenarioError> {
        let section = |name: &'static str| {
            move |error: OutOfRange| ScenarioError::out_of_range(path, error.within(name))
        };
        let config = sim_config(&spec, path)?;
        let mapping = MappingConfig::try_from(spec.mapping.clone()).map_err(section("mapping"))?;
        let features = FeatureParams::try_from(spec.features).map_err(section("features"))?;
        let checks = checks_of(&spec, path)?;
        let landmarks = LandmarkParams::try_from(spec.landmarks).map_err(section("landmarks"))?;
        let localization =
            LocalizationParams::try_from(&spec.localization).map_err(section("localization"))?;
        let truth = |name| {
            move |source: TruthError| match source {
                TruthError::Setting(error) => section(name)(error),
                source => ScenarioError::Truth {
                    path: path.to_owned(),
                    section: name,
                    source,
                },
            }
        };
        let claims = ClaimSettings::try_from(spec.claims.clone()).map_err(truth("claims"))?;
        let gvg = GvgSettings::try_from(spec.gvg.clone()).map_err(truth("gvg"))?;
        objects_exist(&checks, &world, path)?;
        Ok(Scenario {
            path: path.to_owned(),
            spec,
            world,
            config,
            mapping,
            features,
            landmarks,
            localization,
            claims,
            gvg,
            checks,
        })
    }

    /// Overrides the duration (seconds), with the file's bounds.
    pub fn set_duration(&mut self, duration_s: f64) -> Result<(), ScenarioError> {
        self.config.duration_s =
            check_duration(duration_s).map_err(|e| ScenarioError::out_of_range(&self.path, e))?;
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

/// The simulator's settings: the start pose, robot, laser, odometry, drive and the clock.
fn sim_config(spec: &ScenarioSpec, path: &Path) -> Result<SimConfig, ScenarioError> {
    let setting = |error: SettingsError| ScenarioError::out_of_range(path, error);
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
    in_range(
        "stability_tolerance_m",
        spec.stability_tolerance_m,
        1e-3,
        100.0,
    )
    .map_err(setting)?;
    Ok(config)
}

/// The checks, validated in file order; a bad bound is a setting out of range.
fn checks_of(spec: &ScenarioSpec, path: &Path) -> Result<Vec<Check>, ScenarioError> {
    spec.checks
        .iter()
        .enumerate()
        .map(|(i, c)| Check::validate(i, c))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|source| match source {
            CheckError::BadBound(error) => ScenarioError::out_of_range(path, error),
            source => ScenarioError::Check {
                path: path.to_owned(),
                source,
            },
        })
}

/// Every object a check names is in the world.
fn objects_exist(checks: &[Check], world: &World, path: &Path) -> Result<(), ScenarioError> {
    for (index, check) in checks.iter().enumerate() {
        if let Some(name) = &check.object {
            if world.object_outline(name).is_none() {
                return Err(ScenarioError::NoObject {
                    path: path.to_owned(),
                    index,
                    name: name.clone(),
                });
            }
        }
    }
    Ok(())
}

/// A RON world file, or a map_server map (`.yaml`) whose occupied cells become the solids.
fn load_world(scenario: &Path, world: &str) -> Result<World, ScenarioError> {
    let world_path = scenario.parent().unwrap_or(Path::new("")).join(world);
    match world_path.extension().and_then(|e| e.to_str()) {
        Some("ron") => World::load(&world_path).map_err(|source| ScenarioError::World {
            path: scenario.to_owned(),
            source,
        }),
        Some("yaml" | "yml") => {
            let map = load_map_server(&world_path).map_err(|source| ScenarioError::MapWorld {
                path: scenario.to_owned(),
                source,
            })?;
            let occupied: Vec<bool> = map
                .cells
                .iter()
                .map(|&c| c == CellState::Occupied)
                .collect();
            let mut world = World::from_occupancy(&map.frame, &occupied).map_err(|source| {
                ScenarioError::World {
                    path: scenario.to_owned(),
                    source,
                }
            })?;
            world.source = world_path;
            Ok(world)
        }
        _ => Err(ScenarioError::UnsupportedWorld {
            path: scenario.to_owned(),
            world: world_path,
        }),
    }
}

/// Longest run: about 11.5 days of robot time.
const MAX_DURATION_S: f64 = 1e6;

fn check_duration(duration_s: f64) -> Result<f64, SettingsError> {
    in_range("duration_s", duration_s, 0.0, MAX_DURATION_S)
}
