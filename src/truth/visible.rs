//! The truth one scan sees of a world: the pieces of true wall its beams reach, and the
//! right-angle corners of the world whose two walls it reaches near the vertex.

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};

use crate::features::{
    CornerKind, FeatureParams, FeatureTruth, TrueCorner, VisibleTruth, VisibleWall, CORNER_REACH_M,
    RIGHT_ANGLE_TOLERANCE_RAD,
};
use crate::frame::LaserScan;
use crate::geom::{point_distance as distance, point_segment_distance, Pose2};
use crate::world::{Segment, World};

/// Endpoints closer than this are the same vertex when chaining wall segments (metres).
const SNAP_M: f64 = 1e-6;

/// The right-angle corners of `world`'s static outline, in wall-segment order.
pub fn true_corners(world: &World) -> Vec<TrueCorner> {
    let walls = world.wall_segments();
    let key = |p: [f64; 2]| {
        (
            (p[0] / SNAP_M).round() as i64,
            (p[1] / SNAP_M).round() as i64,
        )
    };
    let mut starts: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (i, s) in walls.iter().enumerate() {
        starts.entry(key(s.a)).or_default().push(i);
    }
    let mut out = Vec::new();
    for (i, s) in walls.iter().enumerate() {
        let Some([j]) = starts.get(&key(s.b)).map(Vec::as_slice) else {
            continue;
        };
        let Some(next) = walls.get(*j) else { continue };
        let (Some(d0), Some(d1)) = (unit(sub(s.b, s.a)), unit(sub(next.b, next.a))) else {
            continue;
        };
        // The solid is on the left of every segment, so free space is on the right: a right turn
        // closes free space to 90° (concave), a left turn opens it to 270° (convex).
        let free_angle_rad = PI + cross(d0, d1).atan2(dot(d0, d1));
        let kind = if (free_angle_rad - FRAC_PI_2).abs() <= RIGHT_ANGLE_TOLERANCE_RAD {
            CornerKind::Concave
        } else if (free_angle_rad - 3.0 * FRAC_PI_2).abs() <= RIGHT_ANGLE_TOLERANCE_RAD {
            CornerKind::Convex
        } else {
            continue;
        };
        let arms = [d1[0] - d0[0], d1[1] - d0[1]];
        let bisector = match kind {
            CornerKind::Concave => arms,
            CornerKind::Convex => [-arms[0], -arms[1]],
        };
        out.push(TrueCorner {
            point_m: s.b,
            alpha_rad: bisector[1].atan2(bisector[0]),
            kind,
            arms: [i, *j],
        });
    }
    out
}

impl FeatureTruth for World {
    fn corners(&self) -> Vec<TrueCorner> {
        true_corners(self)
    }

    /// Casts the scan's beams from `world_from_laser` at the world as it stands at `time_s` (movable
    /// objects occlude and count as walls) and returns the walls they hit and the corners of `corners`
    /// both of whose walls are hit within [`CORNER_REACH_M`] of the vertex.
    ///
    /// Ray-casting with the scan's own beams ties the truth to what this scan could resolve: a wall
    /// stretch between two beams, or beyond the maximum range, is not seen.
    fn visible(
        &self,
        corners: &[TrueCorner],
        world_from_laser: &Pose2,
        scan: &LaserScan,
        time_s: f64,
        params: &FeatureParams,
    ) -> VisibleTruth {
        let statics = self.wall_segments();
        let hits = beam_hits(statics, self, world_from_laser, scan, time_s);
        let walls = walls_of_runs(&hits, statics.len(), params);
        let reaches = |wall: usize, vertex: [f64; 2]| {
            walls.iter().any(|w| {
                w.is_line
                    && w.wall == Some(wall)
                    && distance(w.start_m, vertex).min(distance(w.end_m, vertex)) <= CORNER_REACH_M
            })
        };
        let seen = corners
            .iter()
            .enumerate()
            .filter(|(_, c)| reaches(c.arms[0], c.point_m) && reaches(c.arms[1], c.point_m))
            .map(|(i, _)| i)
            .collect();
        VisibleTruth {
            walls,
            corners: seen,
        }
    }
}

/// Every beam's nearest hit within range: which wall (static index, or the number of statics
/// plus the movable's index) and where. Walls beyond the maximum range by their nearest point
/// are skipped.
fn beam_hits(
    statics: &[Segment],
    world: &World,
    world_from_laser: &Pose2,
    scan: &LaserScan,
    time_s: f64,
) -> Vec<Option<(usize, [f64; 2])>> {
    let origin = world_from_laser.translation();
    let movable: Vec<Segment> = world
        .movables
        .iter()
        .flat_map(|m| m.solid_at(time_s).boundary)
        .collect();
    let reach = |s: &Segment| point_segment_distance(origin, s.a, s.b) < scan.max_range_m;
    let candidates: Vec<(usize, Segment)> = statics
        .iter()
        .chain(&movable)
        .copied()
        .enumerate()
        .filter(|(_, s)| reach(s))
        .collect();
    let mut hits = Vec::with_capacity(scan.ranges_m.len());
    for beam in 0..scan.ranges_m.len() {
        let (sin, cos) = (world_from_laser.theta + scan.beam_angle_rad(beam)).sin_cos();
        let direction = [cos, sin];
        let nearest = candidates
            .iter()
            .filter_map(|(k, s)| ray_hit(origin, direction, s).map(|t| (t, *k)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        hits.push(
            nearest
                .filter(|(t, _)| *t < scan.max_range_m)
                .map(|(t, k)| {
                    (
                        k,
                        [origin[0] + t * direction[0], origin[1] + t * direction[1]],
                    )
                }),
        );
    }
    hits
}

/// The walls a scan sees: each run of consecutive beams hitting the same wall, from its first
/// hit to its last; a line if it has the points and the length the extractor needs of one.
fn walls_of_runs(
    hits: &[Option<(usize, [f64; 2])>],
    statics: usize,
    params: &FeatureParams,
) -> Vec<VisibleWall> {
    let mut walls = Vec::new();
    let mut beam = 0;
    while beam < hits.len() {
        let Some((k, start_m)) = hits[beam] else {
            beam += 1;
            continue;
        };
        let mut last = beam;
        while matches!(hits.get(last + 1), Some(Some((next, _))) if *next == k) {
            last += 1;
        }
        let end_m = hits[last].map_or(start_m, |(_, p)| p);
        let beams = last - beam + 1;
        walls.push(VisibleWall {
            start_m,
            end_m,
            beams,
            is_line: beams >= params.min_line_points
                && distance(start_m, end_m) >= params.min_line_length_m,
            wall: (k < statics).then_some(k),
        });
        beam = last + 1;
    }
    walls
}

/// Distance along the ray `origin + t · direction` (t > 0) to the segment, if it hits it.
fn ray_hit(origin: [f64; 2], direction: [f64; 2], s: &Segment) -> Option<f64> {
    let e = sub(s.b, s.a);
    let denom = cross(direction, e);
    if denom.abs() < 1e-12 {
        return None;
    }
    let to_a = sub(s.a, origin);
    let (t, u) = (cross(to_a, e) / denom, cross(to_a, direction) / denom);
    (t > 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn unit(v: [f64; 2]) -> Option<[f64; 2]> {
    let len = v[0].hypot(v[1]);
    (len > 0.0).then(|| [v[0] / len, v[1] / len])
}
