//! One bit per grid word: which words of which rows a thinning step touched or must revisit.

/// A bitset over the words of a grid, `chunks` u64s a row, bit `b` of chunk `j` of row `r`
/// standing for word `64·j + b` of row `r`. Bits for words past the row's end stay zero.
#[derive(Clone, Debug, Default)]
pub(super) struct WordMask {
    rows: usize,
    words_per_row: usize,
    chunks: usize,
    bits: Vec<u64>,
}

impl WordMask {
    /// Resizes to `rows` × `words_per_row` words, every bit set to `all`.
    pub(super) fn reset(&mut self, rows: usize, words_per_row: usize, all: bool) {
        self.rows = rows;
        self.words_per_row = words_per_row;
        self.chunks = words_per_row.div_ceil(64);
        self.bits.clear();
        self.bits.resize(rows * self.chunks, if all { !0 } else { 0 });
        if all && self.chunks > 0 {
            let last = self.last_chunk_mask();
            for row in self.bits.chunks_exact_mut(self.chunks) {
                if let Some(end) = row.last_mut() {
                    *end &= last;
                }
            }
        }
    }

    /// Marks word `word` of `row`.
    #[inline]
    pub(super) fn set(&mut self, row: usize, word: usize) {
        self.bits[row * self.chunks + word / 64] |= 1 << (word % 64);
    }

    /// The marked words of `row`, in increasing order.
    #[inline]
    pub(super) fn words_in_row(&self, row: usize) -> impl Iterator<Item = usize> + '_ {
        self.bits[row * self.chunks..(row + 1) * self.chunks]
            .iter()
            .enumerate()
            .flat_map(|(j, &chunk)| {
                let mut bits = chunk;
                std::iter::from_fn(move || {
                    (bits != 0).then(|| {
                        let b = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        64 * j + b
                    })
                })
            })
    }

    /// Sets `self` to the words within one word (8-connected) of a word marked in `a` or `b`:
    /// the words whose 3 × 3 cell neighbourhoods may have changed when `a` and `b` lost cells.
    /// Both must have `self`'s shape.
    pub(super) fn dilate_union(&mut self, a: &WordMask, b: &WordMask) {
        debug_assert!(a.bits.len() == b.bits.len() && a.chunks == b.chunks);
        let (rows, chunks) = (a.rows, a.chunks);
        self.reset(rows, a.words_per_row, false);
        if chunks == 0 {
            return;
        }
        let last = self.last_chunk_mask();
        for row in 0..rows {
            let (lo, hi) = (row.saturating_sub(1), (row + 1).min(rows - 1));
            let column = |j: usize| {
                (lo..=hi).fold(0u64, |acc, r| {
                    acc | a.bits[r * chunks + j] | b.bits[r * chunks + j]
                })
            };
            let mut previous = 0u64;
            let mut current = column(0);
            for j in 0..chunks {
                let next = if j + 1 < chunks { column(j + 1) } else { 0 };
                // Word w's neighbours are w − 1 and w + 1, one bit down and up in the mask.
                self.bits[row * chunks + j] = current
                    | (current << 1)
                    | (current >> 1)
                    | (previous >> 63)
                    | (next << 63);
                previous = current;
                current = next;
            }
            self.bits[row * chunks + chunks - 1] &= last;
        }
    }

    /// The valid bits of a row's last chunk.
    fn last_chunk_mask(&self) -> u64 {
        match self.words_per_row % 64 {
            0 => !0,
            n => (1 << n) - 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilation_reaches_the_eight_neighbours_across_chunks() {
        // 70 words a row: two chunks, word 63 and 64 in different ones.
        let mut a = WordMask::default();
        a.reset(4, 70, false);
        let mut b = a.clone();
        a.set(1, 63);
        b.set(3, 69);
        let mut d = WordMask::default();
        d.dilate_union(&a, &b);
        let rows: Vec<Vec<usize>> = (0..4).map(|r| d.words_in_row(r).collect()).collect();
        assert_eq!(rows[0], vec![62, 63, 64]);
        assert_eq!(rows[1], vec![62, 63, 64]);
        assert_eq!(rows[2], vec![62, 63, 64, 68, 69]);
        assert_eq!(rows[3], vec![68, 69]);
    }

    #[test]
    fn a_full_mask_marks_only_real_words() {
        let mut m = WordMask::default();
        m.reset(2, 3, true);
        assert_eq!(m.words_in_row(1).collect::<Vec<_>>(), vec![0, 1, 2]);
    }
}
