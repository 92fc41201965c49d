//! Revisits: which cells a scan may rewrite in a window whose grid was dropped and is being
//! mapped again from empty cells.
//!
//! The skeleton stored there was thinned from the old grid; the new grid starts unknown and
//! fills in scan by scan. Thinning a part seen only partly (a wedge of a corridor seen by grazing
//! beams) gives that part's skeleton, not the corridor's, so replacing the old skeleton with it
//! would cut the corridor (or, kept beside the old one, lay it twice). Whether a cell is on the
//! skeleton depends on the free space out to about its clearance, and a skeleton retracts from
//! a frontier by about as much again, so in such windows a scan rewrites a cell only when the
//! nearest frontier of the new free space (unknown cells next to free ones, not next to a wall,
//! so the gaps between a grazed wall's hits do not count) is farther than twice the cell's
//! clearance plus `revisit_distrust_m`. Elsewhere the old skeleton stands until the new grid has
//! seen enough around it.

use crate::grid::{CellRect, LocalRaster};
use crate::thinning::BitGrid;
use crate::topology::ClearanceMap;

/// Sets the cells of `rect` (clipped to `raster`) in `grid`, which covers `raster` in image order.
pub(crate) fn fill_rect(grid: &mut BitGrid, raster: CellRect, rect: CellRect) {
    let (x0, x1) = (rect.min.x.max(raster.min.x), rect.max.x.min(raster.max.x));
    let (y0, y1) = (rect.min.y.max(raster.min.y), rect.max.y.min(raster.max.y));
    if x0 > x1 || y0 > y1 {
        return;
    }
    let (c0, c1) = ((x0 - raster.min.x) as usize, (x1 - raster.min.x) as usize);
    for y in y0..=y1 {
        let words = grid.row_words_mut((raster.max.y - y) as usize);
        for (w, word) in words.iter_mut().enumerate().take(c1 / 64 + 1).skip(c0 / 64) {
            let lo = (c0.max(64 * w) - 64 * w) as u32;
            let hi = (c1.min(64 * w + 63) - 64 * w) as u32;
            *word |= (u64::MAX >> (63 - hi)) & (u64::MAX << lo);
        }
    }
}

/// Grows the set cells of `grid` by `steps` 8-neighbour dilations, a word at a time.
pub(crate) fn dilate(grid: &mut BitGrid, steps: usize) {
    let (width, height, words) = (grid.width(), grid.height(), grid.words_per_row());
    if width == 0 || height == 0 {
        return;
    }
    let last_mask = if width % 64 == 0 {
        u64::MAX
    } else {
        (1u64 << (width % 64)) - 1
    };
    let mut across = vec![0u64; words * height];
    for _ in 0..steps {
        for row in 0..height {
            let x = grid.row_words(row);
            for w in 0..words {
                let from_left = if w > 0 { x[w - 1] >> 63 } else { 0 };
                let from_right = if w + 1 < words { x[w + 1] << 63 } else { 0 };
                let mut v = x[w] | (x[w] << 1) | from_left | (x[w] >> 1) | from_right;
                if w + 1 == words {
                    v &= last_mask;
                }
                across[row * words + w] = v;
            }
        }
        for row in 0..height {
            let out = grid.row_words_mut(row);
            for (w, word) in out.iter_mut().enumerate() {
                let mut v = across[row * words + w];
                if row > 0 {
                    v |= across[(row - 1) * words + w];
                }
                if row + 1 < height {
                    v |= across[(row + 1) * words + w];
                }
                *word = v;
            }
        }
    }
}

/// Side of the squares a [`DiscUnion`] buckets its discs by, cells.
const DISC_BUCKET_CELLS: usize = 16;

/// A union of closed discs on a raster, bucketed so that a membership test looks only at the
/// discs that can reach the cell: a revisited region holds thousands of old skeleton cells, each
/// one's clearance disc, and a scan asks about hundreds of cells.
pub(crate) struct DiscUnion {
    columns: usize,
    rows: usize,
    buckets: Vec<Vec<(i64, i64, f64)>>,
    reach: f64,
    /// A disc with no bound (no wall in reach of its centre) covers everything.
    unbounded: bool,
}

impl DiscUnion {
    /// An empty union over a `width` × `height` raster.
    pub(crate) fn new(width: usize, height: usize) -> Self {
        let (columns, rows) = (
            width / DISC_BUCKET_CELLS + 1,
            height / DISC_BUCKET_CELLS + 1,
        );
        Self {
            columns,
            rows,
            buckets: vec![Vec::new(); columns * rows],
            reach: 0.0,
            unbounded: false,
        }
    }

