//! The ground truth of a set of solids: the boundary of their union (the wall segments a laser
//! can see) and its corners.
//!
//! Every boundary segment is cut where another solid's boundary touches it; a piece is kept when
//! the point just outside its middle is free. So overlapping, abutting and touching solids (a
//! T-junction of walls, merged raster cells) leave only the outline of their union.

use std::collections::BTreeMap;

use super::polygon::{cross, dot, sub};
use super::{Segment, Solid};

/// How far off a piece's middle the "is it free outside?" probe sits (metres).
const PROBE_M: f64 = 1e-6;
/// Side of the buckets of the spatial index over solids (metres).
const BUCKET_M: f64 = 2.0;
/// Points closer than this are the same point when chaining pieces (metres).
const SNAP_M: f64 = 1e-7;

/// A corner of the union of the solids: a point where its outline turns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub point_m: [f64; 2],
    /// The angle of free space at the corner: π/2 at a room's corner (concave, seen from the
    /// robot), 3π/2 at a box's corner (convex).
    pub free_angle_rad: f64,
}

/// Solids bucketed by their bounds, for neighbour queries.
struct Index {
    buckets: BTreeMap<(i64, i64), Vec<usize>>,
}

impl Index {
    fn new(solids: &[Solid]) -> Index {
        let mut buckets: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
        for (i, s) in solids.iter().enumerate() {
            for key in keys(s.aabb) {
                buckets.entry(key).or_default().push(i);
            }
        }
        Index { buckets }
    }

