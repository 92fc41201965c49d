//! Douglas-Peucker polyline simplification.

use crate::geom::point_segment_distance;

/// The points of `points` that Douglas-Peucker keeps at `tolerance`: the first and last always,
/// and recursively the point farthest from the chord while it is farther than `tolerance`.
/// A closed path (first == last) keeps its farthest point, so a loop stays a loop.
pub fn douglas_peucker(points: &[[f64; 2]], tolerance: f64) -> Vec<[f64; 2]> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((first, last)) = stack.pop() {
        let farthest = (first + 1..last)
            .map(|i| {
                (
                    i,
                    point_segment_distance(points[i], points[first], points[last]),
                )
            })
            .fold(None, |best: Option<(usize, f64)>, (i, d)| match best {
                Some((_, bd)) if bd >= d => best,
                _ => Some((i, d)),
            });
        if let Some((i, d)) = farthest {
            if d > tolerance {
                keep[i] = true;
                stack.push((first, i));
                stack.push((i, last));
            }
        }
    }
    points
        .iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(*p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_corners_and_drops_collinear_points() {
        let path = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.1], [3.0, 0.0], [3.0, 2.0]];
        assert_eq!(
            douglas_peucker(&path, 0.5),
            vec![[0.0, 0.0], [3.0, 0.0], [3.0, 2.0]]
        );
        assert_eq!(douglas_peucker(&path, 0.01).len(), 5);
    }

    #[test]
    fn a_closed_loop_keeps_its_far_side() {
        let square = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
        let kept = douglas_peucker(&square, 0.5);
        assert!(kept.len() >= 3 && kept.contains(&[2.0, 2.0]));
    }
}