    /// Adds the disc of `radius` cells (infinite: the whole plane) centred on a raster cell.
    pub(crate) fn add(&mut self, col: usize, row: usize, radius: f64) {
        if radius.is_infinite() {
            self.unbounded = true;
            return;
        }
        self.reach = self.reach.max(radius);
        let bucket = (row / DISC_BUCKET_CELLS).min(self.rows - 1) * self.columns
            + (col / DISC_BUCKET_CELLS).min(self.columns - 1);
        self.buckets[bucket].push((col as i64, row as i64, radius * radius));
    }

    /// Whether a disc holds the cell (`col`, `row`).
    pub(crate) fn contains(&self, col: usize, row: usize) -> bool {
        if self.unbounded {
            return true;
        }
        // A centre within `reach` of the cell lies at most this many buckets away.
        let span = (self.reach.max(0.0).ceil() as usize).div_ceil(DISC_BUCKET_CELLS);
        let (bx, by) = (
            (col / DISC_BUCKET_CELLS).min(self.columns - 1),
            (row / DISC_BUCKET_CELLS).min(self.rows - 1),
        );
        let (x, y) = (col as i64, row as i64);
        (by.saturating_sub(span)..=(by + span).min(self.rows - 1)).any(|j| {
            (bx.saturating_sub(span)..=(bx + span).min(self.columns - 1)).any(|i| {
                self.buckets[j * self.columns + i]
                    .iter()
                    .any(|&(qx, qy, r2)| {
                        let (dx, dy) = ((x - qx) as f64, (y - qy) as f64);
                        dx * dx + dy * dy <= r2
                    })
            })
        })
    }
}

/// Clears from `replace` the cells of `candidates` a scan may not rewrite in a revisited
/// window: those whose nearest frontier lies within twice their clearance (`clearance`, to
/// occupied cells) plus `slack_cells`. All grids cover `raster`'s cells.
pub(crate) fn distrust(
    raster: &LocalRaster,
    clearance: &ClearanceMap,
    slack_cells: f64,
    candidates: &BitGrid,
    replace: &mut BitGrid,
) {
    let mut walls = raster.occupied.clone();
    dilate(&mut walls, 2);
    let mut near_free = raster.free.clone();
    dilate(&mut near_free, 1);
    let mut frontier = raster.unknown.clone();
    for row in 0..frontier.height() {
        let (w, f) = (walls.row_words(row), near_free.row_words(row));
        for ((word, &w), &f) in frontier.row_words_mut(row).iter_mut().zip(w).zip(f) {
            *word &= f & !w;
        }
    }
    if frontier.count_ones() == 0 {
        return;
    }
    let frontier = Frontier::new(frontier);
    for (col, row) in candidates.iter_ones() {
        let wall = clearance
            .distance_sq_cells(col, row)
            .map_or(f64::INFINITY, |b2| (b2 as f64).sqrt());
        if frontier.within(col, row, 2.0 * wall + slack_cells) {
            replace.set(col, row, false);
        }
    }
}

/// Frontier cells with a summed-area table of them, so "is a frontier cell within `reach` of
/// this cell?" is mostly two box counts: none in the square that holds the disc, or some in the
/// square the disc holds. Only in between are the cells looked at. A distance transform of the
/// frontier answers the same for every cell, which most scans of a revisit do not ask about.
struct Frontier {
    cells: BitGrid,
    /// `sums[(row + 1) * (width + 1) + col + 1]`: frontier cells in rows ..= row, columns ..= col.
    sums: Vec<u32>,
}

impl Frontier {
    fn new(cells: BitGrid) -> Self {
        let (width, height) = (cells.width(), cells.height());
        let mut sums = vec![0u32; (width + 1) * (height + 1)];
        for row in 0..height {
            let mut in_row = 0;
            for col in 0..width {
                in_row += u32::from(cells.get(col, row));
                sums[(row + 1) * (width + 1) + col + 1] =
                    sums[row * (width + 1) + col + 1] + in_row;
            }
        }
        Self { cells, sums }
    }

