use std::path::PathBuf;

use super::check::CheckError;
use crate::io::map_server::MapServerError;
use crate::out_of_range::{Located, OutOfRange};
use crate::record::mcap_out::McapOutError;
use crate::ron_file::{RonFile, RonFileError};
use crate::sim::SimError;
use crate::truth::TruthError;
use crate::world::WorldError;

/// Why a scenario could not be loaded or started. Every variant names the scenario file; the
/// cause, where there is one, is the error's `source` (print the chain, as `{:#}` does).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    // Not `#[from]`: a second `From` would leave the runner's `?` in closures ambiguous.
    #[error(transparent)]
    File(RonFileError),
    /// A setting outside its bounds; `error.field` is its path in the scenario file.
    #[error("{at}: {error}")]
    OutOfRange { at: Located, error: OutOfRange },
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
    #[error("{}: `{section}`", path.display())]
    Truth {
        path: PathBuf,
        section: &'static str,
        source: TruthError,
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

impl ScenarioError {
    /// A setting of the scenario file at `path` outside its bounds (its line found later).
    pub(crate) fn out_of_range(path: &std::path::Path, error: OutOfRange) -> ScenarioError {
        ScenarioError::OutOfRange {
            at: Located {
                path: path.to_owned(),
                line: None,
            },
            error,
        }
    }

    /// Puts the line of the field on an out-of-range error found after parsing `file`.
    pub(crate) fn located(self, file: &RonFile) -> ScenarioError {
        match self {
            ScenarioError::OutOfRange { at, error } => ScenarioError::OutOfRange {
                at: Located {
                    line: file.line_of(&error.field),
                    ..at
                },
                error,
            },
            other => other,
        }
    }
}
