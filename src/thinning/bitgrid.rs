/// A binary raster, bit-packed 64 cells to a word, in image order (row 0 is the top row).
///
/// For thinning, set cells are the foreground: free space. Each row starts on a word boundary;
/// the bits past `width` in a row's last word are always zero, so whole-word operations never see
/// cells outside the grid (cells outside the grid count as not set).
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct BitGrid {
    width: usize,
    height: usize,
    words_per_row: usize,
    words: Vec<u64>,
}

impl BitGrid {
    /// An all-zero grid.
    pub fn new(width: usize, height: usize) -> Self {
        let words_per_row = width.div_ceil(64);
        Self {
            width,
            height,
            words_per_row,
            words: vec![0; words_per_row * height],
        }
    }

    /// A grid whose cell (`col`, `row`) is `f(col, row)`.
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(usize, usize) -> bool) -> Self {
        let mut grid = Self::new(width, height);
        for row in 0..height {
            for col in 0..width {
                if f(col, row) {
                    grid.set(col, row, true);
                }
            }
        }
        grid
    }

    /// Parses ASCII art, one line a row: a cell is set where its character is in `set_chars`.
    /// Leading and trailing blank lines and each line's indentation are ignored, so the art can sit
    /// indented in a raw string. All rows must have the same width.
    pub fn from_ascii(art: &str, set_chars: &str) -> Self {
        let rows: Vec<&str> = art
            .lines()
            .map(str::trim)
            .filter(|line| !line.is_empty())
            .collect();
        let width = rows.first().map_or(0, |r| r.chars().count());
        assert!(
            rows.iter().all(|r| r.chars().count() == width),
            "ASCII grid rows differ in width"
        );
        let mut grid = Self::new(width, rows.len());
        for (row, line) in rows.iter().enumerate() {
            for (col, ch) in line.chars().enumerate() {
                if set_chars.contains(ch) {
                    grid.set(col, row, true);
                }
            }
        }
        grid
    }

    /// Draws the grid as ASCII art, one line a row, each line ending in '\n'.
    pub fn to_ascii(&self, set: char, unset: char) -> String {
        let mut out = String::with_capacity((self.width + 1) * self.height);
        for row in 0..self.height {
            for col in 0..self.width {
                out.push(if self.get(col, row) { set } else { unset });
            }
            out.push('\n');
        }
        out
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn words_per_row(&self) -> usize {
        self.words_per_row
    }

    /// Whether (`col`, `row`) is set; cells outside the grid are not.
    #[inline]
    pub fn get(&self, col: usize, row: usize) -> bool {
        col < self.width
            && row < self.height
            && (self.words[row * self.words_per_row + col / 64] >> (col % 64)) & 1 == 1
    }

    /// Like [`BitGrid::get`] with signed coordinates, for neighbourhood walks.
    #[inline]
    pub fn get_signed(&self, col: isize, row: isize) -> bool {
        col >= 0 && row >= 0 && self.get(col as usize, row as usize)
    }

    /// Sets or clears (`col`, `row`).
    ///
    /// # Panics
    /// When the cell lies outside the grid: writing there is a caller's bug.
    #[inline]
    pub fn set(&mut self, col: usize, row: usize, value: bool) {
        assert!(col < self.width && row < self.height, "cell outside grid");
        let word = &mut self.words[row * self.words_per_row + col / 64];
        let mask = 1u64 << (col % 64);
        if value {
            *word |= mask;
        } else {
            *word &= !mask;
        }
    }

    /// The words of one row; bit `b` of word `w` is column `64·w + b`.
    pub fn row_words(&self, row: usize) -> &[u64] {
        &self.words[row * self.words_per_row..(row + 1) * self.words_per_row]
    }

    /// Mutable words of one row. Callers must keep the bits past `width` zero.
    pub fn row_words_mut(&mut self, row: usize) -> &mut [u64] {
        &mut self.words[row * self.words_per_row..(row + 1) * self.words_per_row]
    }

    /// All words, row after row.
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// Flips every cell of the grid (the padding past `width` stays zero).
    pub fn invert(&mut self) {
        let tail = self.width % 64;
        let last_mask = if tail == 0 {
            u64::MAX
        } else {
            (1u64 << tail) - 1
        };
        for row in self.words.chunks_mut(self.words_per_row.max(1)) {
            for w in row.iter_mut() {
                *w = !*w;
            }
            if let Some(last) = row.last_mut() {
                *last &= last_mask;
            }
        }
    }

    pub fn count_ones(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The set columns of `row` from `c0` to `c1` (inclusive, clipped to the width), in order.
    pub fn ones_in_span(
        &self,
        row: usize,
        c0: usize,
        c1: usize,
    ) -> impl Iterator<Item = usize> + '_ {
        let c1 = c1.min(self.width.saturating_sub(1));
        let words = self.row_words(row);
        let span = if c0 <= c1 && c0 < self.width {
            c0 / 64..c1 / 64 + 1
        } else {
            0..0
        };
        span.flat_map(move |w| {
            let lo = (c0.max(64 * w) - 64 * w) as u32;
            let hi = (c1.min(64 * w + 63) - 64 * w) as u32;
            let mut bits = words[w] & (u64::MAX >> (63 - hi)) & (u64::MAX << lo);
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let b = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    64 * w + b
                })
            })
        })
    }

    /// The set cells in row-major order.
    pub fn iter_ones(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.height).flat_map(move |row| {
            self.ones_in_span(row, 0, usize::MAX)
                .map(move |col| (col, row))
        })
    }
}