    fn near(&self, aabb: [f64; 4]) -> Vec<usize> {
        let mut out: Vec<usize> = keys(aabb)
            .filter_map(|k| self.buckets.get(&k))
            .flatten()
            .copied()
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}

fn keys(aabb: [f64; 4]) -> impl Iterator<Item = (i64, i64)> {
    let b = |v: f64| (v / BUCKET_M).floor() as i64;
    let (x0, y0, x1, y1) = (
        b(aabb[0] - PROBE_M),
        b(aabb[1] - PROBE_M),
        b(aabb[2] + PROBE_M),
        b(aabb[3] + PROBE_M),
    );
    (x0..=x1).flat_map(move |x| (y0..=y1).map(move |y| (x, y)))
}

/// The visible outline of the union of `solids`, as directed segments with solid on the left,
/// each with the index of the solid it belongs to.
pub fn union_outline(solids: &[Solid]) -> Vec<(usize, Segment)> {
    let index = Index::new(solids);
    let mut out = Vec::new();
    for (i, solid) in solids.iter().enumerate() {
        let others: Vec<usize> = index
            .near(solid.aabb)
            .into_iter()
            .filter(|&j| j != i)
            .collect();
        for seg in &solid.boundary {
            let mut cuts = vec![0.0, 1.0];
            for &j in &others {
                for other in &solids[j].boundary {
                    cut_params(seg, other, &mut cuts);
                }
            }
            cuts.sort_by(f64::total_cmp);
            let d = sub(seg.b, seg.a);
            let len = d[0].hypot(d[1]);
            let outward = [d[1] / len, -d[0] / len];
            let mut open: Option<f64> = None;
            for w in cuts.windows(2) {
                let (t0, t1) = (w[0], w[1]);
                if (t1 - t0) * len < SNAP_M {
                    continue;
                }
                let m = seg.point_at((t0 + t1) / 2.0);
                let probe = [m[0] + outward[0] * PROBE_M, m[1] + outward[1] * PROBE_M];
                let free = !others.iter().any(|&j| solids[j].contains(probe));
                // Two solids flush on one face (a wall's end cap on another's face) both see
                // free space outside it: the lower index keeps the piece, so no stretch of wall
                // is there twice (overlapping sites make the exact Voronoi diagram undefined).
                let shared = || {
                    others
                        .iter()
                        .filter(|&&j| j < i)
                        .any(|&j| solids[j].boundary.iter().any(|o| covers_same_way(o, m, d)))
                };
                let free = free && !shared();
                match (free, open) {
                    (true, None) => open = Some(t0),
                    (false, Some(start)) => {
                        let piece = Segment {
                            a: seg.point_at(start),
                            b: seg.point_at(t0),
                        };
                        out.push((i, piece));
                        open = None;
                    }
                    _ => {}
                }
            }
            if let Some(start) = open {
                let piece = Segment {
                    a: seg.point_at(start),
                    b: seg.b,
                };
                out.push((i, piece));
            }
        }
    }
    out
}

/// Adds to `cuts` the parameters along `seg` where `other` touches it.
fn cut_params(seg: &Segment, other: &Segment, cuts: &mut Vec<f64>) {
    let r = sub(seg.b, seg.a);
    let s = sub(other.b, other.a);
    let denom = cross(r, s);
    let qp = sub(other.a, seg.a);
    let rr = dot(r, r);
    if denom.abs() <= 1e-12 * rr.sqrt() * s[0].hypot(s[1]) {
        // Parallel: only collinear overlaps cut, at the other segment's ends.
        if cross(qp, r).abs() <= 1e-9 * rr.sqrt() {
            for p in [other.a, other.b] {
                let t = dot(sub(p, seg.a), r) / rr;
                if t > 0.0 && t < 1.0 {
                    cuts.push(t);
                }
            }
        }
        return;
    }
    let t = cross(qp, s) / denom;
    let u = cross(qp, r) / denom;
    let eps = 1e-12;
    if (-eps..=1.0 + eps).contains(&u) && t > 0.0 && t < 1.0 {
        cuts.push(t);
    }
}

/// Whether `point` lies inside `seg` (not at an end) and `seg` runs the way `direction` does.
fn covers_same_way(seg: &Segment, point: [f64; 2], direction: [f64; 2]) -> bool {
    let r = sub(seg.b, seg.a);
    let rr = dot(r, r);
    let t = dot(sub(point, seg.a), r) / rr;
    cross(sub(point, seg.a), r).abs() <= 1e-9 * rr.sqrt()
        && t > 0.0
        && t < 1.0
        && dot(r, direction) > 0.0
        && cross(r, direction).abs() <= 1e-9 * rr.sqrt() * direction[0].hypot(direction[1])
}

fn snap_key(p: [f64; 2]) -> (i64, i64) {
    (
        (p[0] / SNAP_M).round() as i64,
        (p[1] / SNAP_M).round() as i64,
    )
}

/// Joins pieces that continue each other in a straight line (cells of a raster, a wall cut by
/// a touching neighbour), so each straight stretch of wall is one segment.
pub fn merge_collinear(pieces: Vec<(usize, Segment)>) -> Vec<(usize, Segment)> {
    let mut starts: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (i, (_, s)) in pieces.iter().enumerate() {
        starts.entry(snap_key(s.a)).or_default().push(i);
    }
    let next_of = |i: usize| -> Option<usize> {
        let [n] = starts.get(&snap_key(pieces[i].1.b))?.as_slice() else {
            return None;
        };
        let (a, b) = (&pieces[i].1, &pieces[*n].1);
        let (d0, d1) = (sub(a.b, a.a), sub(b.b, b.a));
        let straight =
            cross(d0, d1).abs() <= 1e-9 * a.length_m() * b.length_m() && dot(d0, d1) > 0.0;
        straight.then_some(*n)
    };
    let next: Vec<Option<usize>> = (0..pieces.len()).map(next_of).collect();
    let mut has_previous = vec![false; pieces.len()];
    for &n in next.iter().flatten() {
        has_previous[n] = true;
    }
    let mut used = vec![false; pieces.len()];
    let mut out = Vec::new();
    for head in 0..pieces.len() {
        if used[head] || has_previous[head] {
            continue;
        }
        used[head] = true;
        let (owner, mut joined) = pieces[head];
        let mut at = head;
        while let Some(n) = next[at].filter(|&n| !used[n]) {
            used[n] = true;
            joined.b = pieces[n].1.b;
            at = n;
        }
        out.push((owner, joined));
    }
    out
}

/// Corners of an outline: where one piece ends and the next begins with a change of direction.
pub fn corners(outline: &[Segment]) -> Vec<Corner> {
    let key = snap_key;
    let mut starts: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (i, s) in outline.iter().enumerate() {
        starts.entry(key(s.a)).or_default().push(i);
    }
    let mut out = Vec::new();
    for s in outline {
        let Some(next) = starts.get(&key(s.b)) else {
            continue;
        };
        let [n] = next.as_slice() else { continue };
        let (d0, d1) = (sub(s.b, s.a), sub(outline[*n].b, outline[*n].a));
        let turn = cross(d0, d1).atan2(dot(d0, d1));
        if turn.abs() > 1e-6 {
            out.push(Corner {
                point_m: s.b,
                free_angle_rad: std::f64::consts::PI + turn,
            });
        }
    }
    out.sort_by(|a, b| {
        a.point_m[0]
            .total_cmp(&b.point_m[0])
            .then(a.point_m[1].total_cmp(&b.point_m[1]))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::SolidKind;
    use std::f64::consts::FRAC_PI_2;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Solid {
        Solid::polygon(
            String::new(),
            SolidKind::Box,
            vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
        )
    }

    #[test]
    fn t_junction_leaves_the_union_outline() {
        // A floor wall and a wall standing on it, overlapping by 0.1 m.
        let solids = [rect(0.0, -0.1, 10.0, 0.1), rect(4.9, 0.0, 5.1, 5.0)];
        let outline: Vec<Segment> = union_outline(&solids).into_iter().map(|(_, s)| s).collect();
        let total: f64 = outline.iter().map(Segment::length_m).sum();
        // Floor: 10 + 10 − 0.2 + 0.2 + 0.2; stem: 4.9 + 4.9 + 0.2.
        assert!((total - (20.2 + 10.0)).abs() < 1e-9, "{total}");
        let c = corners(&outline);
        let concave: Vec<_> = c
            .iter()
            .filter(|c| (c.free_angle_rad - FRAC_PI_2).abs() < 1e-9)
            .collect();
        assert_eq!(concave.len(), 2);
        assert!(concave
            .iter()
            .any(|c| (c.point_m[0] - 4.9).abs() < 1e-9 && (c.point_m[1] - 0.1).abs() < 1e-9));
        assert_eq!(c.len(), 8);
    }

    #[test]
    fn abutting_cells_merge() {
        let solids = [rect(0.0, 0.0, 1.0, 1.0), rect(1.0, 0.0, 2.0, 1.0)];
        assert_eq!(merge_collinear(union_outline(&solids)).len(), 4);
        let outline: Vec<Segment> = union_outline(&solids).into_iter().map(|(_, s)| s).collect();
        let total: f64 = outline.iter().map(Segment::length_m).sum();
        assert!((total - 6.0).abs() < 1e-9);
        assert_eq!(corners(&outline).len(), 4);
    }

    #[test]
    fn a_cap_flush_with_a_face_is_outlined_once() {
        // A wall ending flush with the far face of a corridor wall, as generated floors build
        // them: its end cap lies on that face. Both see free space beyond it; kept twice, the
        // exact Voronoi diagram of the outline became undefined (and varied run to run).
        for solids in [
            [rect(0.0, 6.83, 10.0, 6.93), rect(6.12, 0.0, 6.22, 6.93)],
            [rect(6.12, 0.0, 6.22, 6.93), rect(0.0, 6.83, 10.0, 6.93)],
        ] {
            let outline: Vec<Segment> = merge_collinear(union_outline(&solids))
                .into_iter()
                .map(|(_, s)| s)
                .collect();
            let top: Vec<&Segment> = outline
                .iter()
                .filter(|s| (s.a[1] - 6.93).abs() < 1e-9 && (s.b[1] - 6.93).abs() < 1e-9)
                .collect();
            assert_eq!(top.len(), 1, "{top:?}");
            assert!((top[0].length_m() - 10.0).abs() < 1e-9);
            let total: f64 = outline.iter().map(Segment::length_m).sum();
            // Corridor wall: 10 + 0.1 + 0.1 + 10 − 0.1; stem: 6.83 + 6.83 + 0.1.
            assert!((total - (20.1 + 13.76)).abs() < 1e-9, "{total}");
        }
    }
}
