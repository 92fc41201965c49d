//! The validated world: solids, movables, and the truth derived from them.

use std::path::{Path, PathBuf};

use super::truth::{corners, merge_collinear, union_outline};
use super::{Corner, Movable, Segment, Solid};

/// No coordinate or size may exceed this (metres): a world is a few buildings, and the physics
/// runs in `f32`, whose resolution at 1 km is still 0.06 mm.
pub const MAX_COORDINATE_M: f64 = 1000.0;

/// A world: static solids and movable objects, in world metres.
#[derive(Clone, Debug)]
pub struct World {
    /// Where the world came from (a file, or a description such as "occupancy raster").
    pub source: PathBuf,
    pub solids: Vec<Solid>,
    pub movables: Vec<Movable>,
    wall_segments: Vec<Segment>,
    /// For each wall segment, the index of the solid it belongs to.
    wall_owners: Vec<usize>,
    corners: Vec<Corner>,
}

impl World {
    /// Builds a world and derives its truth (the outline of the static solids' union).
    pub fn new(source: PathBuf, solids: Vec<Solid>, movables: Vec<Movable>) -> World {
        let (wall_owners, wall_segments): (Vec<usize>, Vec<Segment>) =
            merge_collinear(union_outline(&solids)).into_iter().unzip();
        let corners = corners(&wall_segments);
        World {
            source,
            solids,
            movables,
            wall_segments,
            wall_owners,
            corners,
        }
    }

    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The outline of the static solids' union, solid on the left of each segment: the walls
    /// a laser can see. Movable objects are not included (see [`Movable::solid_at`]).
    pub fn wall_segments(&self) -> &[Segment] {
        &self.wall_segments
    }

    /// The index into [`World::solids`] of each wall segment's solid.
    pub fn wall_segment_owners(&self) -> &[usize] {
        &self.wall_owners
    }

    /// The corners of that outline, sorted by x then y.
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// The outline of a named static solid or movable object (at time 0), if one has that name.
    /// Several solids may share a name: their outlines are concatenated.
    pub fn object_outline(&self, name: &str) -> Option<Vec<Segment>> {
        let mut out: Vec<Segment> = self
            .solids
            .iter()
            .filter(|s| s.name == name)
            .flat_map(|s| s.boundary.iter().copied())
            .collect();
        out.extend(
            self.movables
                .iter()
                .filter(|m| m.name == name)
                .flat_map(|m| m.rest.boundary.iter().copied()),
        );
        (!out.is_empty()).then_some(out)
    }

    /// Whether `point` is inside a static solid or a movable object as it stands at time 0.
    pub fn is_inside_solid(&self, point: [f64; 2]) -> bool {
        self.is_inside_solid_at(point, 0.0)
    }

    /// Whether `point` is inside a static solid or a movable object at `time_s`.
    pub fn is_inside_solid_at(&self, point: [f64; 2], time_s: f64) -> bool {
        self.solids.iter().any(|s| s.contains(point))
            || self
                .movables
                .iter()
                .any(|m| m.solid_at(time_s).contains(point))
    }

    /// Bounds of all static solids: min x, min y, max x, max y (all zero for an empty world).
    pub fn bounds(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for s in self
            .solids
            .iter()
            .chain(self.movables.iter().map(|m| &m.rest))
        {
            b = [
                b[0].min(s.aabb[0]),
                b[1].min(s.aabb[1]),
                b[2].max(s.aabb[2]),
                b[3].max(s.aabb[3]),
            ];
        }
        if b[0].is_finite() {
            b
        } else {
            [0.0; 4]
        }
    }
}
