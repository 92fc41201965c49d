use std::path::PathBuf;

use crate::sim::{SettingsError, SimError};
use crate::world::WorldError;

/// Why a scenario could not be loaded or started. Every variant names the scenario file; the
/// cause, where there is one, is the error's `source` (print the chain, as `{:#}` does).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{}: cannot read scenario file", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{}", path.display())]
    Setting {
        path: PathBuf,
        source: SettingsError,
    },
    #[error("{}: `world` is not set, expected the path of a world file relative to the scenario", path.display())]
    NoWorld { path: PathBuf },
    #[error("{}: world `{}` is not a RON world file (.ron); map_server worlds (.yaml) are loaded by their own reader", path.display(), world.display())]
    UnsupportedWorld { path: PathBuf, world: PathBuf },
    #[error("{}: world", path.display())]
    World { path: PathBuf, source: WorldError },
    #[error("{}: `start`", path.display())]
    Start { path: PathBuf, source: SimError },
}
