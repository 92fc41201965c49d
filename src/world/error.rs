use std::path::PathBuf;

use crate::out_of_range::{Located, OutOfRange};
use crate::ron_file::{RonFile, RonFileError};

/// Why a world could not be loaded. Every variant names the file; `field` is the item's path in
/// the file, e.g. `boxes[2].size`.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    #[error(transparent)]
    File(#[from] RonFileError),
    /// A number outside its range (a world is at most a few buildings: ±`MAX_COORDINATE_M`).
    // Boxed: a scenario's error holds its world's.
    #[error("{at}: {error}")]
    OutOfRange { at: Located, error: Box<OutOfRange> },
    #[error("{}: `{field}` has {found} points, expected at least {min}", path.display())]
    TooFewPoints {
        path: PathBuf,
        field: String,
        found: usize,
        min: usize,
    },
    #[error("{}: `{field}` intersects itself (edges {first} and {second} touch), expected a simple polygon", path.display())]
    SelfIntersecting {
        path: PathBuf,
        field: String,
        first: usize,
        second: usize,
    },
    #[error("{}: `{field}` segment {segment} is too short for its thickness or turns too sharply at a joint (joints must turn by less than {max_turn_deg}°)", path.display())]
    BadWallSegment {
        path: PathBuf,
        field: String,
        segment: usize,
        max_turn_deg: f64,
    },
    #[error("{}: `{field}` has zero area", path.display())]
    Degenerate { path: PathBuf, field: String },
    #[error("occupancy raster of {width} × {height} cells needs {expected} cells, got {found}")]
    OccupancySize {
        width: usize,
        height: usize,
        expected: usize,
        found: usize,
    },
}

impl WorldError {
    /// Puts the line of the field on an out-of-range error found after parsing `file`.
    pub(crate) fn located(self, file: &RonFile) -> WorldError {
        match self {
            WorldError::OutOfRange { at, error } => WorldError::OutOfRange {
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
