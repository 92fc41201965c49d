//! Free space narrower than a robot: a morphological opening before thinning.
//!
//! Where a wall's face lies on a cell boundary, returns fall on both sides of it and the row of
//! cells in front comes out a mix of occupied, unknown and free; thinning grows a branch into
//! each notch of such a ragged wall, and where the face falls on the lattice decides which
//! notches there are, so the graph moves when the map is shifted by part of a cell. Opening the
//! free space by a square (eroding it, then growing what is left back) removes every free
//! feature narrower than the square, notches and slits alike, and nothing wider. No robot passes
//! a gap that narrow.

use crate::thinning::BitGrid;

/// The free cells of `free` that some all-free square of `2·radius + 1` cells a side covers:
/// the opening of `free` by that square. Cells outside the raster count as not free, as
/// everywhere in thinning. `radius` 0 gives `free` back.
pub fn open(free: &BitGrid, radius: usize) -> BitGrid {
    if radius == 0 {
        return free.clone();
    }
    // Both passes are separable, rows then columns. The dilation needs no clipping to `free`:
    // every cell it sets lies in the square of a cell the erosion kept, which is all free.
    let eroded = along_columns(
        &along_rows(free, radius, Combine::All),
        radius,
        Combine::All,
    );
    along_rows(
        &along_columns(&eroded, radius, Combine::Any),
        radius,
        Combine::Any,
    )
}

/// Whether a cell of the result needs all cells of its window set (erosion) or any (dilation).
#[derive(Clone, Copy)]
enum Combine {
    All,
    Any,
}

impl Combine {
    fn apply(self, a: u64, b: u64) -> u64 {
        match self {
            Self::All => a & b,
            Self::Any => a | b,
        }
    }
}

/// Each cell combined with the cells up to `radius` columns either side of it in its row.
fn along_rows(grid: &BitGrid, radius: usize, combine: Combine) -> BitGrid {
    let mut out = grid.clone();
    let words_per_row = grid.words_per_row();
    // The bits past the width are zero, and must stay so after a dilation.
    let last_mask = match grid.width() % 64 {
        0 => u64::MAX,
        bits => (1u64 << bits) - 1,
    };
    let mut shifted = vec![0u64; words_per_row];
    for row in 0..grid.height() {
        let words = grid.row_words(row);
        let result = out.row_words_mut(row);
        for step in 1..=radius {
            // Towards higher columns: cell c sees cell c − step.
            shift_up(words, step, &mut shifted);
            for (r, s) in result.iter_mut().zip(&shifted) {
                *r = combine.apply(*r, *s);
            }
            shift_down(words, step, &mut shifted);
            for (r, s) in result.iter_mut().zip(&shifted) {
                *r = combine.apply(*r, *s);
            }
        }
        if let Some(last) = result.last_mut() {
            *last &= last_mask;
        }
    }
    out
}

/// `words` moved `step` columns towards higher columns (zeros shifted in).
fn shift_up(words: &[u64], step: usize, out: &mut [u64]) {
    let (whole, bits) = (step / 64, step % 64);
    for (w, o) in out.iter_mut().enumerate() {
        let at = |i: usize| if i < words.len() { words[i] } else { 0 };
        *o = if w < whole {
            0
        } else if bits == 0 {
            at(w - whole)
        } else {
            let low = if w > whole {
                at(w - whole - 1) >> (64 - bits)
            } else {
                0
            };
            (at(w - whole) << bits) | low
        };
    }
}

/// `words` moved `step` columns towards lower columns (zeros shifted in).
fn shift_down(words: &[u64], step: usize, out: &mut [u64]) {
    let (whole, bits) = (step / 64, step % 64);
    let at = |i: usize| if i < words.len() { words[i] } else { 0 };
    for (w, o) in out.iter_mut().enumerate() {
        *o = if bits == 0 {
            at(w + whole)
        } else {
            (at(w + whole) >> bits) | (at(w + whole + 1) << (64 - bits))
        };
    }
}

