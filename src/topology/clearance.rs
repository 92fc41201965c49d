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
/// at most [`crate::io::MAX_RASTER_CELLS`] cells.
const NO_OBSTACLE: u64 = u64::MAX;

impl ClearanceMap {
    /// The distance transform of `obstacles` on cells of `resolution_m` metres.
    pub fn from_obstacles(obstacles: &BitGrid, resolution_m: f64) -> Self {
        let (width, height) = (obstacles.width(), obstacles.height());
        let mut distance_sq_cells = vec![NO_OBSTACLE; width * height];
        for row in 0..height {
            for col in 0..width {
                if obstacles.get(col, row) {
                    distance_sq_cells[row * width + col] = 0;
                }
            }
        }
        let mut envelope = Envelope::with_capacity(width.max(height));
        let mut line = vec![NO_OBSTACLE; height];
        for col in 0..width {
            for (row, value) in line.iter_mut().enumerate() {
                *value = distance_sq_cells[row * width + col];
            }
            envelope.transform(&mut line);
            for (row, &value) in line.iter().enumerate() {
                distance_sq_cells[row * width + col] = value;
            }
        }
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

/// Scratch space for the 1-D transform: the parabolas of the lower envelope and where each one
/// starts to be the lowest.
struct Envelope {
    sites: Vec<usize>,
    starts: Vec<f64>,
    out: Vec<u64>,
}

impl Envelope {
    fn with_capacity(n: usize) -> Self {
        Self {
            sites: Vec::with_capacity(n),
            starts: Vec::with_capacity(n + 1),
            out: Vec::with_capacity(n),
        }
    }

    /// Replaces `f` by `d(q) = min over p of (q − p)² + f(p)`; entries equal to `NO_OBSTACLE`
    /// are not sites (an infinite parabola never lies on the envelope).
    fn transform(&mut self, f: &mut [u64]) {
        self.sites.clear();
        self.starts.clear();
        // Where the parabola rooted at q overtakes the one rooted at p (p < q).
        let crossing = |f: &[u64], p: usize, q: usize| {
            let (fp, fq) = (f[p] as f64, f[q] as f64);
            let (p, q) = (p as f64, q as f64);
            ((fq + q * q) - (fp + p * p)) / (2.0 * (q - p))
        };
        for q in 0..f.len() {
            if f[q] == NO_OBSTACLE {
                continue;
            }
            while let Some(&p) = self.sites.last() {
                let s = crossing(f, p, q);
                if self.starts.last().is_some_and(|&start| s <= start) {
                    self.sites.pop();
                    self.starts.pop();
                } else {
                    self.starts.push(s);
                    break;
                }
            }
            if self.sites.is_empty() {
                self.starts.push(f64::NEG_INFINITY);
            }
            self.sites.push(q);
        }
        if self.sites.is_empty() {
            return;
        }
        self.out.clear();
        let mut k = 0;
        for q in 0..f.len() {
            while k + 1 < self.sites.len() && self.starts[k + 1] < q as f64 {
                k += 1;
            }
            let p = self.sites[k];
            let dq = q.abs_diff(p) as u64;
            self.out.push(dq * dq + f[p]);
        }
        f.copy_from_slice(&self.out);
    }
}
