//! A likelihood field (Thrun et al., *Probabilistic Robotics* §6.4): over a grid, how likely a
//! laser return is at each point, given the returns already mapped. A scan is scored by summing
//! the field at its points; the field's smooth slopes are what a Gauss-Newton step climbs.

/// The field of a set of points: each cell holds exp(−d² / 2σ²), d the distance from the cell's
/// centre to the nearest point, and 0 beyond 3σ. Read between cell centres by bilinear
/// interpolation, so the value is continuous and has a gradient everywhere.
#[derive(Clone, Debug, PartialEq)]
pub struct LikelihoodField {
    /// The corner of cell (0, 0) with the smallest coordinates, metres.
    origin_m: [f64; 2],
    cell_m: f64,
    width: usize,
    height: usize,
    /// Row-major from `origin_m`, x fastest.
    values: Vec<f32>,
}

/// Points farther than this many σ add nothing to a cell (exp(−4.5) = 1 %).
const CUTOFF_SIGMAS: f64 = 3.0;

impl LikelihoodField {
    /// The field of `points_m` with cells of `cell_m` and spread `sigma_m`, over the points'
    /// bounding box grown by the cutoff. No points give an empty field, 0 everywhere.
    pub fn of_points(points_m: &[[f64; 2]], cell_m: f64, sigma_m: f64) -> Self {
        let reach_m = CUTOFF_SIGMAS * sigma_m;
        let finite = points_m
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite());
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in finite.clone() {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if lo[0] > hi[0] {
            return Self {
                origin_m: [0.0; 2],
                cell_m,
                width: 0,
                height: 0,
                values: Vec::new(),
            };
        }
        // Whole cells from a multiple of the cell size, so two fields of the same points agree
        // cell for cell whatever else they hold.
        let origin_m = [
            ((lo[0] - reach_m) / cell_m).floor() * cell_m,
            ((lo[1] - reach_m) / cell_m).floor() * cell_m,
        ];
        let width = ((hi[0] + reach_m - origin_m[0]) / cell_m).ceil() as usize + 1;
        let height = ((hi[1] + reach_m - origin_m[1]) / cell_m).ceil() as usize + 1;
        let mut field = Self {
            origin_m,
            cell_m,
            width,
            height,
            values: vec![0.0; width * height],
        };
        let reach_cells = (reach_m / cell_m).ceil() as isize;
        let inv_two_sigma2 = 1.0 / (2.0 * sigma_m * sigma_m);
        for p in finite {
            let cx = ((p[0] - origin_m[0]) / cell_m) as isize;
            let cy = ((p[1] - origin_m[1]) / cell_m) as isize;
            let y_range = (cy - reach_cells).max(0)..=(cy + reach_cells).min(height as isize - 1);
            for iy in y_range {
                let dy = origin_m[1] + (iy as f64 + 0.5) * cell_m - p[1];
                let row = iy as usize * width;
                let x_range =
                    (cx - reach_cells).max(0)..=(cx + reach_cells).min(width as isize - 1);
                for ix in x_range {
                    let dx = origin_m[0] + (ix as f64 + 0.5) * cell_m - p[0];
                    let d2 = dx * dx + dy * dy;
                    if d2 > reach_m * reach_m {
                        continue;
                    }
                    let v = (-d2 * inv_two_sigma2).exp() as f32;
                    let cell = &mut field.values[row + ix as usize];
                    if v > *cell {
                        *cell = v;
                    }
                }
            }
        }
        field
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
