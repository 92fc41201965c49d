//! Fast Zhang-Suen: whole words at a time, revisiting only the words that can still change.

use super::row_spans::RowSpans;
use super::word_rule::removable;
use super::BitGrid;

/// Thins the set cells of `grid` to a skeleton; the same result as
/// [`thin_reference`](super::thin_reference), cell for cell.
pub fn thin(grid: &BitGrid) -> BitGrid {
    let mut skeleton = grid.clone();
    Thinner::default().thin_in_place(&mut skeleton);
    skeleton
}

/// Zhang-Suen thinning with its scratch buffers kept between calls, for thinning a local map on
/// every scan without allocating.
///
/// Each step evaluates [`removable`] on whole words and clears the removed cells only after the
/// whole step is evaluated, as the paper's steps require. A cell's verdict in a step depends only
/// on its 3 × 3 neighbourhood, so a word needs evaluating again only if cells were removed in or
/// next to it since the last step of the same kind, that is in the previous two steps. Those
/// words are tracked as [`RowSpans`]s; thinning ends when two steps in a row remove nothing (the
/// grid is then stable under both steps, as the paper's stopping rule requires).
#[derive(Clone, Debug, Default)]
pub struct Thinner {
    /// The grid with a zero word either side of each row and a zero row above and below, so
    /// every word has eight neighbour words and cells outside the grid read as not free.
    cells: Vec<u64>,
    /// Words per padded row: the grid's words per row + 2.
    stride: usize,
    words_per_row: usize,
    height: usize,
    /// The words that lost cells in each of the last two steps (which is the newer alternates).
    changed: [RowSpans; 2],
    /// The words to evaluate in the current step.
    dirty: RowSpans,
    /// The removed cells of the last two rows evaluated, by row parity, word by word: a row's
    /// removals are applied once the row below has been evaluated against the old cells.
    pending: [Vec<u64>; 2],
}

impl Thinner {
    pub fn new() -> Self {
        Self::default()
    }

    /// Thins `grid` in place; the same result as [`thin`].
    pub fn thin_in_place(&mut self, grid: &mut BitGrid) {
        if grid.width() == 0 || grid.height() == 0 {
            return;
        }
        self.load(grid);
        // Every word is unevaluated under both steps: mark all as changed twice.
        for mask in &mut self.changed {
            mask.reset(self.height, self.words_per_row, true);
        }
        let mut newest = 1;
        let mut newest_removed = true;
        let mut step_two = false;
        loop {
            let older = 1 - newest;
            self.dirty.dilate_union(&self.changed[0], &self.changed[1]);
            self.changed[older].reset(self.height, self.words_per_row, false);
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

    /// Copies `grid` into the padded buffer.
    fn load(&mut self, grid: &BitGrid) {
        self.words_per_row = grid.words_per_row();
        self.height = grid.height();
        self.stride = self.words_per_row + 2;
        self.cells.clear();
        self.cells.resize(self.stride * (self.height + 2), 0);
        for row in 0..self.height {
            let start = (row + 1) * self.stride + 1;
            self.cells[start..start + self.words_per_row].copy_from_slice(grid.row_words(row));
        }
        for pending in &mut self.pending {
            pending.clear();
            pending.resize(self.words_per_row, 0);
        }
    }

    /// Copies the padded buffer back into `grid`.
    fn store(&self, grid: &mut BitGrid) {
        for row in 0..self.height {
            let start = (row + 1) * self.stride + 1;
            grid.row_words_mut(row)
                .copy_from_slice(&self.cells[start..start + self.words_per_row]);
        }
    }

    /// One Zhang-Suen step over the dirty words, recording each row's removals in
    /// `changed[out]`; whether any cell was removed.
    fn step<const STEP_TWO: bool>(&mut self, out: usize) -> bool {
        let stride = self.stride;
        let mut removed_any = false;
        for row in 0..self.height {
            let words = self.dirty.get(row);
            let removed = if words.is_empty() {
                0..0
            } else {
                // Padded row `row + 1` holds grid row `row`; grid word w is padded word w + 1,
                // so the triple around grid word w starts at padded word w.
                let base = (row + 1) * stride;
                let (lo, n) = (words.start, words.len());
                let above = &self.cells[base - stride + lo..base - stride + lo + n + 2];
                let centre = &self.cells[base + lo..base + lo + n + 2];
                let below = &self.cells[base + stride + lo..base + stride + lo + n + 2];
                let pending = &mut self.pending[row % 2][words];
                for (i, out) in pending.iter_mut().enumerate() {
                    *out = removable::<STEP_TWO>(
                        [above[i], above[i + 1], above[i + 2]],
                        [centre[i], centre[i + 1], centre[i + 2]],
                        [below[i], below[i + 1], below[i + 2]],
                    );
                }
                match pending.iter().position(|&w| w != 0) {
                    Some(first) => {
                        let last = pending.iter().rposition(|&w| w != 0).unwrap_or(first);
                        lo + first..lo + last + 1
                    }
                    None => 0..0,
                }
            };
            removed_any |= !removed.is_empty();
            self.changed[out].set(row, removed);
            if row > 0 {
                self.apply(row - 1, out);
            }
        }
        self.apply(self.height - 1, out);
        removed_any
    }

    /// Clears the cells of `row` removed in the current step.
    fn apply(&mut self, row: usize, out: usize) {
        let words = self.changed[out].get(row);
        let start = (row + 1) * self.stride + 1;
        let cells = &mut self.cells[start + words.start..start + words.end];
        for (cell, &removed) in cells.iter_mut().zip(&self.pending[row % 2][words]) {
            *cell &= !removed;
        }
    }
}
