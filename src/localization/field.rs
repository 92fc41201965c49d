//! A likelihood field (Thrun et al., *Probabilistic Robotics* §6.4): over a grid, how likely a
//! laser return is at each point, given the returns already mapped. A scan is scored by summing
//! the field at its points; the field's smooth slopes are what a Gauss-Newton step climbs.

/// The field of a set of segments (a point is a segment from itself to itself): each cell
/// holds exp(−d² / 2σ²), d the distance from the cell's centre to the nearest segment, and 0
/// beyond 3σ. Read between cell centres by bilinear interpolation, so the value is continuous
/// and has a gradient everywhere. The matcher's keyframes are drawn as their returns alone:
/// joining neighbouring returns smooths a wall's ripples but also bridges gaps, and the
/// office did worse with it (docs/findings.md, "Why the office misses 5 cm").
#[derive(Clone, Debug, PartialEq)]
pub struct LikelihoodField {
    /// The corner of cell (0, 0) with the smallest coordinates, metres.
    origin_m: [f64; 2],
    cell_m: f64,
    sigma_m: f64,
    width: usize,
    height: usize,
    /// Row-major from `origin_m`, x fastest.
    values: Vec<f32>,
}

/// Segments farther than this many σ add nothing to a cell (exp(−4.5) = 1 %).
const CUTOFF_SIGMAS: f64 = 3.0;

/// exp(−d² / 2σ²) tabulated over d² / reach² in [0, 1]: the exponential is most of a field's
/// cost, and a 1/1024 step of d² is far finer than the cells.
const TABLE_STEPS: usize = 1024;

/// The bounding box of the finite points of `segments_m`, or `None`.
pub fn bounds_of(segments_m: &[[[f64; 2]; 2]]) -> Option<([f64; 2], [f64; 2])> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in segments_m
        .iter()
        .flatten()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
    {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo[0] <= hi[0]).then_some((lo, hi))
}

impl LikelihoodField {
    /// The field of `points_m` (see [`LikelihoodField::of_segments`]).
    pub fn of_points(points_m: &[[f64; 2]], cell_m: f64, sigma_m: f64) -> Self {
        let segments: Vec<_> = points_m.iter().map(|&p| [p, p]).collect();
        Self::of_segments(&segments, cell_m, sigma_m)
    }

    /// The field of `segments_m` with cells of `cell_m` and spread `sigma_m`, over their
    /// bounding box grown by the cutoff (and `margin_m` more, room for segments added later
    /// with [`LikelihoodField::draw`]). Nothing finite gives an empty field, 0 everywhere.
    pub fn of_segments(segments_m: &[[[f64; 2]; 2]], cell_m: f64, sigma_m: f64) -> Self {
        Self::with_margin(segments_m, cell_m, sigma_m, 0.0)
    }

    pub fn with_margin(
        segments_m: &[[[f64; 2]; 2]],
        cell_m: f64,
        sigma_m: f64,
        margin_m: f64,
    ) -> Self {
        let empty = Self {
            origin_m: [0.0; 2],
            cell_m,
            sigma_m,
            width: 0,
            height: 0,
            values: Vec::new(),
        };
        let Some((lo, hi)) = bounds_of(segments_m) else {
            return empty;
        };
        let reach_m = CUTOFF_SIGMAS * sigma_m + margin_m;
        // Whole cells from a multiple of the cell size, so two fields of the same segments
        // agree cell for cell whatever else they hold.
        let origin_m = [
            ((lo[0] - reach_m) / cell_m).floor() * cell_m,
            ((lo[1] - reach_m) / cell_m).floor() * cell_m,
        ];
        let width = ((hi[0] + reach_m - origin_m[0]) / cell_m).ceil() as usize + 1;
        let height = ((hi[1] + reach_m - origin_m[1]) / cell_m).ceil() as usize + 1;
        let mut field = Self {
            origin_m,
            width,
            height,
            values: vec![0.0; width * height],
            ..empty
        };
        field.draw(segments_m);
        field
    }

    /// Whether segments within `lo`..`hi` can be drawn whole: their cutoff lies inside.
    pub fn covers(&self, lo: [f64; 2], hi: [f64; 2]) -> bool {
        let reach_m = CUTOFF_SIGMAS * self.sigma_m;
        let end = [
            self.origin_m[0] + self.width as f64 * self.cell_m,
            self.origin_m[1] + self.height as f64 * self.cell_m,
        ];
        (0..2).all(|k| lo[k] - reach_m >= self.origin_m[k] && hi[k] + reach_m <= end[k])
    }

