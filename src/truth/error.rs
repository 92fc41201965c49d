//! Errors of the truth stage.

use thiserror::Error;

use crate::out_of_range::OutOfRange;

#[derive(Debug, Error)]
pub enum TruthError {
    /// A setting out of its bounds.
    #[error(transparent)]
    Setting(#[from] OutOfRange),
    /// A wall segment coordinate that is not finite or too large for the Voronoi input.
    #[error(
        "wall segment {segment}: coordinate {value_m} m cannot be a Voronoi input: \
         expected a finite value within ±{bound_m} m"
    )]
    Coordinate {
        segment: usize,
        value_m: f64,
        bound_m: f64,
    },
    /// The Voronoi construction failed (boostvoronoi reports crossing segments this way).
    #[error(
        "Voronoi diagram of {segments} wall segments failed (segments must meet only at \
         their end points): {source}"
    )]
    Voronoi {
        segments: usize,
        #[source]
        source: boostvoronoi::BvError,
    },
    /// Two wall segments that overlap or cross other than at a shared end point (after rounding
    /// to the Voronoi input's units), on which the diagram is undefined.
    #[error(
        "wall segments from ({}, {}) to ({}, {}) m and from ({}, {}) to ({}, {}) m touch other \
         than at a shared end point: the exact Voronoi diagram needs walls that meet only at \
         their ends",
        a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]
    )]
    Overlap { a: [f64; 4], b: [f64; 4] },
    /// A raster that does not cover the frame it is given with.
    #[error(
        "{what} raster is {width} × {height} cells: expected the frame's {expected_width} × \
         {expected_height}"
    )]
    RasterSize {
        what: &'static str,
        width: usize,
        height: usize,
        expected_width: usize,
        expected_height: usize,
    },
    /// No static solid or movable object has the name a check asks for.
    #[error("no object named {name:?} in the world (a loop-around check names one)")]
    NoObject { name: String },
    /// The named object is too thin to hold a point strictly inside it.
    #[error("object {name:?} has no point strictly inside its outline to wind around")]
    NoInterior { name: String },
}
