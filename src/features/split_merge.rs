use std::ops::Range;

use super::line::NormalForm;
use super::{FeatureParams, ScanPoints};

/// The split-and-merge baseline (Nguyen et al., IROS 2005 / Autonomous Robots 2007, the best of
/// their comparison), as runs of consecutive point indices like [`super::segment_by_slope`].
///
/// 1. Runs: the points are cut where a no-return lies between neighbours or their gap exceeds ε_d
///    (the same rule as the paper's eq. 4).
/// 2. Split: a run is split at the point farthest from the chord through its two ends (the
///    "iterative end-point fit" form, which finds the vertex of an L where a fitted line may not),
///    when that distance exceeds `split_distance_m`; the split point at first belongs to both sides.
/// 3. Merge: neighbours within a run are merged while one total-least-squares line fits all their
///    points within `merge_distance_m`.
/// 4. A split point still shared by two neighbours goes to the side whose line (fitted without it)
///    lies closer to it.
pub fn split_and_merge(points: &ScanPoints, params: &FeatureParams) -> Vec<Range<usize>> {
    let mut segments = Vec::new();
    let mut start = 0;
    for i in 1..=points.len() {
        if i == points.len() || !points.joined(i, params.point_gap_m) {
            let run = split_run(&points.points_m, start..i, params.split_distance_m);
            segments.extend(release_shared(
                &points.points_m,
                merge(&points.points_m, run, params.merge_distance_m),
            ));
            start = i;
        }
    }
    segments
}

/// Inclusive index pairs `(first, last)` in scan order; neighbours share their split point.
fn split_run(points: &[[f64; 2]], run: Range<usize>, max_distance_m: f64) -> Vec<(usize, usize)> {
    let mut done = Vec::new();
    if run.is_empty() {
        return done;
    }
    // Depth-first with an explicit stack, right half pushed first, so pieces come out in order.
    let mut todo = vec![(run.start, run.end - 1)];
    while let Some((first, last)) = todo.pop() {
        match farthest_from_chord(points, first, last) {
            Some((split, distance_m)) if distance_m > max_distance_m => {
                todo.push((split, last));
                todo.push((first, split));
            }
            _ => done.push((first, last)),
        }
    }
    done
}

/// The interior point farthest from the chord `first`–`last`, with its distance. The chord of two
/// coincident ends is replaced by the distance to that end.
fn farthest_from_chord(points: &[[f64; 2]], first: usize, last: usize) -> Option<(usize, f64)> {
    let (a, b) = (*points.get(first)?, *points.get(last)?);
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let chord = (dx * dx + dy * dy).sqrt();
    let interior = points.get(first + 1..last)?;
    let mut best: Option<(usize, f64)> = None;
    for (k, p) in interior.iter().enumerate() {
        let (px, py) = (p[0] - a[0], p[1] - a[1]);
        let d = if chord > 0.0 {
            (dx * py - dy * px).abs() / chord
        } else {
            (px * px + py * py).sqrt()
        };
        if best.is_none_or(|(_, bd)| d > bd) {
            best = Some((first + 1 + k, d));
        }
    }
    best
}

fn merge(
    points: &[[f64; 2]],
    mut pieces: Vec<(usize, usize)>,
    max_distance_m: f64,
) -> Vec<(usize, usize)> {
    let mut k = 0;
    while k + 1 < pieces.len() {
        let (first, last) = (pieces[k].0, pieces[k + 1].1);
        if fits_within(points, first, last, max_distance_m) {
            pieces[k] = (first, last);
            pieces.remove(k + 1);
            // The merged piece may now also fit its left neighbour.
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    pieces
}

fn fits_within(points: &[[f64; 2]], first: usize, last: usize, max_distance_m: f64) -> bool {
    let Some(span) = points.get(first..=last) else {
        return false;
    };
    NormalForm::fit(span).is_some_and(|line| {
        span.iter()
            .all(|&p| line.offset_m(p).abs() <= max_distance_m)
    })
}

/// Turns shared split points into exclusive half-open ranges.
fn release_shared(points: &[[f64; 2]], pieces: Vec<(usize, usize)>) -> Vec<Range<usize>> {
    let mut ranges: Vec<Range<usize>> = pieces.iter().map(|&(a, b)| a..b + 1).collect();
    for k in 1..ranges.len() {
        let shared = ranges[k].start;
        if ranges[k - 1].end != shared + 1 {
            continue;
        }
        let left = points
            .get(ranges[k - 1].start..shared)
            .and_then(NormalForm::fit);
        let right = points
            .get(shared + 1..ranges[k].end)
            .and_then(NormalForm::fit);
        let Some(&p) = points.get(shared) else {
            continue;
        };
        let offset = |line: Option<NormalForm>| line.map_or(f64::INFINITY, |l| l.offset_m(p).abs());
        if offset(left) <= offset(right) {
            ranges[k].start = shared + 1;
        } else {
            ranges[k - 1].end = shared;
        }
    }
    ranges
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(points_m: Vec<[f64; 2]>) -> ScanPoints {
        ScanPoints::seen_from_origin(points_m)
    }

    #[test]
    fn splits_an_l_at_its_vertex_and_merges_collinear_pieces() {
        // A U: x = 2 going up, y = 1 going left, x = −1 going down; point 10 is the first vertex.
        let mut p: Vec<[f64; 2]> = (0..=10).map(|i| [2.0, 0.1 * i as f64]).collect();
        p.extend((1..=30).map(|i| [2.0 - 0.1 * i as f64, 1.0]));
        p.extend((1..=10).map(|i| [-1.0, 1.0 - 0.1 * i as f64]));
        let segments = split_and_merge(&points(p), &FeatureParams::default());
        assert_eq!(segments.len(), 3);
        assert_eq!(segments[0].start, 0);
        assert_eq!(segments[2].end, 51);
        for w in segments.windows(2) {
            assert_eq!(w[0].end, w[1].start, "every point in exactly one piece");
        }
        // Each vertex point lies on both walls: it may go either way, but only one point moves.
        assert!((10..=11).contains(&segments[1].start));
        assert!((40..=41).contains(&segments[2].start));
    }

    #[test]
    fn short_and_empty_runs() {
        let params = FeatureParams::default();
        assert!(split_and_merge(&ScanPoints::default(), &params).is_empty());
        assert_eq!(
            split_and_merge(&points(vec![[1.0, 1.0]]), &params),
            vec![0..1]
        );
        let same = points(vec![[1.0, 1.0]; 5]);
        assert_eq!(split_and_merge(&same, &params), vec![0..5]);
    }
}
