use std::ops::Range;

use super::line::NormalForm;
use super::{FeatureParams, ScanPoints};

/// The most slopes the running mean can hold: `slope_window` is validated to at most 64.
const MAX_WINDOW: usize = 63;

/// The paper's segmentation (eqs. 1-4): splits the points into runs of consecutive indices.
///
/// - Eq. (1): the slope `s_i` of point `i` is the direction from point `i − 1` to point `i`.
/// - Eq. (2): `s̄_i` is the mean of the previous n − 1 slopes of the current segment (fewer at its
///   start; the first slope of a segment is always accepted). Slopes are angles, so the mean is the
///   circular mean, the direction of the sum of their unit vectors: an arithmetic mean of raw atan2
///   values breaks on a wall whose slopes straddle ±π (their mean would point the other way). For
///   slopes within a few degrees of each other the two means agree to third order in the spread.
/// - Eq. (3): point `i` starts a new segment when `|wrap(s_i − s̄_i)| > ε_s`, wrapped to (−π, π].
///   This is tested as `û_i · m̂ < cos ε_s` on the unit vectors, which is the same condition for
///   ε_s in (0, π) and needs no trigonometry. The slope that broke the segment belongs to neither
///   side.
/// - Eq. (4): point `i` also starts a new segment when it lies farther than ε_d from point `i − 1`,
///   or a no-return beam lies between them (see `ScanPoints::joined`: ε_d applies raw).
///
/// A point that coincides with its predecessor has no slope; it stays in the segment and adds
/// nothing to the mean.
///
/// Taken literally, eq. (3) judges a point by its incoming slope only, so the first point past a
/// corner joins the line before it when the slope across the corner is within ε_s: when that line
/// is sparse near the vertex (seen at a grazing angle) and the next wall dense. Such a point lies
/// off its line by up to a beam spacing, and on a short line it tilts the fit: on clean ray-cast
/// rooms, corners 2 cm and 2° off. So where eq. (3) ends a segment, its last point moves to the
/// next segment when it lies closer to that segment's line than to the line of the rest of its
/// own (see `reassign_corner_points`). Eq. (3) lets at most one point past a corner (the second
/// one's slope is across the corner), so one look back is enough.
pub fn segment_by_slope(points: &ScanPoints, params: &FeatureParams) -> Vec<Range<usize>> {
    let mut segments = slope_runs(points, params);
    reassign_corner_points(points, params, &mut segments);
    segments
}

/// Eqs. (1)-(4) as written: runs of points, each point judged by its incoming slope.
fn slope_runs(points: &ScanPoints, params: &FeatureParams) -> Vec<Range<usize>> {
    let mut segments = Vec::new();
    if points.is_empty() {
        return segments;
    }
    let cos_tolerance = params.slope_tolerance_rad.cos();
    let window_len = params.slope_window.saturating_sub(1).clamp(1, MAX_WINDOW);
    let mut window = [[0.0_f64; 2]; MAX_WINDOW];
    let (mut head, mut filled) = (0_usize, 0_usize);
    let mut start = 0;
    for (i, pair) in points.points_m.windows(2).enumerate() {
        let i = i + 1;
        if !points.joined(i, params.point_gap_m) {
            segments.push(start..i);
            (start, filled) = (i, 0);
            continue;
        }
        let (dx, dy) = (pair[1][0] - pair[0][0], pair[1][1] - pair[0][1]);
        let length = (dx * dx + dy * dy).sqrt();
        if length <= 0.0 {
            continue;
        }
        let u = [dx / length, dy / length];
        if filled > 0 {
            let mut mean = window[..filled]
                .iter()
                .fold([0.0, 0.0], |m, w| [m[0] + w[0], m[1] + w[1]]);
            let mut norm = (mean[0] * mean[0] + mean[1] * mean[1]).sqrt();
            if norm <= 1e-12 {
                // Opposite slopes cancelled (only possible with ε_s near 180°): the mean has no
                // direction, so compare with the latest slope.
                mean = window[(head + window_len - 1) % window_len];
                norm = 1.0;
            }
            if u[0] * mean[0] + u[1] * mean[1] < cos_tolerance * norm {
                segments.push(start..i);
                (start, filled) = (i, 0);
                continue;
            }
        }
        if filled == 0 {
            head = 0;
        }
        if let Some(slot) = window.get_mut(head) {
            *slot = u;
        }
        head = (head + 1) % window_len;
        filled = (filled + 1).min(window_len);
    }
    segments.push(start..points.len());
    segments
}

