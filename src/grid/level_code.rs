//! A dropped window's cell states, coded row by row against the row before, as fax machines
//! code a page (ITU-T T.6's vertical mode, simplified): where a row changes state is mostly
//! where the row before changed it, or a cell beside, and to the state the row before changed
//! to. Lossless.
//!
//! A row like the one before is one bit. Any other row gives its first level, then each change
//! along it as one of these, the shortest for what the large floor's windows hold most (counted
//! over its 25 drops: 5,462 changes at the row before's change and to its level, 2,203 runs
//! (specks, mostly a cell or two long), 1,062 row ends, 745 changes a cell from the row before's
//! and to its level, ...):
//!
//! | code | meaning |
//! |---|---|
//! | `0` | at the guess (the row before's first change past the last), to its level |
//! | `10`, run, `l` | a run's length from the last change (Elias gamma), then which level |
//! | `110` | no more changes in this row |
//! | `1110s` | a cell from the guess (`s`: before it), to the guess's level |
//! | `11110s` | a cell from the guess, to the third level |
//! | `111110` | at the guess, to the third level |
//! | `111111ms`, `l` | two or three cells (`m`) from the guess, then which level |

use crate::bits::{BitReader, BitWriter};

/// A cell's state as a level: 0 free, 1 occupied, 2 unknown.
pub(crate) type Level = u8;

/// The row before the first: all unknown.
const FIRST_REFERENCE: Level = 2;

/// The levels that are not `level`, in order: a change picks one with a bit.
fn others(level: Level) -> [Level; 2] {
    match level {
        0 => [1, 2],
        1 => [0, 2],
        _ => [0, 1],
    }
}

/// Where `row` changes level.
fn changes(row: &[Level]) -> Vec<usize> {
    (1..row.len()).filter(|&c| row[c] != row[c - 1]).collect()
}

/// What a change from `level` at the guess is expected to become, and the other choice: the
/// row before's level there, when that is a change.
fn expected(level: Level, guess_level: Level) -> [Level; 2] {
    let [a, b] = others(level);
    if guess_level == b {
        [b, a]
    } else {
        [a, b]
    }
}

/// One change of a row, as coded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    /// `offset` cells from the guess; `expected`: to the guess's level.
    Near {
        offset: i64,
        expected: bool,
    },
    /// `length` cells from the last change, to the first (`false`) or second of the others.
    Run {
        length: u32,
        second: bool,
    },
    End,
}

fn put_step(out: &mut BitWriter, step: Step) {
    match step {
        Step::Near {
            offset: 0,
            expected: true,
        } => out.put(0, 1),
        Step::Run { length, second } => {
            out.put(0b10, 2);
            out.put_gamma(length);
            out.put(u32::from(second), 1);
        }
        Step::End => out.put(0b110, 3),
        Step::Near { offset, expected } => {
            let back = u32::from(offset < 0);
            match (offset.unsigned_abs(), expected) {
                (1, true) => out.put(0b11100 | back, 5),
                (1, false) => out.put(0b111100 | back, 6),
                (0, false) => out.put(0b111110, 6),
                (m, _) => {
                    out.put(0b111111, 6);
                    out.put(u32::from(m == 3) << 1 | back, 2);
                    out.put(u32::from(!expected), 1);
                }
            }
        }
    }
}

fn get_step(input: &mut BitReader) -> Step {
    let mut ones = 0;
    while ones < 6 && input.get(1) == 1 {
        ones += 1;
    }
    let sign = |input: &mut BitReader, m: i64| if input.get(1) == 1 { -m } else { m };
    match ones {
        0 => Step::Near {
            offset: 0,
            expected: true,
        },
        1 => Step::Run {
            length: input.get_gamma(),
            second: input.get(1) == 1,
        },
        2 => Step::End,
        3 | 4 => Step::Near {
            offset: sign(input, 1),
            expected: ones == 3,
        },
        5 => Step::Near {
            offset: 0,
            expected: false,
        },
        _ => {
            let m = 2 + i64::from(input.get(1));
            let offset = sign(input, m);
            Step::Near {
                offset,
                expected: input.get(1) == 0,
            }
        }
    }
}

/// Packs `levels` (`n × n`, row-major, each below 3).
pub(crate) fn encode(levels: &[Level], n: usize) -> Box<[u8]> {
    debug_assert_eq!(levels.len(), n * n);
    let mut out = BitWriter::new();
    let first_reference = vec![FIRST_REFERENCE; n];
    for (r, row) in levels.chunks_exact(n).enumerate() {
        let reference = if r == 0 {
            &first_reference[..]
        } else {
            &levels[(r - 1) * n..r * n]
        };
        if row == reference {
            out.put(0, 1);
            continue;
        }
        out.put(1, 1);
        put_first_level(&mut out, reference[0], row[0]);
        let reference_changes = changes(reference);
        let (mut cursor, mut level) = (0, row[0]);
        for c in changes(row) {
            let next = row[c];
            let guess = reference_changes.iter().find(|&&a| a > cursor);
            let near = guess.and_then(|&a| {
                let offset = c as i64 - a as i64;
                let choices = expected(level, reference[a]);
                (offset.abs() <= 3).then_some(Step::Near {
                    offset,
                    expected: choices[0] == next,
                })
            });
            put_step(
                &mut out,
                near.unwrap_or(Step::Run {
                    length: (c - cursor) as u32,
                    second: others(level)[1] == next,
                }),
            );
            (cursor, level) = (c, next);
        }
        put_step(&mut out, Step::End);
    }
    out.finish()
}

