//! A solid: one static obstacle as convex collider parts plus its directed boundary.

use super::polygon::{cross, is_convex_ccw, ring_contains, signed_area2, sub};

/// A directed segment in world metres; for boundaries, the solid lies on its left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub a: [f64; 2],
    pub b: [f64; 2],
}

impl Segment {
    pub fn length_m(&self) -> f64 {
        let d = sub(self.b, self.a);
        d[0].hypot(d[1])
    }

    pub fn point_at(&self, t: f64) -> [f64; 2] {
        [
            self.a[0] + t * (self.b[0] - self.a[0]),
            self.a[1] + t * (self.b[1] - self.a[1]),
        ]
    }
}

/// One piece of a solid; the union of a solid's parts is the solid. Containment tests use
/// the parts; the simulator collides by the outline of the solids' union, and circles as discs.
#[derive(Clone, Debug, PartialEq)]
pub enum Part {
    /// A convex polygon, counter-clockwise.
    Convex(Vec<[f64; 2]>),
    /// A simple polygon that is not convex, counter-clockwise (collided by its boundary).
    Concave(Vec<[f64; 2]>),
    Circle {
        center_m: [f64; 2],
        radius_m: f64,
    },
}

impl Part {
    fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Part::Convex(ring) | Part::Concave(ring) => ring_contains(ring, p),
            Part::Circle { center_m, radius_m } => {
                (p[0] - center_m[0]).hypot(p[1] - center_m[1]) < *radius_m
            }
        }
    }
}

/// What the file called the solid, for messages and drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolidKind {
    Wall,
    Box,
    Polygon,
    Circle,
    /// A rectangle of merged occupied cells from a raster map.
    Cells,
}

/// A static obstacle, or a movable one as it stands at some time.
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    pub name: String,
    pub kind: SolidKind,
    /// Collider parts; their union is the solid.
    pub parts: Vec<Part>,
    /// The outline with the solid on the left of every segment (circles as 32-gons).
    pub boundary: Vec<Segment>,
    /// Axis-aligned bounds: min x, min y, max x, max y.
    pub aabb: [f64; 4],
}

/// Sides of the regular polygon that stands in for a circle in outlines.
pub const CIRCLE_OUTLINE_SIDES: usize = 32;

impl Solid {
    /// A polygon given in either orientation; convex ones become a single convex part.
    pub fn polygon(name: String, kind: SolidKind, mut ring: Vec<[f64; 2]>) -> Solid {
        if signed_area2(&ring) < 0.0 {
            ring.reverse();
        }
        let boundary = ring_segments(&ring);
        let part = if is_convex_ccw(&ring) {
            Part::Convex(ring)
        } else {
            Part::Concave(ring)
        };
        Solid::from_parts(name, kind, vec![part], boundary)
    }

    /// A `w × h` rectangle centred on `center` and rotated by `angle_rad`.
    pub fn rectangle(
        name: String,
        kind: SolidKind,
        center: [f64; 2],
        size: [f64; 2],
        angle_rad: f64,
    ) -> Solid {
        let (s, c) = angle_rad.sin_cos();
        let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
        let ring = [[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]]
            .map(|[x, y]| [center[0] + c * x - s * y, center[1] + s * x + c * y])
            .to_vec();
        Solid::polygon(name, kind, ring)
    }

    pub fn circle(name: String, center_m: [f64; 2], radius_m: f64) -> Solid {
        let ring: Vec<[f64; 2]> = (0..CIRCLE_OUTLINE_SIDES)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / CIRCLE_OUTLINE_SIDES as f64;
                [
                    center_m[0] + radius_m * a.cos(),
                    center_m[1] + radius_m * a.sin(),
                ]
            })
            .collect();
        Solid::from_parts(
            name,
            SolidKind::Circle,
            vec![Part::Circle { center_m, radius_m }],
            ring_segments(&ring),
        )
    }

    pub(super) fn from_parts(
        name: String,
        kind: SolidKind,
        parts: Vec<Part>,
        boundary: Vec<Segment>,
    ) -> Solid {
        let mut aabb = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in boundary.iter().flat_map(|s| [s.a, s.b]) {
            aabb = [
                aabb[0].min(p[0]),
                aabb[1].min(p[1]),
                aabb[2].max(p[0]),
                aabb[3].max(p[1]),
            ];
        }
        Solid {
            name,
            kind,
            parts,
            boundary,
            aabb,
        }
    }

    /// Whether `p` is inside the solid (points exactly on the boundary may go either way).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[0] >= self.aabb[0]
            && p[0] <= self.aabb[2]
            && p[1] >= self.aabb[1]
            && p[1] <= self.aabb[3]
            && self.parts.iter().any(|part| part.contains(p))
    }

    /// The solid moved by `world_from_rest` (a movable object at some time).
    pub fn transformed(&self, world_from_rest: &crate::geom::Pose2) -> Solid {
        let t = |p: [f64; 2]| world_from_rest.transform_point(p);
        let parts = self
            .parts
            .iter()
            .map(|part| match part {
                Part::Convex(r) => Part::Convex(r.iter().map(|&p| t(p)).collect()),
                Part::Concave(r) => Part::Concave(r.iter().map(|&p| t(p)).collect()),
                Part::Circle { center_m, radius_m } => Part::Circle {
                    center_m: t(*center_m),
                    radius_m: *radius_m,
                },
            })
            .collect();
        let boundary = self
            .boundary
            .iter()
            .map(|s| Segment {
                a: t(s.a),
                b: t(s.b),
            })
            .collect();
        Solid::from_parts(self.name.clone(), self.kind, parts, boundary)
    }
}

