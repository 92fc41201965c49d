//! Voronoi sites as geometry, and the parabolic arcs between a point site and a segment site.

use crate::geom::point_segment_distance;

/// An input site of the Voronoi diagram, in world metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Site {
    Point([f64; 2]),
    Segment([f64; 2], [f64; 2]),
}

impl Site {
    /// Euclidean distance from `p` to the site.
    pub fn distance_m(&self, p: [f64; 2]) -> f64 {
        match *self {
            Site::Point(q) => (p[0] - q[0]).hypot(p[1] - q[1]),
            Site::Segment(a, b) => point_segment_distance(p, a, b),
        }
    }
}

/// Deepest bisection of an arc; 2¹⁶ pieces is far below any tolerance that makes sense.
const MAX_DEPTH: u32 = 16;

/// The arc of points equidistant from `focus` and the line through `a`–`b`, from `from` to `to`
/// (both on the arc), as a polyline within `tolerance_m` of it; starts at `from`, ends at `to`.
///
/// In the segment's frame (s along `a`→`b`, h towards the focus at (s_f, h_f)) the arc is
/// h(s) = ((s − s_f)² + h_f²) / (2 h_f); it is bisected in s until every chord is close enough.
/// A focus on the segment's line (h_f = 0) has no parabola: the straight chord is returned.
pub(super) fn parabola_arc(
    focus: [f64; 2],
    a: [f64; 2],
    b: [f64; 2],
    from: [f64; 2],
    to: [f64; 2],
    tolerance_m: f64,
) -> Vec<[f64; 2]> {
    let length = (b[0] - a[0]).hypot(b[1] - a[1]);
    let u = [(b[0] - a[0]) / length, (b[1] - a[1]) / length];
    let mut n = [-u[1], u[0]];
    let rel = |p: [f64; 2]| [p[0] - a[0], p[1] - a[1]];
    let dot = |p: [f64; 2], q: [f64; 2]| p[0] * q[0] + p[1] * q[1];
    let mut h_f = dot(rel(focus), n);
    if h_f < 0.0 {
        n = [-n[0], -n[1]];
        h_f = -h_f;
    }
    if length.is_nan() || length <= 0.0 || h_f <= 1e-12 {
        return vec![from, to];
    }
    let s_f = dot(rel(focus), u);
    let at = |s: f64| {
        let h = ((s - s_f) * (s - s_f) + h_f * h_f) / (2.0 * h_f);
        [a[0] + s * u[0] + h * n[0], a[1] + s * u[1] + h * n[1]]
    };
    let (s0, s1) = (dot(rel(from), u), dot(rel(to), u));
    let mut out = vec![from];
    bisect(&at, s0, s1, tolerance_m, 0, &mut out);
    out.push(to);
    out
}

/// Pushes the inner points of the arc between parameters `s0` and `s1` (exclusive), in order.
fn bisect(
    at: &impl Fn(f64) -> [f64; 2],
    s0: f64,
    s1: f64,
    tolerance_m: f64,
    depth: u32,
    out: &mut Vec<[f64; 2]>,
) {
    let (p0, p1) = (at(s0), at(s1));
    let mid_s = 0.5 * (s0 + s1);
    let mid = at(mid_s);
    if depth >= MAX_DEPTH || point_segment_distance(mid, p0, p1) <= tolerance_m {
        return;
    }
    bisect(at, s0, mid_s, tolerance_m, depth + 1, out);
    out.push(mid);
    bisect(at, mid_s, s1, tolerance_m, depth + 1, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_points_are_equidistant_from_focus_and_line() {
        let (focus, a, b) = ([1.0, 1.0], [-3.0, 0.0], [3.0, 0.0]);
        // Points of y = ((x − 1)² + 1) / 2.
        let (from, to) = ([-1.0, 2.5], [3.0, 2.5]);
        let arc = parabola_arc(focus, a, b, from, to, 1e-4);
        assert!(arc.len() > 10);
        assert_eq!((arc[0], arc[arc.len() - 1]), (from, to));
        for p in arc {
            let (d_focus, d_line) = (Site::Point(focus).distance_m(p), p[1]);
            assert!((d_focus - d_line).abs() < 1e-9, "{p:?}");
        }
    }
}