/// Moves the last point of a segment ended by eq. (3) to the next segment when its distance to
/// the next segment's total-least-squares line is smaller than to the line of its own segment's
/// other points. Boundaries made by eq. (4) (a gap, a no-return) are left alone: the points on
/// either side are not neighbours.
fn reassign_corner_points(
    points: &ScanPoints,
    params: &FeatureParams,
    segments: &mut [Range<usize>],
) {
    for k in 1..segments.len() {
        let boundary = segments[k].start;
        let (left, right) = (segments[k - 1].clone(), segments[k].clone());
        if left.len() < 3 || right.len() < 2 || !points.joined(boundary, params.point_gap_m) {
            continue;
        }
        let last = boundary - 1;
        let (Some(own), Some(next), Some(&p)) = (
            points
                .points_m
                .get(left.start..last)
                .and_then(NormalForm::fit),
            points.points_m.get(right).and_then(NormalForm::fit),
            points.points_m.get(last),
        ) else {
            continue;
        };
        if next.offset_m(p).abs() < own.offset_m(p).abs() {
            segments[k - 1].end = last;
            segments[k].start = last;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(points_m: Vec<[f64; 2]>) -> ScanPoints {
        ScanPoints::seen_from_origin(points_m)
    }

    #[test]
    fn a_turn_starts_a_segment_at_the_first_point_past_it() {
        let mut p: Vec<[f64; 2]> = (0..10).map(|i| [2.0, -1.0 + 0.1 * i as f64]).collect();
        p.extend((1..10).map(|i| [2.0 - 0.1 * i as f64, -0.1]));
        assert_eq!(
            segment_by_slope(&points(p), &FeatureParams::default()),
            vec![0..10, 10..19]
        );
    }

    #[test]
    fn the_first_point_past_a_corner_goes_to_the_next_wall() {
        // x = 2 run upward every 0.1 m to y = −0.2, then y = 0 run in −x every 0.02 m from
        // x = 1.97. The slope into (1.97, 0) is 8.5° off the first wall, within ε_s: eq. (3)
        // alone would keep that point on the first wall.
        let mut p: Vec<[f64; 2]> = (0..9).map(|i| [2.0, -1.0 + 0.1 * i as f64]).collect();
        p.extend((0..20).map(|i| [1.97 - 0.02 * i as f64, 0.0]));
        let p = points(p);
        let params = FeatureParams::default();
        assert_eq!(slope_runs(&p, &params), vec![0..10, 10..29]);
        assert_eq!(segment_by_slope(&p, &params), vec![0..9, 9..29]);
    }

    #[test]
    fn slopes_straddling_the_seam_stay_one_segment() {
        // A wall run in −x with a zig-zag of ±0.5 mm: the slopes alternate about +179.4° and
        // −179.4°. Their raw arithmetic mean is near 0°, 180° away from every slope.
        let p: Vec<[f64; 2]> = (0..30)
            .map(|i| {
                [
                    3.0 - 0.05 * i as f64,
                    1.0 + if i % 2 == 0 { 5e-4 } else { -5e-4 },
                ]
            })
            .collect();
        let params = FeatureParams {
            slope_tolerance_rad: 5_f64.to_radians(),
            ..Default::default()
        };
        assert_eq!(segment_by_slope(&points(p), &params), vec![0..30]);
    }

    #[test]
    fn gaps_no_returns_and_duplicates() {
        let mut p = points((0..8).map(|i| [1.0, 0.1 * i as f64]).collect());
        p.points_m[6] = [1.0, 3.0]; // a jump over ε_d
        p.beams[3..].iter_mut().for_each(|b| *b += 1); // a no-return between 2 and 3
        p.points_m[5] = p.points_m[4]; // a duplicate point: no slope, no break
        let params = FeatureParams::default();
        assert_eq!(segment_by_slope(&p, &params), vec![0..3, 3..6, 6..7, 7..8]);
        assert!(segment_by_slope(&ScanPoints::default(), &params).is_empty());
    }
}
