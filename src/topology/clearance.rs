//! Clearance: the exact Euclidean distance from every cell to the nearest obstacle cell.

use crate::thinning::BitGrid;

/// Squared distances (in cells²) from each cell's centre to the nearest obstacle cell's centre,
/// in image order, computed by the separable exact transform of Felzenszwalb and Huttenlocher
/// ("Distance transforms of sampled functions", 2012): a lower envelope of parabolas per column,
/// then per row. Integer results, so they compare exactly with a brute-force oracle.
///
/// The caller decides what an obstacle is (occupied cells; unknown space is not an obstacle, as
/// the GUIDE defines clearance). Cells outside the raster are not obstacles either: a map's
/// border is not a wall unless the map says so. An obstacle cell has clearance 0; a raster with
/// no obstacle at all has infinite clearance everywhere.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceMap {
    width: usize,
    height: usize,
    resolution_m: f64,
    distance_sq_cells: Vec<u64>,
}

/// Marks "no obstacle in this line or anywhere": larger than any squared distance in a raster of
/// at most [`crate::geom::MAX_RASTER_CELLS`] cells.
const NO_OBSTACLE: u64 = u64::MAX;
/// The same for the first pass's distances in rows, which saturate below it.
const NO_OBSTACLE_ROWS: u32 = u32::MAX;

