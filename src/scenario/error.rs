use std::path::PathBuf;

use super::check::CheckError;
use crate::features::FeatureSettingsError;
use crate::io::map_server::MapServerError;
use crate::io::mcap_out::McapOutError;
use crate::mapping::MappingSettingsError;
use crate::ron_file::RonFileError;
use crate::sim::{SettingsError, SimError};
use crate::truth::TruthError;
use crate::world::WorldError;

/// Why a scenario could not be loaded or started. Every variant names the scenario file; the
/// cause, where there is one, is the error's `source` (print the chain, as `{:#}` does).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    // Not `#[from]`: a second `From` would leave the runner's `?` in closures ambiguous.
    #[error(transparent)]
    File(RonFileError),
    #[error("{}", path.display())]
    Setting {
        path: PathBuf,
        source: SettingsError,
    },
    #[error("{}: `world` is not set, expected the path of a world file relative to the scenario", path.display())]
    NoWorld { path: PathBuf },
    #[error("{}: world `{}` is neither a RON world file (.ron) nor a map_server map (.yaml)", path.display(), world.display())]
    UnsupportedWorld { path: PathBuf, world: PathBuf },
    #[error("{}: world", path.display())]
    World { path: PathBuf, source: WorldError },
    #[error("{}: world map", path.display())]
    MapWorld {
        path: PathBuf,
        source: MapServerError,
    },
    #[error("{}: `mapping`", path.display())]
    Mapping {
        path: PathBuf,
        source: MappingSettingsError,
    },
    #[error("{}: `features`", path.display())]
    Features {
        path: PathBuf,
        source: FeatureSettingsError,
    },
    #[error("{}: `{section}`", path.display())]
    Truth {
        path: PathBuf,
        section: &'static str,
        source: TruthError,
    },
    #[error("{}: `landmarks`", path.display())]
    Landmarks {
        path: PathBuf,
        source: FeatureSettingsError,
    },
    #[error("{}: `checks`", path.display())]
    Check { path: PathBuf, source: CheckError },
    #[error("{}: `checks`: check {index} names object {name:?}, which the world does not have", path.display())]
    NoObject {
        path: PathBuf,
        index: usize,
        name: String,
    },
    #[error("{}: recording the run", path.display())]
    Record { path: PathBuf, source: McapOutError },
    #[error("{}: `start`", path.display())]
    Start { path: PathBuf, source: SimError },
}
