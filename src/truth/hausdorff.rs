//! Hausdorff distance between two graphs' drawings: how far the one strays from the other.

use crate::out_of_range::OutOfRange;
use std::collections::BTreeMap;

use super::TruthError;
use crate::geom::{point_segment_distance, resample};
use crate::topology::Graph;

/// The two directed distances (m): `a_to_b_m` = the farthest any point of a lies from b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hausdorff {
    pub a_to_b_m: f64,
    pub b_to_a_m: f64,
}

impl Hausdorff {
    /// The symmetric Hausdorff distance: the larger directed one.
    pub fn symmetric_m(&self) -> f64 {
        self.a_to_b_m.max(self.b_to_a_m)
    }
}

/// Hausdorff distance between the drawings of `a` and `b`: their edge polylines and their
/// nodes. Each side's points are its polylines sampled every `step_m` (and every vertex and
/// node); each is measured exactly to the other side's segments. So the result is within
/// `step_m / 2` of the distance between the continuous drawings. Two empty graphs are 0 apart;
/// an empty one is infinitely far from a non-empty one.
pub fn hausdorff_m(a: &Graph, b: &Graph, step_m: f64) -> Result<Hausdorff, TruthError> {
    if !(step_m.is_finite() && step_m > 0.0) {
        return Err(TruthError::Setting(OutOfRange::new(
            "step_m",
            step_m,
            "a finite number > 0",
        )));
    }
    let (segments_a, segments_b) = (segments_of(a), segments_of(b));
    Ok(Hausdorff {
        a_to_b_m: directed(&segments_a, &segments_b, step_m),
        b_to_a_m: directed(&segments_b, &segments_a, step_m),
    })
}

/// A graph's drawing as segments; a node is a segment of length 0.
fn segments_of(graph: &Graph) -> Vec<[[f64; 2]; 2]> {
    let mut out: Vec<[[f64; 2]; 2]> = graph.nodes.iter().map(|n| [n.position_m; 2]).collect();
    for e in &graph.edges {
        out.extend(e.polyline_m.windows(2).map(|w| [w[0], w[1]]));
    }
    out.retain(|s| s.iter().flatten().all(|v| v.is_finite()));
    out
}

fn directed(from: &[[[f64; 2]; 2]], to: &[[[f64; 2]; 2]], step_m: f64) -> f64 {
    if from.is_empty() {
        return 0.0;
    }
    if to.is_empty() {
        return f64::INFINITY;
    }
    let index = SegmentIndex::new(to, step_m);
    from.iter()
        .flat_map(|s| resample(s, step_m))
        .map(|p| index.distance_m(p))
        .fold(0.0, f64::max)
}

/// Rings scanned before a query falls back to all segments.
const MAX_RING: i64 = 16;

/// Segments bucketed on a square grid, for nearest-segment queries by growing rings.
struct SegmentIndex<'a> {
    segments: &'a [[[f64; 2]; 2]],
    bucket_m: f64,
    buckets: BTreeMap<(i64, i64), Vec<usize>>,
    /// Bucket key bounds: min x, min y, max x, max y.
    bounds: [i64; 4],
}

impl<'a> SegmentIndex<'a> {
    fn new(segments: &'a [[[f64; 2]; 2]], step_m: f64) -> Self {
        let bucket_m = (8.0 * step_m).max(0.25);
        let key = |v: f64| (v / bucket_m).floor() as i64;
        let mut buckets: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
        let mut bounds = [i64::MAX, i64::MAX, i64::MIN, i64::MIN];
        for (i, s) in segments.iter().enumerate() {
            let (x0, x1) = (key(s[0][0].min(s[1][0])), key(s[0][0].max(s[1][0])));
            let (y0, y1) = (key(s[0][1].min(s[1][1])), key(s[0][1].max(s[1][1])));
            bounds = [
                bounds[0].min(x0),
                bounds[1].min(y0),
                bounds[2].max(x1),
                bounds[3].max(y1),
            ];
            for x in x0..=x1 {
                for y in y0..=y1 {
                    buckets.entry((x, y)).or_default().push(i);
                }
            }
        }
        Self {
            segments,
            bucket_m,
            buckets,
            bounds,
        }
    }

    /// Distance from `p` to the nearest segment: rings of buckets around p's bucket, until the
    /// next ring cannot hold anything nearer than what was found.
    fn distance_m(&self, p: [f64; 2]) -> f64 {
        let (kx, ky) = (
            (p[0] / self.bucket_m).floor() as i64,
            (p[1] / self.bucket_m).floor() as i64,
        );
        let reach = [
            kx - self.bounds[0],
            ky - self.bounds[1],
            self.bounds[2] - kx,
            self.bounds[3] - ky,
        ]
        .into_iter()
        .map(i64::abs)
        .max()
        .unwrap_or(0);
        let mut best = f64::INFINITY;
        for ring in 0..=reach {
            if ring > MAX_RING {
                // Far from everything: scanning empty rings would cost more than all segments.
                return self
                    .segments
                    .iter()
                    .map(|s| point_segment_distance(p, s[0], s[1]))
                    .fold(best, f64::min);
            }
            if best <= (ring - 1).max(0) as f64 * self.bucket_m {
                break;
            }
            for x in kx - ring..=kx + ring {
                for y in ky - ring..=ky + ring {
                    if (x - kx).abs() != ring && (y - ky).abs() != ring {
                        continue;
                    }
                    for &i in self.buckets.get(&(x, y)).into_iter().flatten() {
                        let s = self.segments[i];
                        best = best.min(point_segment_distance(p, s[0], s[1]));
                    }
                }
            }
        }
        best
    }
}