impl ClearanceMap {
    /// The distance transform of `obstacles` on cells of `resolution_m` metres.
    pub fn from_obstacles(obstacles: &BitGrid, resolution_m: f64) -> Self {
        let (width, height) = (obstacles.width(), obstacles.height());
        // Pass 2, per row: the lower envelope of the parabolas rooted at each column.
        let mut distance_sq_cells: Vec<u64> = column_distances(obstacles)
            .iter()
            .map(|&d| squared(d))
            .collect();
        let mut envelope = Envelope::with_capacity(width);
        for row in distance_sq_cells.chunks_exact_mut(width.max(1)) {
            envelope.transform(row);
        }
        Self {
            width,
            height,
            resolution_m,
            distance_sq_cells,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// Squared distance in cells² from (`col`, `row`) to the nearest obstacle, `None` when the
    /// raster has no obstacle or the cell lies outside it.
    pub fn distance_sq_cells(&self, col: usize, row: usize) -> Option<u64> {
        if col >= self.width {
            return None;
        }
        let value = *self.distance_sq_cells.get(row * self.width + col)?;
        (value != NO_OBSTACLE).then_some(value)
    }

    /// Clearance of (`col`, `row`) in metres: infinite when the raster has no obstacle, NaN for a
    /// cell outside the raster.
    pub fn clearance_m(&self, col: usize, row: usize) -> f64 {
        if col >= self.width || row >= self.height {
            return f64::NAN;
        }
        self.distance_sq_cells(col, row)
            .map_or(f64::INFINITY, |d| (d as f64).sqrt() * self.resolution_m)
    }
}

/// Pass 1, per column but swept row by row (contiguous, so it vectorises): each cell's distance
/// to the nearest obstacle in its own column, from above and then from below, in image order.
fn column_distances(obstacles: &BitGrid) -> Vec<u32> {
    let (width, height) = (obstacles.width(), obstacles.height());
    let mut vertical = vec![NO_OBSTACLE_ROWS; width * height];
    for row in 0..height {
        if row > 0 {
            let (upper, lower) = vertical.split_at_mut(row * width);
            for (below, &above) in lower[..width].iter_mut().zip(&upper[(row - 1) * width..]) {
                *below = above.saturating_add(1);
            }
        }
        // Obstacles are few: visit their set bits rather than test every cell.
        for col in obstacles.ones_in_span(row, 0, width) {
            vertical[row * width + col] = 0;
        }
    }
    for row in (0..height.saturating_sub(1)).rev() {
        let (upper, lower) = vertical.split_at_mut((row + 1) * width);
        for (above, &below) in upper[row * width..].iter_mut().zip(&lower[..width]) {
            *above = (*above).min(below.saturating_add(1));
        }
    }
    vertical
}

/// A column distance squared, `NO_OBSTACLE` where its column has none.
fn squared(d: u32) -> u64 {
    match d {
        NO_OBSTACLE_ROWS => NO_OBSTACLE,
        d => u64::from(d) * u64::from(d),
    }
}

/// [`ClearanceMap`]'s first pass alone, its second done for each cell read: a row scanned
/// outward from the cell until the columns left cannot be nearer. Where only a few cells are
/// read (the skeleton's, a small share of the region a scan thins), that costs far less than
/// the envelope of every row. It reads the same squared distances as [`ClearanceMap`].
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnClearance {
    width: usize,
    height: usize,
    vertical: Vec<u32>,
}

impl ColumnClearance {
    pub fn from_obstacles(obstacles: &BitGrid) -> Self {
        Self {
            width: obstacles.width(),
            height: obstacles.height(),
            vertical: column_distances(obstacles),
        }
    }

    /// As [`ClearanceMap::distance_sq_cells`].
    pub fn distance_sq_cells(&self, col: usize, row: usize) -> Option<u64> {
        if col >= self.width || row >= self.height {
            return None;
        }
        let line = &self.vertical[row * self.width..(row + 1) * self.width];
        let mut best = NO_OBSTACLE;
        for d in 0..self.width {
            let dd = (d as u64) * (d as u64);
            if dd >= best {
                break;
            }
            let left = col.checked_sub(d).map(|c| line[c]);
            let right = line.get(col + d).copied();
            if left.is_none() && right.is_none() {
                break;
            }
            for v in left.into_iter().chain(right).map(squared) {
                if v != NO_OBSTACLE {
                    best = best.min(dd + v);
                }
            }
        }
        (best != NO_OBSTACLE).then_some(best)
    }
}

/// Scratch space for the 1-D transform: the parabolas of the lower envelope and where each one
/// starts to be the lowest, as an exact fraction (integer arithmetic: no division, no rounding).
struct Envelope {
    sites: Vec<usize>,
    starts: Vec<Crossing>,
    out: Vec<u64>,
}

/// The abscissa `numerator / denominator` (denominator > 0), or −∞ when the denominator is 0.
#[derive(Clone, Copy)]
struct Crossing {
    numerator: i64,
    denominator: i64,
}

impl Crossing {
    const NEG_INFINITY: Self = Self {
        numerator: -1,
        denominator: 0,
    };

    /// Where the parabola rooted at q overtakes the one rooted at p (p < q):
    /// ((f(q) + q²) − (f(p) + p²)) / 2(q − p).
    fn between(f: &[u64], p: usize, q: usize) -> Self {
        // f ≤ 2·10¹⁶ and x² ≤ 10¹⁶ in a raster of at most 10⁸ cells: all fit in i64.
        let lift = |x: usize| f[x] as i64 + (x as i64) * (x as i64);
        Self {
            numerator: lift(q) - lift(p),
            denominator: 2 * (q - p) as i64,
        }
    }

    fn at_or_before(self, other: Self) -> bool {
        if other.denominator == 0 {
            return false;
        }
        // The products overflow i64 only on rasters over 2²⁰ cells long: widen there.
        match (
            self.numerator.checked_mul(other.denominator),
            other.numerator.checked_mul(self.denominator),
        ) {
            (Some(a), Some(b)) => a <= b,
            _ => {
                i128::from(self.numerator) * i128::from(other.denominator)
                    <= i128::from(other.numerator) * i128::from(self.denominator)
            }
        }
    }

    fn before(self, x: usize) -> bool {
        // x < 10⁸ and the denominator < 2·10⁸: the product fits in i64.
        self.denominator == 0 || self.numerator < x as i64 * self.denominator
    }
}

impl Envelope {
    fn with_capacity(n: usize) -> Self {
        Self {
            sites: Vec::with_capacity(n),
            starts: Vec::with_capacity(n),
            out: Vec::with_capacity(n),
        }
    }

    /// Replaces `f` by `d(q) = min over p of (q − p)² + f(p)`; entries equal to `NO_OBSTACLE`
    /// are not sites (an infinite parabola never lies on the envelope).
    fn transform(&mut self, f: &mut [u64]) {
        self.sites.clear();
        self.starts.clear();
        for q in 0..f.len() {
            if f[q] == NO_OBSTACLE {
                continue;
            }
            let mut start = Crossing::NEG_INFINITY;
            while let (Some(&p), Some(&p_start)) = (self.sites.last(), self.starts.last()) {
                start = Crossing::between(f, p, q);
                if start.at_or_before(p_start) {
                    self.sites.pop();
                    self.starts.pop();
                    start = Crossing::NEG_INFINITY;
                } else {
                    break;
                }
            }
            self.sites.push(q);
            self.starts.push(start);
        }
        if self.sites.is_empty() {
            return;
        }
        self.out.clear();
        let mut k = 0;
        for q in 0..f.len() {
            while k + 1 < self.sites.len() && self.starts[k + 1].before(q) {
                k += 1;
            }
            let p = self.sites[k];
            let dq = q.abs_diff(p) as u64;
            self.out.push(dq * dq + f[p]);
        }
        f.copy_from_slice(&self.out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_compare_exactly_beyond_i64_products() {
        // 10¹⁶ · 2·10⁸ overflows i64; the comparison must still be exact.
        let big = |numerator: i64, denominator: i64| Crossing {
            numerator,
            denominator,
        };
        let a = big(10_000_000_000_000_000, 200_000_000);
        let b = big(10_000_000_000_000_001, 200_000_000);
        assert!(a.at_or_before(b) && !b.at_or_before(a) && a.at_or_before(a));
        assert!(!a.at_or_before(Crossing::NEG_INFINITY));
        assert!(Crossing::NEG_INFINITY.before(0) && !a.before(50_000_000));
    }
}