/// Each cell combined with the cells up to `radius` rows above and below it; rows outside the
/// raster are not set.
fn along_columns(grid: &BitGrid, radius: usize, combine: Combine) -> BitGrid {
    let height = grid.height();
    let mut out = grid.clone();
    for row in 0..height {
        let result = out.row_words_mut(row);
        for other in row as isize - radius as isize..=(row + radius) as isize {
            match usize::try_from(other).ok().filter(|&o| o < height) {
                Some(other) => {
                    for (r, o) in result.iter_mut().zip(grid.row_words(other)) {
                        *r = combine.apply(*r, *o);
                    }
                }
                None => {
                    if let Combine::All = combine {
                        result.fill(0);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The opening by its definition: a cell stays where a whole square of free cells covers it.
    fn open_by_definition(free: &BitGrid, radius: usize) -> BitGrid {
        let r = radius as isize;
        let square_free = |col: isize, row: isize| {
            (-r..=r).all(|dr| (-r..=r).all(|dc| free.get_signed(col + dc, row + dr)))
        };
        BitGrid::from_fn(free.width(), free.height(), |col, row| {
            let (c, w) = (col as isize, row as isize);
            free.get(col, row) && (-r..=r).any(|dr| (-r..=r).any(|dc| square_free(c + dc, w + dr)))
        })
    }

    #[test]
    fn a_notch_of_a_ragged_wall_goes_and_the_room_stays() {
        let room = BitGrid::from_ascii(
            "
            ##########
            #...##.###
            #........#
            #........#
            #........#
            ##########
            ",
            ".",
        );
        let opened = open(&room, 1);
        assert_eq!(
            opened.to_ascii('.', '#'),
            BitGrid::from_ascii(
                "
                ##########
                #...######
                #........#
                #........#
                #........#
                ##########
                ",
                ".",
            )
            .to_ascii('.', '#'),
            "the one-cell notch goes; the three-cell alcove stays"
        );
    }

    #[test]
    fn a_gap_narrower_than_the_square_closes_and_a_wider_one_stays() {
        let gap = |rows: usize| {
            let mut art = String::from(".....#.....\n.....#.....\n");
            art.push_str(&"...........\n".repeat(rows));
            art.push_str(".....#.....\n.....#.....\n");
            BitGrid::from_ascii(&art, ".")
        };
        let narrow = open(&gap(2), 1);
        assert!(
            !narrow.get(5, 2) && !narrow.get(5, 3),
            "a gap of two cells closes"
        );
        assert!(
            narrow.get(0, 2) && narrow.get(10, 3),
            "the rooms beside it stay"
        );
        assert_eq!(open(&gap(3), 1), gap(3), "a gap of three cells stays whole");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Word-wise, the opening is its definition, across word boundaries and at the border.
        #[test]
        fn the_opening_is_its_definition(
            width in 1usize..140,
            height in 1usize..12,
            radius in 0usize..4,
            bits in proptest::collection::vec(any::<u64>(), 36),
            density in 0u32..4,
        ) {
            let free = BitGrid::from_fn(width, height, |col, row| {
                let i = row * width + col;
                let word = bits[(i / 64) % bits.len()].rotate_left((i % 64) as u32);
                // Free unless `density + 1` bits are all clear: from 1/2 to 15/16 free.
                word & ((1 << (density + 1)) - 1) != 0
            });
            prop_assert_eq!(open(&free, radius), open_by_definition(&free, radius));
        }

        /// An opening takes cells away only, and opening twice changes nothing more.
        #[test]
        fn opening_is_anti_extensive_and_idempotent(
            width in 1usize..100,
            height in 1usize..10,
            radius in 1usize..3,
            seed in any::<u64>(),
        ) {
            let mut state = seed | 1;
            let free = BitGrid::from_fn(width, height, |_, _| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state % 4 != 0
            });
            let once = open(&free, radius);
            prop_assert!(once.iter_ones().all(|(c, r)| free.get(c, r)));
            prop_assert_eq!(open(&once, radius), once);
        }
    }
}