pub(super) fn ring_segments(ring: &[[f64; 2]]) -> Vec<Segment> {
    (0..ring.len())
        .map(|i| Segment {
            a: ring[i],
            b: ring[(i + 1) % ring.len()],
        })
        .collect()
}

/// Largest turn at a wall joint: beyond it the mitre grows without bound.
pub const MAX_WALL_TURN_DEG: f64 = 150.0;

/// A thick polyline as one convex quad per segment, joined by mitres so the quads tile the wall
/// without overlap; the boundary is the two offset chains (and end caps when open).
/// Returns the index of the first segment whose quad is not a proper convex quad.
pub(super) fn wall(
    name: String,
    points: &[[f64; 2]],
    thickness: f64,
    closed: bool,
) -> Result<Solid, usize> {
    let n = points.len();
    let (left, right) = mitred_offsets(points, thickness / 2.0, closed)?;
    let (parts, mut boundary) = segment_quads(points, &left, &right, closed)?;
    if !closed {
        boundary.push(Segment {
            a: right[n - 1],
            b: left[n - 1],
        });
        boundary.push(Segment {
            a: left[0],
            b: right[0],
        });
    }
    Ok(Solid::from_parts(name, SolidKind::Wall, parts, boundary))
}

/// Segment `i`'s direction, from point `i` to the next (the first after the last), unit length.
fn unit_dir(points: &[[f64; 2]], i: usize) -> [f64; 2] {
    let d = sub(points[(i + 1) % points.len()], points[i]);
    let len = d[0].hypot(d[1]);
    [d[0] / len, d[1] / len]
}

/// A wall's side: a vertex beside each of its points.
type OffsetChain = Vec<[f64; 2]>;

/// The offset vertices (left, right) `half` beside each point: at a joint, the mitre of the
/// segments meeting there. Err: the segment after a joint that turns too sharply.
fn mitred_offsets(
    points: &[[f64; 2]],
    half: f64,
    closed: bool,
) -> Result<(OffsetChain, OffsetChain), usize> {
    let n = points.len();
    let seg_count = if closed { n } else { n - 1 };
    let dir = |i: usize| unit_dir(points, i);
    let max_turn = MAX_WALL_TURN_DEG.to_radians();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for (i, &p) in points.iter().enumerate() {
        let before = if i > 0 {
            Some(i - 1)
        } else if closed {
            Some(n - 1)
        } else {
            None
        };
        let after = if i < seg_count { Some(i) } else { None };
        let (normal, scale) = match (before, after) {
            (Some(b), Some(a)) => {
                let (d0, d1) = (dir(b), dir(a));
                let turn = cross(d0, d1).atan2(d0[0] * d1[0] + d0[1] * d1[1]);
                if turn.abs() >= max_turn {
                    return Err(a);
                }
                let m = [-(d0[1] + d1[1]), d0[0] + d1[0]];
                let len = m[0].hypot(m[1]);
                ([m[0] / len, m[1] / len], 1.0 / (turn / 2.0).cos())
            }
            (Some(s), None) | (None, Some(s)) => {
                let d = dir(s);
                ([-d[1], d[0]], 1.0)
            }
            (None, None) => return Err(0),
        };
        let off = half * scale;
        left.push([p[0] + normal[0] * off, p[1] + normal[1] * off]);
        right.push([p[0] - normal[0] * off, p[1] - normal[1] * off]);
    }
    Ok((left, right))
}

/// Each segment's quad between the offset chains, and the chains' sides of it as boundary.
/// Err: the first segment whose quad is not convex or whose sides run backwards.
fn segment_quads(
    points: &[[f64; 2]],
    left: &[[f64; 2]],
    right: &[[f64; 2]],
    closed: bool,
) -> Result<(Vec<Part>, Vec<Segment>), usize> {
    let n = points.len();
    let seg_count = if closed { n } else { n - 1 };
    let dir = |i: usize| unit_dir(points, i);
    let mut parts = Vec::with_capacity(seg_count);
    let mut boundary = Vec::new();
    for i in 0..seg_count {
        let j = (i + 1) % n;
        let quad = vec![right[i], right[j], left[j], left[i]];
        if !is_convex_ccw(&quad) {
            return Err(i);
        }
        // A quad whose offset sides run backwards means the segment is shorter than its mitres.
        if sub(right[j], right[i])[0] * dir(i)[0] + sub(right[j], right[i])[1] * dir(i)[1] <= 0.0
            || sub(left[j], left[i])[0] * dir(i)[0] + sub(left[j], left[i])[1] * dir(i)[1] <= 0.0
        {
            return Err(i);
        }
        parts.push(Part::Convex(quad));
        boundary.push(Segment {
            a: right[i],
            b: right[j],
        });
        boundary.push(Segment {
            a: left[j],
            b: left[i],
        });
    }
    Ok((parts, boundary))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_wall_has_mitred_quads_that_tile() {
        let w = wall(
            "w".into(),
            &[[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]],
            0.2,
            false,
        )
        .unwrap();
        assert_eq!(w.parts.len(), 2);
        assert!(w.contains([4.05, -0.05]));
        assert!(!w.contains([4.15, 0.0]));
        assert!(!w.contains([3.85, 0.15]));
        let total: f64 = w.boundary.iter().map(Segment::length_m).sum();
        // Outer side 4.1 + 3.1, inner 3.9 + 2.9, caps 0.2 + 0.2.
        assert!((total - 14.4).abs() < 1e-9, "{total}");
    }

    #[test]
    fn too_short_segment_is_refused() {
        assert!(wall(
            "w".into(),
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.1], [0.0, 0.1]],
            0.5,
            false
        )
        .is_err());
    }
}
