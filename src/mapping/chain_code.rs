//! A window's skeleton cells, packed as chain codes: how the store keeps them between uses.
//!
//! A skeleton is thin lines, so its cells are coded as paths: a path's first cell by its offset
//! and values, every next one by the step from the one before (one bit when it keeps the
//! previous step's direction) and its values as the change from a guess (one bit when it is
//! right, as along most of a corridor): the cell before's value, and for the third value that
//! moved as the second did (see [`third_guess`]). Steps never leave the window. Lossless:
//! decoding gives back every cell and value exactly.

use crate::bits::{BitReader, BitWriter};
use crate::geom::NEIGHBOURS as STEPS;

/// One skeleton cell of a window: its offset (row-major from the window's lower-left cell) and
/// the values kept with it (clearance, free radius).
pub(crate) type CodedCell = (u16, u8, u8);

/// A value's change from `previous`: `0`, `10s` for ±1, `110s` for ±2, else `111` and the value
/// itself.
fn put_change(out: &mut BitWriter, previous: u8, value: u8) {
    let delta = i32::from(value) - i32::from(previous);
    match delta.unsigned_abs() {
        0 => out.put(0, 1),
        1 => out.put(0b100 | u32::from(delta < 0), 3),
        2 => out.put(0b1100 | u32::from(delta < 0), 4),
        _ => {
            out.put(0b111, 3);
            out.put(u32::from(value), 8);
        }
    }
}

fn get_change(input: &mut BitReader, previous: u8) -> u8 {
    let apply = |magnitude: i32, negative: u32| {
        let delta = if negative == 1 { -magnitude } else { magnitude };
        (i32::from(previous) + delta) as u8
    };
    if input.get(1) == 0 {
        previous
    } else if input.get(1) == 0 {
        apply(1, input.get(1))
    } else if input.get(1) == 0 {
        apply(2, input.get(1))
    } else {
        input.get(8) as u8
    }
}

/// What the third value (a free radius, quarter cells) of a cell is coded against: the previous
/// cell's, moved by twice the change of the second (a clearance, half cells), as the two
/// distances agree wherever the nearest cell that is not free is a wall. Not where either is
/// saturated (255) or past the largest radius.
fn third_guess(previous: (u8, u8), second: u8) -> u8 {
    const MOST: i32 = 252;
    let (a, b) = (i32::from(previous.0), i32::from(previous.1));
    if a == 255 || b > MOST || second == 255 {
        return previous.1;
    }
    (b + 2 * (i32::from(second) - a)).clamp(0, MOST) as u8
}

/// Packs `cells` (sorted by offset, distinct, in a window of `n × n` cells, `n` ≤ 256); the
/// third value of each is kept only `with_third`.
pub(crate) fn encode(cells: &[CodedCell], n: usize, with_third: bool) -> Box<[u8]> {
    let mut out = BitWriter::new();
    let find = |offset: u16| cells.binary_search_by_key(&offset, |c| c.0).ok();
    let mut taken = vec![false; cells.len()];
    let neighbour = |offset: u16, d: usize| -> Option<u16> {
        let (x, y) = (offset as usize % n, offset as usize / n);
        let (dx, dy) = STEPS[d];
        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
        let inside = (0..n as i64).contains(&nx) && (0..n as i64).contains(&ny);
        inside.then(|| (ny as usize * n + nx as usize) as u16)
    };
    for start in 0..cells.len() {
        if taken[start] {
            continue;
        }
        taken[start] = true;
        out.put(1, 1);
        let (offset, a, b) = cells[start];
        out.put(u32::from(offset), 16);
        out.put(u32::from(a), 8);
        if with_third {
            out.put(u32::from(b), 8);
        }
        let (mut at, mut direction, mut values) = (start, 0usize, (a, b));
        loop {
            // The path goes on the way it went if it can, else by the first free neighbour.
            let next = (0..8).map(|k| (direction + k) % 8).find_map(|d| {
                let j = find(neighbour(cells[at].0, d)?)?;
                (!taken[j]).then_some((d, j))
            });
            let Some((d, j)) = next else {
                // The end: a turn to the direction it already had.
                out.put(0b1000 | direction as u32, 4);
                break;
            };
            if d == direction {
                out.put(0, 1);
            } else {
                out.put(0b1000 | d as u32, 4);
            }
            taken[j] = true;
            let (_, a, b) = cells[j];
            put_change(&mut out, values.0, a);
            if with_third {
                put_change(&mut out, third_guess(values, a), b);
            }
            (at, direction, values) = (j, d, (a, b));
        }
    }
    out.put(0, 1);
    out.finish()
}

