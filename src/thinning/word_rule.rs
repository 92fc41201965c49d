//! The Zhang-Suen removal conditions as boolean algebra on 64 cells at once.
//!
//! A word holds 64 consecutive cells of one row: bit `b` of word `w` is column `64·w + b`. To
//! give each of those cells its neighbour in one direction, the row word is shifted so that the
//! neighbour's bit lands on the cell's bit:
//!
//! ```text
//!   p9 p2 p3      p9 = west(above)   p2 = above         p3 = east(above)
//!   p8 p1 p4      p8 = west(centre)  p1 = centre        p4 = east(centre)
//!   p7 p6 p5      p7 = west(below)   p6 = below         p5 = east(below)
//! ```
//!
//! `above` is the row before (row − 1, image order), `below` the row after. The east neighbour of
//! column c is column c + 1, one bit higher, so `east(x) = x >> 1` with bit 0 of the next word
//! carried into bit 63; the west neighbour is one bit lower, `west(x) = x << 1` with bit 63 of the
//! previous word carried into bit 0. Words beyond the grid are zero: cells outside are not free.
//!
//! With `n0 … n7` = `p2 … p9` (clockwise from north, as the paper's Fig. 2), each condition is
//! one lane-wise formula:
//!
//! * ② S(p1) = 1, one 0→1 transition in the cycle p2, p3, …, p9, p2: the transitions are
//!   `t_i = !n_i & n_{i+1}` (indices mod 8). Two consecutive ones never both occur (`t_i` needs
//!   `n_{i+1}` set, `t_{i+1}` needs it clear), so the pairs `u_j = t_{2j} | t_{2j+1}` count the
//!   transitions exactly, and "exactly one `t_i`" is "exactly one of `u_0 … u_3`": some `u` set
//!   and no two of them.
//! * ① 2 ≤ N(p1) ≤ 6 is cheap *given* ②: one transition means the set neighbours form a single
//!   cyclic run, 1 to 7 long. The run has at least two cells iff two cyclically adjacent
//!   neighbours are both set, and at most six iff two cyclically adjacent ones are both clear.
//! * ③ and ④ of step 1, `p2·p4·p6 = 0` and `p4·p6·p8 = 0`, together say `!(p4 & p6 & (p2 | p8))`;
//!   of step 2, `p2·p4·p8 = 0` and `p2·p6·p8 = 0` say `!(p2 & p8 & (p4 | p6))`.
//!
//! The result is the word of cells that the step removes; the caller clears them only after the
//! whole step is evaluated, so every cell sees the grid as it was when the step began.

/// Three horizontally adjacent words of one row: `[previous, this, next]`.
pub(super) type Triple = [u64; 3];

/// The cells of `centre[1]` that Zhang-Suen step 1 (`STEP_TWO == false`) or step 2 removes.
#[inline(always)]
pub(super) fn removable<const STEP_TWO: bool>(above: Triple, centre: Triple, below: Triple) -> u64 {
    let p1 = centre[1];
    let p2 = above[1];
    let p3 = east(above);
    let p4 = east(centre);
    let p5 = east(below);
    let p6 = below[1];
    let p7 = west(below);
    let p8 = west(centre);
    let p9 = west(above);
    let n = [p2, p3, p4, p5, p6, p7, p8, p9];

    // ② exactly one 0→1 transition around the cycle.
    let t = |i: usize| !n[i] & n[(i + 1) % 8];
    let u = [t(0) | t(1), t(2) | t(3), t(4) | t(5), t(6) | t(7)];
    let (first_half, second_half) = (u[0] | u[1], u[2] | u[3]);
    let two_or_more = (u[0] & u[1]) | (u[2] & u[3]) | (first_half & second_half);
    let one_transition = (first_half | second_half) & !two_or_more;

    // ① given ②: a run of at least two set and at least two clear neighbours.
    let mut adjacent_set = 0u64;
    let mut adjacent_clear = 0u64;
    for i in 0..8 {
        adjacent_set |= n[i] & n[(i + 1) % 8];
        adjacent_clear |= !(n[i] | n[(i + 1) % 8]);
    }

    // ③ and ④.
    let sides_clear = if STEP_TWO {
        !(p2 & p8 & (p4 | p6))
    } else {
        !(p4 & p6 & (p2 | p8))
    };

    p1 & one_transition & adjacent_set & adjacent_clear & sides_clear
}

/// Bit `b` holds the cell east (column + 1) of the cell at bit `b` of `row[1]`.
#[inline(always)]
fn east(row: Triple) -> u64 {
    (row[1] >> 1) | (row[2] << 63)
}

/// Bit `b` holds the cell west (column − 1) of the cell at bit `b` of `row[1]`.
#[inline(always)]
fn west(row: Triple) -> u64 {
    (row[1] << 1) | (row[0] >> 63)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every one of the 256 neighbourhoods against the conditions as written, with p1 inside a
    /// word and on both of its edges, so the carries between words are exercised too.
    #[test]
    fn matches_the_conditions_for_every_neighbourhood() {
        for bit in [0, 5, 63] {
            for code in 0u32..256 {
                let n: Vec<u64> = (0..8).map(|i| ((code >> i) & 1) as u64).collect();
                // Column `dc` from p1 in a triple whose middle word holds p1 at `bit`.
                let triple = |cells: [(i32, u64); 3]| {
                    let mut t = [0u64; 3];
                    for (dc, v) in cells {
                        let col = (64 + bit + dc) as usize;
                        t[col / 64] |= v << (col % 64);
                    }
                    t
                };
                let above = triple([(-1, n[7]), (0, n[0]), (1, n[1])]);
                let centre = triple([(-1, n[6]), (0, 1), (1, n[2])]);
                let below = triple([(-1, n[5]), (0, n[4]), (1, n[3])]);

                let count: u64 = n.iter().sum();
                let transitions = (0..8).filter(|&i| n[i] == 0 && n[(i + 1) % 8] == 1).count();
                let (p2, p4, p6, p8) = (n[0], n[2], n[4], n[6]);
                let common = (2..=6).contains(&count) && transitions == 1;
                let one = common && p2 * p4 * p6 == 0 && p4 * p6 * p8 == 0;
                let two = common && p2 * p4 * p8 == 0 && p2 * p6 * p8 == 0;

                // Only p1's verdict: its neighbours' own bits may be removable too.
                let at_p1 = |removed: u64| (removed >> bit) & 1 == 1;
                assert_eq!(
                    at_p1(removable::<false>(above, centre, below)),
                    one,
                    "step 1, neighbourhood {code:08b}, p1 at bit {bit}"
                );
                assert_eq!(
                    at_p1(removable::<true>(above, centre, below)),
                    two,
                    "step 2, neighbourhood {code:08b}, p1 at bit {bit}"
                );
            }
        }
    }
}