/// A row's first level against the one before's: a bit when it is the same.
fn put_first_level(out: &mut BitWriter, previous: Level, level: Level) {
    if previous == level {
        out.put(0, 1);
    } else {
        out.put(1, 1);
        out.put(u32::from(others(previous)[1] == level), 1);
    }
}

fn get_first_level(input: &mut BitReader, previous: Level) -> Level {
    if input.get(1) == 0 {
        previous
    } else {
        others(previous)[input.get(1) as usize]
    }
}

/// The levels [`encode`] packed, `n × n` of them.
pub(crate) fn decode(code: &[u8], n: usize) -> Vec<Level> {
    decode_rows(code, n, n)
}

/// The first `rows` rows of what [`encode`] packed (rows are decoded in order, each from the
/// one before).
pub(crate) fn decode_rows(code: &[u8], n: usize, rows: usize) -> Vec<Level> {
    let mut input = BitReader::new(code);
    let mut levels: Vec<Level> = Vec::with_capacity(n * rows);
    let mut reference = vec![FIRST_REFERENCE; n];
    let mut row = Vec::with_capacity(n);
    for _ in 0..rows.min(n) {
        if input.get(1) == 0 {
            levels.extend_from_slice(&reference);
            continue;
        }
        let reference_changes = changes(&reference);
        let mut level = get_first_level(&mut input, reference[0]);
        let mut cursor = 0;
        row.clear();
        loop {
            let guess = reference_changes.iter().find(|&&a| a > cursor).copied();
            let (c, next) = match get_step(&mut input) {
                Step::End => (n as i64, level),
                Step::Run { length, second } => (
                    cursor as i64 + i64::from(length),
                    others(level)[usize::from(second)],
                ),
                Step::Near {
                    offset,
                    expected: e,
                } => match guess {
                    Some(a) => (
                        a as i64 + offset,
                        expected(level, reference[a])[usize::from(!e)],
                    ),
                    None => (n as i64, level),
                },
            };
            // A corrupt code could point outside the row or back: the change is kept inside
            // the row, past the last one, so decoding always ends with n × n levels.
            let c = c.clamp(cursor as i64 + 1, n as i64) as usize;
            row.resize(c, level);
            if c >= n {
                break;
            }
            (cursor, level) = (c, next);
        }
        levels.extend_from_slice(&row);
        std::mem::swap(&mut reference, &mut row);
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A room: unknown outside, a wall round it, free inside, its right wall moving a cell every
    /// few rows.
    fn room(n: usize) -> Vec<Level> {
        let mut levels = vec![2; n * n];
        for y in 10..n - 10 {
            let right = 60 + (y / 7) % 3;
            for x in 10..=right {
                let wall = y == 10 || y == n - 11 || x == 10 || x == right;
                levels[y * n + x] = if wall { 1 } else { 0 };
            }
        }
        levels
    }

    #[test]
    fn a_room_takes_a_few_bits_a_row() {
        let levels = room(100);
        let code = encode(&levels, 100);
        assert_eq!(decode(&code, 100), levels);
        // About 360 bits: a bit for each row like the one before (the unknown ones, and inside
        // the room while its right wall stays), 15-35 for the wall rows and the rows after
        // them, and 17 for each of the 11 rows where the right wall moves (four changes, each
        // at or a cell beside the row before's: 1 to 6 bits).
        assert!(code.len() <= 46, "{} bytes", code.len());
    }

    #[test]
    fn a_row_unlike_the_one_before_and_changes_at_the_ends_come_back() {
        let n = 9;
        let mut levels = vec![2; n * n];
        levels[0] = 0; // the first cell
        levels[n - 1] = 1; // the last cell of the first row
        levels[2 * n..3 * n].copy_from_slice(&[0, 1, 0, 1, 2, 2, 0, 0, 1]);
        levels[3 * n..4 * n].copy_from_slice(&[1, 0, 1, 0, 2, 0, 0, 1, 1]);
        levels[n * n - 1] = 0;
        assert_eq!(decode(&encode(&levels, n), n), levels);
        assert_eq!(decode(&encode(&[2], 1), 1), [2]);
        assert_eq!(decode(&encode(&[0], 1), 1), [0]);
    }

    proptest! {
        #[test]
        fn decoding_gives_back_every_level(
            n in 1usize..=64,
            runs in proptest::collection::vec((0u8..3, 1usize..40), 1..60),
            stripes in any::<bool>(),
        ) {
            // Runs of levels laid row-major; or, as walls are, the same runs in every row.
            let mut levels: Vec<Level> = Vec::with_capacity(n * n);
            let row: Vec<Level> = runs
                .iter()
                .flat_map(|&(l, count)| std::iter::repeat_n(l, count))
                .cycle()
                .take(if stripes { n } else { n * n })
                .collect();
            for _ in 0..if stripes { n } else { 1 } {
                levels.extend_from_slice(&row);
            }
            prop_assert_eq!(decode(&encode(&levels, n), n), levels);
        }
    }
}
