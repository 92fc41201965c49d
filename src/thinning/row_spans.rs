//! Per row, the range of words a thinning step touched or must revisit.

use std::ops::Range;

/// For each row of a grid, one range of word indices (empty when the row is untouched).
///
/// A single range a row, rather than a set of words, keeps the evaluation of a row one straight
/// loop over consecutive words, which the compiler turns into vector code; the price is that the
/// clean words between two dirty stretches of a row are evaluated too.
#[derive(Clone, Debug, Default)]
pub(super) struct RowSpans {
    words_per_row: usize,
    spans: Vec<(u32, u32)>,
}

impl RowSpans {
    /// Resizes to `rows` rows of `words_per_row` words, each row's span all of it or nothing.
    pub(super) fn reset(&mut self, rows: usize, words_per_row: usize, all: bool) {
        self.words_per_row = words_per_row;
        self.spans.clear();
        let span = if all { (0, words_per_row as u32) } else { (0, 0) };
        self.spans.resize(rows, span);
    }

    /// The span of `row`.
    #[inline]
    pub(super) fn get(&self, row: usize) -> Range<usize> {
        let (lo, hi) = self.spans[row];
        lo as usize..hi as usize
    }

    /// Sets the span of `row`.
    #[inline]
    pub(super) fn set(&mut self, row: usize, words: Range<usize>) {
        self.spans[row] = (words.start as u32, words.end as u32);
    }

    /// Sets `self` to the words within one word (8-connected) of the spans of `a` or `b`: the
    /// words whose cells' 3 × 3 neighbourhoods may have changed when the words in `a` and `b`
    /// lost cells. Both must have the same shape.
    pub(super) fn dilate_union(&mut self, a: &RowSpans, b: &RowSpans) {
        debug_assert_eq!(a.spans.len(), b.spans.len());
        let rows = a.spans.len();
        self.reset(rows, a.words_per_row, false);
        for row in 0..rows {
            let (lo_row, hi_row) = (row.saturating_sub(1), (row + 1).min(rows - 1));
            let (mut lo, mut hi) = (u32::MAX, 0);
            for spans in [a, b] {
                for &(l, h) in &spans.spans[lo_row..=hi_row] {
                    if l < h {
                        lo = lo.min(l);
                        hi = hi.max(h);
                    }
                }
            }
            if lo < hi {
                self.spans[row] = (lo.saturating_sub(1), (hi + 1).min(a.words_per_row as u32));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilation_reaches_the_neighbour_words_and_rows() {
        let mut a = RowSpans::default();
        a.reset(5, 70, false);
        let mut b = a.clone();
        a.set(1, 63..64);
        b.set(4, 69..70);
        let mut d = RowSpans::default();
        d.dilate_union(&a, &b);
        let rows: Vec<Range<usize>> = (0..5).map(|r| d.get(r)).collect();
        assert_eq!(rows, vec![62..65, 62..65, 62..65, 68..70, 68..70]);
    }

    #[test]
    fn untouched_rows_stay_empty() {
        let mut a = RowSpans::default();
        a.reset(5, 3, false);
        a.set(0, 0..1);
        let mut d = RowSpans::default();
        d.dilate_union(&a, &a.clone());
        assert_eq!(d.get(1), 0..2);
        assert!(d.get(2).is_empty() && d.get(4).is_empty());
    }
}
