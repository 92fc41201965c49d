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
    let to_frontier = ClearanceMap::from_obstacles(&frontier, raster.frame.resolution_m);
    for (col, row) in candidates.iter_ones() {
        let near = to_frontier.distance_sq_cells(col, row).is_some_and(|f2| {
            let wall = clearance
                .distance_sq_cells(col, row)
                .map_or(f64::INFINITY, |b2| (b2 as f64).sqrt());
            (f2 as f64).sqrt() <= 2.0 * wall + slack_cells
        });
        if near {
            replace.set(col, row, false);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