    /// Frontier cells in columns `c0..=c1`, rows `r0..=r1`, clipped to the raster.
    fn count(&self, col: usize, row: usize, half: usize) -> u32 {
        let (width, height) = (self.cells.width(), self.cells.height());
        let (c0, r0) = (col.saturating_sub(half), row.saturating_sub(half));
        let (c1, r1) = ((col + half).min(width - 1), (row + half).min(height - 1));
        let at = |r: usize, c: usize| self.sums[r * (width + 1) + c];
        at(r1 + 1, c1 + 1) + at(r0, c0) - at(r0, c1 + 1) - at(r1 + 1, c0)
    }

    /// Whether a frontier cell lies within `reach` cells of (`col`, `row`), by the test the
    /// distance to it is taken with: `sqrt(dx² + dy²) <= reach`.
    fn within(&self, col: usize, row: usize, reach: f64) -> bool {
        let holds = |d2: usize| (d2 as f64).sqrt() <= reach;
        if reach.is_infinite() {
            return self.count(col, row, usize::MAX / 4) > 0;
        }
        if reach < 0.0 {
            return false;
        }
        let outer = reach.floor() as usize + 1;
        if self.count(col, row, outer) == 0 {
            return false;
        }
        // The largest square every cell of which is within reach.
        let mut inner = (reach / std::f64::consts::SQRT_2).floor() as usize;
        while inner > 0 && !holds(2 * inner * inner) {
            inner -= 1;
        }
        while holds(2 * (inner + 1) * (inner + 1)) {
            inner += 1;
        }
        if self.count(col, row, inner) > 0 {
            return true;
        }
        let (width, height) = (self.cells.width(), self.cells.height());
        let (c0, r0) = (col.saturating_sub(outer), row.saturating_sub(outer));
        let (c1, r1) = ((col + outer).min(width - 1), (row + outer).min(height - 1));
        (r0..=r1).any(|r| {
            (c0..=c1).any(|c| {
                let (dx, dy) = (c.abs_diff(col), r.abs_diff(row));
                self.cells.get(c, r) && holds(dx * dx + dy * dy)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The frontier test answers as the distance transform of the frontier does.
        #[test]
        fn frontier_within_equals_the_distance_transform(
            set in prop::collection::vec((0..70usize, 0..50usize), 1..25),
            asks in prop::collection::vec(
                (0..70usize, 0..50usize, prop_oneof![9 => 0.0..60.0f64, 1 => Just(f64::INFINITY)]),
                1..40,
            ),
        ) {
            let mut cells = BitGrid::new(70, 50);
            for &(col, row) in &set {
                cells.set(col, row, true);
            }
            let edt = ClearanceMap::from_obstacles(&cells, 0.1);
            let frontier = Frontier::new(cells);
            for &(col, row, reach) in &asks {
                let expected = edt
                    .distance_sq_cells(col, row)
                    .is_some_and(|f2| (f2 as f64).sqrt() <= reach);
                prop_assert_eq!(frontier.within(col, row, reach), expected, "({}, {}) {}", col, row, reach);
            }
        }

        /// The bucketed union answers as the plain "any disc holds it" does.
        #[test]
        fn disc_union_equals_the_plain_test(
            discs in prop::collection::vec((0..120usize, 0..90usize, prop_oneof![9 => 0.0..40.0f64, 1 => Just(f64::INFINITY)]), 0..30),
            cells in prop::collection::vec((0..120usize, 0..90usize), 1..40),
        ) {
            let mut union = DiscUnion::new(120, 90);
            for &(col, row, radius) in &discs {
                union.add(col, row, radius);
            }
            for &(col, row) in &cells {
                let plain = discs.iter().any(|&(qc, qr, radius)| {
                    let (dx, dy) = (col as f64 - qc as f64, row as f64 - qr as f64);
                    dx * dx + dy * dy <= radius * radius
                });
                prop_assert_eq!(union.contains(col, row), plain, "({}, {})", col, row);
            }
        }
    }

    #[test]
    fn dilation_grows_by_one_cell_a_step_across_words() {
        let mut grid = BitGrid::from_fn(130, 5, |c, r| c == 63 && r == 2);
        dilate(&mut grid, 1);
        let expected = BitGrid::from_fn(130, 5, |c, r| {
            (62..=64).contains(&c) && (1..=3).contains(&r)
        });
        assert_eq!(grid, expected);
        let mut edge = BitGrid::from_fn(130, 3, |c, _| c == 129);
        dilate(&mut edge, 2);
        assert_eq!(edge, BitGrid::from_fn(130, 3, |c, _| c >= 127));
    }
}