    /// Adds `segments_m`: each cell keeps the larger value. What falls outside is cut off.
    pub fn draw(&mut self, segments_m: &[[[f64; 2]; 2]]) {
        let (cell_m, origin_m) = (self.cell_m, self.origin_m);
        let (width, height) = (self.width, self.height);
        if width == 0 || height == 0 {
            return;
        }
        let reach_m = CUTOFF_SIGMAS * self.sigma_m;
        let reach2 = reach_m * reach_m;
        let table: Vec<f32> = (0..=TABLE_STEPS)
            .map(|k| {
                let d2 = reach2 * k as f64 / TABLE_STEPS as f64;
                (-d2 / (2.0 * self.sigma_m * self.sigma_m)).exp() as f32
            })
            .collect();
        let cell_range = |lo: f64, hi: f64, origin: f64, n: usize| {
            let first = (((lo - reach_m - origin) / cell_m).floor() as isize).max(0);
            let last = (((hi + reach_m - origin) / cell_m).floor() as isize).min(n as isize - 1);
            first..=last
        };
        let finite = (segments_m.iter()).filter(|s| s.iter().flatten().all(|v| v.is_finite()));
        for [a, b] in finite {
            let d = [b[0] - a[0], b[1] - a[1]];
            let length2 = d[0] * d[0] + d[1] * d[1];
            let ys = cell_range(a[1].min(b[1]), a[1].max(b[1]), origin_m[1], height);
            for iy in ys {
                let cy = origin_m[1] + (iy as f64 + 0.5) * cell_m;
                let row = iy as usize * width;
                let xs = cell_range(a[0].min(b[0]), a[0].max(b[0]), origin_m[0], width);
                for ix in xs {
                    let cx = origin_m[0] + (ix as f64 + 0.5) * cell_m;
                    let t = if length2 > 0.0 {
                        (((cx - a[0]) * d[0] + (cy - a[1]) * d[1]) / length2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let (ex, ey) = (cx - a[0] - t * d[0], cy - a[1] - t * d[1]);
                    let d2 = ex * ex + ey * ey;
                    if d2 > reach2 {
                        continue;
                    }
                    let v = table[(d2 / reach2 * TABLE_STEPS as f64).round() as usize];
                    let cell = &mut self.values[row + ix as usize];
                    if v > *cell {
                        *cell = v;
                    }
                }
            }
        }
    }

    /// The corners of the region the field covers, metres.
    pub fn extent(&self) -> ([f64; 2], [f64; 2]) {
        let end = [
            self.origin_m[0] + self.width as f64 * self.cell_m,
            self.origin_m[1] + self.height as f64 * self.cell_m,
        ];
        (self.origin_m, end)
    }

    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// The value of the cell holding `p`, 0 outside the field: the correlative search's
    /// lookup, which needs no interpolation at its step of one cell.
    pub fn cell_value(&self, ix: isize, iy: isize) -> f64 {
        if ix < 0 || iy < 0 || ix as usize >= self.width || iy as usize >= self.height {
            return 0.0;
        }
        f64::from(self.values[iy as usize * self.width + ix as usize])
    }

    /// The cell holding `p`, unbounded (it may lie outside the field).
    pub fn cell_of(&self, p: [f64; 2]) -> (isize, isize) {
        (
            ((p[0] - self.origin_m[0]) / self.cell_m).floor() as isize,
            ((p[1] - self.origin_m[1]) / self.cell_m).floor() as isize,
        )
    }

    /// The interpolated value at `p` and its gradient (per metre); 0 and no slope outside.
    pub fn value_and_gradient(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        // Cell centres sit at half cells: interpolate between the four around p.
        let gx = (p[0] - self.origin_m[0]) / self.cell_m - 0.5;
        let gy = (p[1] - self.origin_m[1]) / self.cell_m - 0.5;
        if !(gx.is_finite() && gy.is_finite()) {
            return (0.0, [0.0; 2]);
        }
        let (x0, y0) = (gx.floor(), gy.floor());
        let (fx, fy) = (gx - x0, gy - y0);
        let (x0, y0) = (x0 as isize, y0 as isize);
        let v00 = self.cell_value(x0, y0);
        let v10 = self.cell_value(x0 + 1, y0);
        let v01 = self.cell_value(x0, y0 + 1);
        let v11 = self.cell_value(x0 + 1, y0 + 1);
        let value = (v00 * (1.0 - fx) + v10 * fx) * (1.0 - fy) + (v01 * (1.0 - fx) + v11 * fx) * fy;
        let dx = ((v10 - v00) * (1.0 - fy) + (v11 - v01) * fy) / self.cell_m;
        let dy = ((v01 - v00) * (1.0 - fx) + (v11 - v10) * fx) / self.cell_m;
        (value, [dx, dy])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_peaks_at_its_points_and_vanishes_past_the_cutoff() {
        let field = LikelihoodField::of_points(&[[1.0, 2.0]], 0.05, 0.1);
        let (at, slope) = field.value_and_gradient([1.0, 2.0]);
        assert!(at > 0.9, "{at}");
        assert!(slope[0].abs() < 1.0 && slope[1].abs() < 1.0, "{slope:?}");
        assert_eq!(field.value_and_gradient([1.5, 2.0]).0, 0.0);
        assert_eq!(field.value_and_gradient([-50.0, 2.0]).0, 0.0);
        // The slope points back to the point.
        let (_, slope) = field.value_and_gradient([1.1, 2.0]);
        assert!(slope[0] < 0.0, "{slope:?}");
    }

    #[test]
    fn no_points_give_an_empty_field() {
        let field = LikelihoodField::of_points(&[[f64::NAN, 0.0]], 0.05, 0.1);
        assert_eq!(field.value_and_gradient([0.0, 0.0]), (0.0, [0.0; 2]));
        assert_eq!(field.cell_value(0, 0), 0.0);
    }
}