/// The cells [`encode`] packed, sorted by offset (the third value is 0 unless `with_third`).
pub(crate) fn decode(code: &[u8], n: usize, with_third: bool) -> Vec<CodedCell> {
    let mut input = BitReader::new(code);
    let mut cells = Vec::new();
    while input.get(1) == 1 {
        let mut offset = input.get(16) as u16;
        let a = input.get(8) as u8;
        let b = if with_third { input.get(8) as u8 } else { 0 };
        cells.push((offset, a, b));
        let (mut direction, mut values) = (0usize, (a, b));
        loop {
            let d = if input.get(1) == 0 {
                direction
            } else {
                let d = input.get(3) as usize;
                if d == direction {
                    break;
                }
                d
            };
            let (dx, dy) = STEPS[d];
            let (x, y) = (offset as i64 % n as i64 + dx, offset as i64 / n as i64 + dy);
            offset = (y * n as i64 + x) as u16;
            let a = get_change(&mut input, values.0);
            let b = if with_third {
                get_change(&mut input, third_guess(values, a))
            } else {
                0
            };
            cells.push((offset, a, b));
            (direction, values) = (d, (a, b));
        }
    }
    cells.sort_unstable_by_key(|c| c.0);
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn straight_and_diagonal_lines_take_three_bits_a_cell() {
        // A horizontal line of 100 cells at one clearance, and a diagonal one beside it.
        let mut cells: Vec<CodedCell> = (0..100).map(|x| (5 * 100 + x, 12, 40)).collect();
        cells.extend((0..50).map(|k| ((40 + k) * 100 + k, 9, 30)));
        cells.sort_unstable_by_key(|c| c.0);
        let code = encode(&cells, 100, true);
        assert_eq!(decode(&code, 100, true), cells);
        // Two paths, each 41 bits of start (flag, offset, two values: 33), first turn (4) and
        // end (4), then 3 bits a cell (step, two changes).
        assert!(
            code.len() <= (2 * 41 + 148 * 3) / 8 + 1,
            "{} bytes",
            code.len()
        );
    }

    #[test]
    fn a_free_radius_that_follows_the_clearance_costs_a_bit() {
        // Away from a wall: clearance (half cells) up by one a cell, free radius (quarter
        // cells) by two; then a radius cut short by unknown space, and the unmeasured value.
        let ramp: Vec<CodedCell> = (0..60)
            .map(|x| (x, 10 + x as u8, 20 + 2 * x as u8))
            .collect();
        let code = encode(&ramp, 100, true);
        assert_eq!(decode(&code, 100, true), ramp);
        // A start of 41 bits, an end of 4, and 1 + 3 + 1 bits a cell.
        assert!(code.len() <= (45 + 59 * 5) / 8 + 1, "{} bytes", code.len());
        let odd = vec![
            (0, 10, 20),
            (1, 11, 17),
            (2, 12, 255),
            (3, 255, 255),
            (4, 13, 26),
        ];
        assert_eq!(decode(&encode(&odd, 100, true), 100, true), odd);
    }

    #[test]
    fn cells_across_a_row_end_and_jumping_values_come_back() {
        // The last cell of a row and the first of the next, values jumping by more than 2.
        let cells = vec![(99, 0, 0), (100, 255, 3), (199, 7, 200), (200, 8, 1)];
        for with_third in [true, false] {
            let code = encode(&cells, 100, with_third);
            let expected: Vec<CodedCell> = (cells.iter())
                .map(|&(o, a, b)| (o, a, if with_third { b } else { 0 }))
                .collect();
            assert_eq!(decode(&code, 100, with_third), expected);
        }
        assert_eq!(decode(&encode(&[], 100, true), 100, true), []);
    }

    proptest! {
        #[test]
        fn decoding_gives_back_every_cell_and_value(
            side in 1usize..=256,
            raw in proptest::collection::vec((any::<u16>(), any::<u8>(), any::<u8>()), 0..400),
            with_third in any::<bool>(),
        ) {
            let area = side * side;
            let mut cells: Vec<CodedCell> = raw
                .into_iter()
                .map(|(o, a, b)| ((o as usize % area) as u16, a, b))
                .collect();
            cells.sort_unstable_by_key(|c| c.0);
            cells.dedup_by_key(|c| c.0);
            let code = encode(&cells, side, with_third);
            if !with_third {
                for c in &mut cells {
                    c.2 = 0;
                }
            }
            prop_assert_eq!(decode(&code, side, with_third), cells);
        }
    }
}
