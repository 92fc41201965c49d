/// Distance between two points, in their units.
pub fn point_distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    // Not `hypot`: its overflow care costs several times a square root, on every point pair.
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
}

/// Distance from `p` to the segment `a`–`b` (to the point when `a == b`), in the points' units.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length_sq = dx * dx + dy * dy;
    let t = if length_sq > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// The length of a polyline, in its points' units.
pub fn polyline_length_m(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// Points along `points` at most `step_m` apart, including every vertex of it.
pub fn resample(points: &[[f64; 2]], step_m: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = points.first().copied().into_iter().collect();
    for w in points.windows(2) {
        let length = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        let n = if step_m > 0.0 && length.is_finite() {
            (length / step_m).ceil().clamp(1.0, 1e6) as usize
        } else {
            1
        };
        for k in 1..=n {
            let t = k as f64 / n as f64;
            out.push([
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ]);
        }
    }
    out
}
