//! The truth one scan sees, as the scores read it: the pieces of true wall its beams reach, and
//! the right-angle corners whose two walls it reaches near the vertex. What computes it is
//! [`FeatureTruth`], which the truth module implements for a world: extraction and scoring never
//! know where the truth comes from.

use std::f64::consts::PI;

use super::{CornerKind, FeatureParams};
use crate::frame::LaserScan;
use crate::geom::Pose2;

/// A true corner is a right angle when its free angle is 90° (concave) or 270° (convex) within
/// this (5°).
pub const RIGHT_ANGLE_TOLERANCE_RAD: f64 = 5.0 * PI / 180.0;
/// A corner counts as seen when the returns on both its walls reach this close to the vertex
/// (metres): the corner match gate, since a corner whose nearest returns are farther cannot be
/// placed within it by the paper's midpoint rule (eq. 7).
pub const CORNER_REACH_M: f64 = 0.10;

/// A right-angle corner of the world's static outline, with its free-space bisector (the
/// convention of [`super::Corner`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrueCorner {
    pub point_m: [f64; 2],
    pub alpha_rad: f64,
    pub kind: CornerKind,
    /// The wall segments (indices into the world's wall segments) ending and starting at it.
    pub arms: [usize; 2],
}

/// A stretch of one true wall hit by consecutive beams, in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisibleWall {
    /// The first and last beam's hit, in scan order.
    pub start_m: [f64; 2],
    pub end_m: [f64; 2],
    pub beams: usize,
    /// Whether it is long enough and hit by enough beams for a line (`min_line_points`,
    /// `min_line_length_m`): only these count as true lines a scan sees.
    pub is_line: bool,
    /// The wall segment it lies on: an index into the world's wall segments, or `None` for a
    /// movable object's face.
    pub wall: Option<usize>,
}

/// What one scan sees of the truth.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VisibleTruth {
    pub walls: Vec<VisibleWall>,
    /// Indices into the `corners` passed to [`FeatureTruth::visible`].
    pub corners: Vec<usize>,
}

/// The truth features are scored against.
pub trait FeatureTruth {
    /// The right-angle corners of the static outline, in wall-segment order.
    fn corners(&self) -> Vec<TrueCorner>;

    /// What the scan taken at `world_from_laser` at `time_s` sees: the walls its beams hit and
    /// the corners of `corners` both of whose walls are hit within [`CORNER_REACH_M`] of the
    /// vertex.
    fn visible(
        &self,
        corners: &[TrueCorner],
        world_from_laser: &Pose2,
        scan: &LaserScan,
        time_s: f64,
        params: &FeatureParams,
    ) -> VisibleTruth;
}
