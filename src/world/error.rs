use std::path::PathBuf;

use crate::ron_file::RonFileError;

/// Why a world could not be loaded. Every variant names the file; `field` is the item's path in
/// the file, e.g. `boxes[2].size`.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    #[error(transparent)]
    File(#[from] RonFileError),
    #[error("{}: `{field}` is {value}, expected a finite number", path.display())]
    NotFinite {
        path: PathBuf,
        field: String,
        value: f64,
    },
    #[error("{}: `{field}` is {value}, expected more than {bound}", path.display())]
    TooSmall {
        path: PathBuf,
        field: String,
        value: f64,
        bound: f64,
    },
    #[error("{}: `{field}` is {value}, beyond the limit of ±{bound} m (a world is at most a few buildings)", path.display())]
    TooLarge {
        path: PathBuf,
        field: String,
        value: f64,
        bound: f64,
    },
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
