//! Per strip of words, the range of rows a thinning step touched or must revisit.

use std::ops::Range;

/// For each strip of a grid (the words with the same index in every row: a band 64 cells wide),
/// one range of rows (empty when the strip is untouched).
///
/// A single range a strip, rather than a set of words, keeps the evaluation of a strip one
/// straight loop over consecutive words, which the compiler turns into vector code; the price is
/// that the clean words between two dirty stretches of a strip are evaluated too.
#[derive(Clone, Debug, Default)]
pub(super) struct StripSpans {
    rows: usize,
    spans: Vec<(u32, u32)>,
}

impl StripSpans {
    /// Resizes to `strips` strips of `rows` rows, each strip's span all of it or nothing.
    pub(super) fn reset(&mut self, strips: usize, rows: usize, all: bool) {
        self.rows = rows;
        self.spans.clear();
        let span = if all { (0, rows as u32) } else { (0, 0) };
        self.spans.resize(strips, span);
    }

    /// The span of `strip`.
    #[inline]
    pub(super) fn get(&self, strip: usize) -> Range<usize> {
        let (lo, hi) = self.spans[strip];
        lo as usize..hi as usize
    }

    /// Sets the span of `strip`.
    #[inline]
    pub(super) fn set(&mut self, strip: usize, rows: Range<usize>) {
        self.spans[strip] = (rows.start as u32, rows.end as u32);
    }

    /// Sets `self` to the words within one word (8-connected) of the spans of `a` or `b`: the
    /// words whose cells' 3 × 3 neighbourhoods may have changed when the words in `a` and `b`
    /// lost cells. Both must have the same shape.
    pub(super) fn dilate_union(&mut self, a: &StripSpans, b: &StripSpans) {
        debug_assert_eq!(a.spans.len(), b.spans.len());
        let strips = a.spans.len();
        self.reset(strips, a.rows, false);
        for strip in 0..strips {
            let (first, last) = (strip.saturating_sub(1), (strip + 1).min(strips - 1));
            let (mut lo, mut hi) = (u32::MAX, 0);
            for spans in [a, b] {
                for &(l, h) in &spans.spans[first..=last] {
                    if l < h {
                        lo = lo.min(l);
                        hi = hi.max(h);
                    }
                }
            }
            if lo < hi {
                self.spans[strip] = (lo.saturating_sub(1), (hi + 1).min(a.rows as u32));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilation_reaches_the_neighbour_strips_and_rows() {
        let mut a = StripSpans::default();
        a.reset(5, 70, false);
        let mut b = a.clone();
        a.set(1, 63..64);
        b.set(4, 69..70);
        let mut d = StripSpans::default();
        d.dilate_union(&a, &b);
        let rows: Vec<Range<usize>> = (0..5).map(|r| d.get(r)).collect();
        assert_eq!(rows, vec![62..65, 62..65, 62..65, 68..70, 68..70]);
    }

    #[test]
    fn untouched_strips_stay_empty() {
        let mut a = StripSpans::default();
        a.reset(5, 3, false);
        a.set(0, 0..1);
        let mut d = StripSpans::default();
        d.dilate_union(&a, &a.clone());
        assert_eq!(d.get(1), 0..2);
        assert!(d.get(2).is_empty() && d.get(4).is_empty());
    }
}
