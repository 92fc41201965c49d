//! Fast Zhang-Suen: whole words at a time, revisiting only the words that can still change.

use super::strip_kernel::StripKernel;
use super::strip_spans::StripSpans;
use super::BitGrid;

/// Thins the set cells of `grid` to a skeleton; the same result as
/// [`thin_reference`](super::thin_reference), cell for cell.
pub fn thin(grid: &BitGrid) -> BitGrid {
    let mut skeleton = grid.clone();
    Thinner::new().thin_in_place(&mut skeleton);
    skeleton
}

/// Zhang-Suen thinning with its scratch buffers kept between calls, for thinning a local map on
/// every scan: it allocates only when a grid is larger than any it thinned before.
///
/// The grid is held strip by strip: a strip is the words with the same index in every row, a
/// band 64 cells wide, stored top to bottom. Along a strip, the rows above and below a word are
/// its neighbours in memory, so a stretch of a strip is evaluated as one vector loop even on a
/// grid only a few words wide (a 200 × 200 local map has 4 strips of 200 words).
///
/// Each step evaluates the removal rule (the conditions as word-wide boolean algebra, explained
/// in `word_rule.rs`) on whole words, and clears the removed cells only after the strip to the
/// right has been evaluated against the old cells, so every cell sees the grid as it was when the
/// step began, as the paper's steps require. A cell's verdict in a step depends only on its 3 × 3
/// neighbourhood, so a word needs evaluating again only if cells were removed in or next to it
/// since the last step of the same kind, that is in the previous two steps; those rows are
/// tracked as one range of rows a strip (`StripSpans`). Thinning ends when two steps in a row
/// remove nothing: the grid is then stable under both steps, the paper's stopping rule.
#[derive(Clone, Debug)]
pub struct Thinner {
    /// The grid strip after strip, with a zero strip either side and a zero word above and below
    /// each strip, so every word has eight neighbour words and cells outside read as not free.
    cells: Vec<u64>,
    /// Words per padded strip: the grid's height + 2.
    stride: usize,
    strips: usize,
    height: usize,
    /// The rows that lost cells in each of the last two steps (which one is newer alternates).
    changed: [StripSpans; 2],
    /// The rows to evaluate in the current step.
    dirty: StripSpans,
    /// The removed cells of the last two strips evaluated, by strip parity, row by row.
    pending: [Vec<u64>; 2],
    kernel: StripKernel,
}

impl Thinner {
    pub fn new() -> Self {
        Self {
            cells: Vec::new(),
            stride: 0,
            strips: 0,
            height: 0,
            changed: Default::default(),
            dirty: StripSpans::default(),
            pending: Default::default(),
            kernel: StripKernel::detect(),
        }
    }

    /// Thins `grid` in place; the same result as [`thin`].
    pub fn thin_in_place(&mut self, grid: &mut BitGrid) {
        if grid.width() == 0 || grid.height() == 0 {
            return;
        }
        self.load(grid);
        // No word has been evaluated under either step: every row counts as changed twice.
        for spans in &mut self.changed {
            spans.reset(self.strips, self.height, true);
        }
        let mut newest = 1;
        let mut newest_removed = true;
        let mut step_two = false;
        loop {
            let older = 1 - newest;
            self.dirty.dilate_union(&self.changed[0], &self.changed[1]);
            self.changed[older].reset(self.strips, self.height, false);
            let removed = if step_two {
                self.step::<true>(older)
            } else {
                self.step::<false>(older)
            };
            if !removed && !newest_removed {
                break;
            }
            newest = older;
            newest_removed = removed;
            step_two = !step_two;
        }
        self.store(grid);
    }

    /// Copies `grid` into the padded strips.
    fn load(&mut self, grid: &BitGrid) {
        self.strips = grid.words_per_row();
        self.height = grid.height();
        self.stride = self.height + 2;
        self.cells.clear();
        self.cells.resize(self.stride * (self.strips + 2), 0);
        for row in 0..self.height {
            for (strip, &word) in grid.row_words(row).iter().enumerate() {
                self.cells[(strip + 1) * self.stride + row + 1] = word;
            }
        }
        for pending in &mut self.pending {
            pending.clear();
            pending.resize(self.height, 0);
        }
    }

    /// Copies the padded strips back into `grid`.
    fn store(&self, grid: &mut BitGrid) {
        for row in 0..self.height {
            for (strip, word) in grid.row_words_mut(row).iter_mut().enumerate() {
                *word = self.cells[(strip + 1) * self.stride + row + 1];
            }
        }
    }

    /// One Zhang-Suen step over the dirty rows, recording each strip's removals in
    /// `changed[out]`; whether any cell was removed.
    fn step<const STEP_TWO: bool>(&mut self, out: usize) -> bool {
        let stride = self.stride;
        let mut removed_any = false;
        for strip in 0..self.strips {
            let rows = self.dirty.get(strip);
            let removed = if rows.is_empty() {
                0..0
            } else {
                // Padded strip `strip + 1` holds grid strip `strip`, and padded word r + 1 of it
                // grid row r: the rows lo - 1 ..= hi of the grid are padded words lo .. hi + 2.
                let (lo, n) = (rows.start, rows.len());
                let at = |padded_strip: usize| padded_strip * stride + lo;
                let west = &self.cells[at(strip)..at(strip) + n + 2];
                let centre = &self.cells[at(strip + 1)..at(strip + 1) + n + 2];
                let east = &self.cells[at(strip + 2)..at(strip + 2) + n + 2];
                let pending = &mut self.pending[strip % 2][rows];
                self.kernel.run::<STEP_TWO>(west, centre, east, pending);
                match pending.iter().position(|&w| w != 0) {
                    Some(first) => {
                        let last = pending.iter().rposition(|&w| w != 0).unwrap_or(first);
                        lo + first..lo + last + 1
                    }
                    None => 0..0,
                }
            };
            removed_any |= !removed.is_empty();
            self.changed[out].set(strip, removed);
            // The strip to the left has served as this one's west neighbour: clear its cells.
            if strip > 0 {
                self.apply(strip - 1, out);
            }
        }
        self.apply(self.strips - 1, out);
        removed_any
    }

    /// Clears the cells of `strip` removed in the current step.
    fn apply(&mut self, strip: usize, out: usize) {
        let rows = self.changed[out].get(strip);
        let start = (strip + 1) * self.stride + 1;
        let cells = &mut self.cells[start + rows.start..start + rows.end];
        for (cell, &removed) in cells.iter_mut().zip(&self.pending[strip % 2][rows]) {
            *cell &= !removed;
        }
    }
}

impl Default for Thinner {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thinning::thin_reference;

    #[test]
    fn degenerate_grids_pass_through() {
        for (w, h) in [(0, 0), (0, 3), (3, 0)] {
            let grid = BitGrid::new(w, h);
            assert_eq!(thin(&grid), grid);
        }
        let single = BitGrid::from_ascii("o", "o");
        assert_eq!(thin(&single), single);
    }

    #[test]
    fn full_grids_at_word_boundaries_match_the_reference() {
        // Free cells touching the grid's edge see the outside as not free.
        for width in [1, 2, 63, 64, 65, 128, 129] {
            for height in [1, 2, 3, 7] {
                let full = BitGrid::from_fn(width, height, |_, _| true);
                assert_eq!(thin(&full), thin_reference(&full), "{width} x {height}");
            }
        }
    }
}