impl std::fmt::Debug for BitGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "BitGrid {}x{}:", self.width, self.height)?;
        f.write_str(&self.to_ascii('o', '.'))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_round_trip_and_bounds() {
        let art = "
            ..o.
            o..o
        ";
        let g = BitGrid::from_ascii(art, "o");
        assert_eq!((g.width(), g.height()), (4, 2));
        assert!(g.get(2, 0) && g.get(0, 1) && g.get(3, 1) && !g.get(1, 1));
        assert!(!g.get(4, 0) && !g.get_signed(-1, 0));
        assert_eq!(g.to_ascii('o', '.'), "..o.\no..o\n");
        assert_eq!(g.count_ones(), 3);
        assert_eq!(
            g.iter_ones().collect::<Vec<_>>(),
            vec![(2, 0), (0, 1), (3, 1)]
        );
    }

    #[test]
    fn rows_start_on_word_boundaries() {
        let g = BitGrid::from_fn(130, 3, |c, r| c == 129 && r == 2);
        assert_eq!(g.words_per_row(), 3);
        assert_eq!(g.row_words(2)[2], 1 << 1);
        assert_eq!(g.iter_ones().collect::<Vec<_>>(), vec![(129, 2)]);
    }

    #[test]
    fn invert_flips_cells_and_keeps_the_padding_zero() {
        let mut g = BitGrid::from_fn(130, 2, |c, r| c == 5 && r == 1);
        g.invert();
        assert_eq!(g.count_ones(), 130 * 2 - 1);
        assert!(!g.get(5, 1) && g.get(129, 0));
        assert_eq!(g.row_words(0)[2], 0b11, "bits past the width stay zero");
    }

    proptest::proptest! {
        #[test]
        fn a_span_lists_the_set_cells_between_its_ends(
            width in 1usize..200,
            seed in proptest::collection::vec(proptest::bool::ANY, 200),
            c0 in 0usize..220,
            c1 in 0usize..220,
        ) {
            let g = BitGrid::from_fn(width, 1, |c, _| seed[c]);
            let expected: Vec<usize> = (c0..=c1).filter(|&c| g.get(c, 0)).collect();
            proptest::prop_assert_eq!(g.ones_in_span(0, c0, c1).collect::<Vec<_>>(), expected);
        }
    }
}
