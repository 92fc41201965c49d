use crate::geom::CellState;

use super::level_code::{self, Level};
use super::{LogOddsModel, WindowKey, UNOBSERVED};

/// One window of the grid: its cells while it has them, and what is remembered once they are
/// dropped.
///
/// A window whose cells were dropped stays in the hash as "visited, grid dropped". When a scan
/// touches it again its cells come back empty (every cell unobserved) and fill up from new scans
/// only: the old evidence is gone, and the caller's global topology, which outlives the grid, is
/// what keeps the map consistent there. Unless it kept them ([`EvictedCells`](super::EvictedCells)):
/// run-length coded, they come back as they were; as states, each at its state's level.
#[derive(Clone, Debug)]
pub(crate) struct Window {
    /// Log-odds cells row-major from the window's lower-left cell; `None` once dropped.
    cells: Option<Box<[i16]>>,
    /// What the dropped cells left, when the grid keeps anything.
    packed: Option<Packed>,
    /// How many times this window's cells were dropped.
    drops: u32,
}

/// A dropped window's cells, packed.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Packed {
    /// The log-odds themselves, run-length coded.
    Values(Box<[Run]>),
    /// Each cell as one of three levels (index into `levels`), coded row by row against the row
    /// before ([`level_code`]) in a window `side` cells wide.
    Levels {
        levels: [i16; 3],
        side: usize,
        code: Box<[u8]>,
    },
}

/// `count` consecutive cells of log-odds `value`: four bytes, where a window's cells are mostly
/// long runs of unobserved, clamped free and clamped occupied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    value: i16,
    count: u16,
}

fn pack(cells: &[i16]) -> Box<[Run]> {
    let mut runs: Vec<Run> = Vec::new();
    for &value in cells {
        match runs.last_mut() {
            Some(run) if run.value == value && run.count < u16::MAX => run.count += 1,
            _ => runs.push(Run { value, count: 1 }),
        }
    }
    runs.into_boxed_slice()
}

/// Each cell's state as a level: 0 free, 1 occupied, 2 unknown.
fn levels_of(cells: &[i16], model: &LogOddsModel) -> Vec<Level> {
    (cells.iter())
        .map(|&value| match model.state(value) {
            CellState::Free => 0,
            CellState::Occupied => 1,
            CellState::Unknown => 2,
        })
        .collect()
}

impl Packed {
    fn unpack(&self) -> Box<[i16]> {
        match self {
            Packed::Values(runs) => (runs.iter())
                .flat_map(|r| std::iter::repeat_n(r.value, usize::from(r.count)))
                .collect(),
            Packed::Levels { levels, side, code } => (level_code::decode(code, *side).iter())
                .map(|&l| levels[usize::from(l)])
                .collect(),
        }
    }

    /// The value at `offset`, without unpacking the runs; a window of levels is decoded up to
    /// the offset's row.
    fn value_at(&self, offset: usize) -> Option<i16> {
        match self {
            Packed::Values(runs) => {
                let mut start = 0;
                runs.iter().find_map(|r| {
                    start += usize::from(r.count);
                    (offset < start).then_some(r.value)
                })
            }
            Packed::Levels { levels, side, code } => {
                let rows = (offset / (*side).max(1) + 1).min(*side);
                let decoded = level_code::decode_rows(code, *side, rows);
                decoded.get(offset).map(|&l| levels[usize::from(l)])
            }
        }
    }

    fn bytes(&self) -> usize {
        match self {
            Packed::Values(runs) => runs.len() * std::mem::size_of::<Run>(),
            Packed::Levels { levels, code, .. } => std::mem::size_of_val(levels) + code.len(),
        }
    }
}

/// What a window keeps of its cells as it drops them.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Keep {
    Nothing,
    /// The log-odds, exactly.
    Values,
    /// Each cell's state under this model, to come back at the clamp of its state: free at the
    /// model's lowest value, occupied at its highest, unknown unobserved. A kept free cell was
    /// free after every scan that saw it, so a stray hit of the revisit must not flip it, as it
    /// would one miss (measured: at one miss's strength the large floor's revisits lose a loop).
    States {
        model: LogOddsModel,
        side: usize,
    },
}

impl Window {
    pub(crate) fn new() -> Self {
        Self {
            cells: None,
            packed: None,
            drops: 0,
        }
    }

    pub(crate) fn cells(&self) -> Option<&[i16]> {
        self.cells.as_deref()
    }

    /// The cells, if the window has them.
    pub(crate) fn cells_if_any(&mut self) -> Option<&mut [i16]> {
        self.cells.as_deref_mut()
    }

    /// The cells, restored from their copy or (re)created unobserved when the window has none.
    pub(crate) fn cells_mut(&mut self, cells_per_window: usize) -> &mut [i16] {
        self.restore();
        self.cells
            .get_or_insert_with(|| vec![UNOBSERVED; cells_per_window].into_boxed_slice())
    }

    /// Forgets every value: the cells, all unobserved, and no packed copy.
    pub(crate) fn clear(&mut self, cells_per_window: usize) {
        self.packed = None;
        self.cells = Some(vec![UNOBSERVED; cells_per_window].into_boxed_slice());
    }

    /// Unpacks the cells kept packed (log-odds or states), if any; returns whether it did.
    pub(crate) fn restore(&mut self) -> bool {
        let Some(packed) = self.packed.take() else {
            return false;
        };
        self.cells = Some(packed.unpack());
        true
    }

    /// Drops the cells, keeping what `keep` says; returns whether there were any.
    pub(crate) fn drop_cells(&mut self, keep: Keep) -> bool {
        let Some(cells) = self.cells.take() else {
            return false;
        };
        self.packed = match keep {
            Keep::Nothing => None,
            Keep::Values => Some(Packed::Values(pack(&cells))),
            Keep::States { model, side } => Some(Packed::Levels {
                levels: [model.min, model.max, UNOBSERVED],
                side,
                code: level_code::encode(&levels_of(&cells, &model), side),
            }),
        };
        self.drops += 1;
        true
    }

    /// A copy of the cells kept packed, if that is how the window holds them.
    pub(crate) fn unpacked(&self) -> Option<Box<[i16]>> {
        self.packed.as_ref().map(Packed::unpack)
    }

    /// The log-odds at `offset`, from the cells or their packed copy; `None` when the window has
    /// neither (never touched, or dropped and forgotten).
    pub(crate) fn value_at(&self, offset: usize) -> Option<i16> {
        if let Some(cells) = &self.cells {
            return cells.get(offset).copied();
        }
        self.packed.as_ref()?.value_at(offset)
    }

    /// Bytes of the packed copy held now.
    pub(crate) fn packed_bytes(&self) -> usize {
        self.packed.as_ref().map_or(0, Packed::bytes)
    }

    pub(crate) fn info(&self, key: WindowKey) -> WindowInfo {
        WindowInfo {
            key,
            has_grid: self.cells.is_some(),
            drops: self.drops,
        }
    }
}

/// What a window is, seen from outside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WindowInfo {
    pub key: WindowKey,
    /// Whether the window holds its cells now.
    pub has_grid: bool,
    /// How many times its cells were dropped (a window dropped and revisited is a revisit).
    pub drops: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_cells_kept_as_runs_come_back_exactly() {
        // Long runs, single cells, and a run longer than a run's count holds.
        let mut cells = vec![UNOBSERVED; 70_000];
        cells[3] = -120;
        cells[4..900].fill(-400);
        cells[901] = 350;
        cells[69_999] = 7;
        let mut window = Window::new();
        window.cells_mut(cells.len()).copy_from_slice(&cells);
        assert!(window.drop_cells(Keep::Values));
        assert!(window.cells().is_none());
        assert_eq!(
            window.packed_bytes(),
            4 * 8,
            "runs: 3, 1, 896, 1, 1, 65535 + 3562, 1"
        );
        for offset in [0, 3, 4, 899, 900, 901, 65_000, 69_998, 69_999] {
            assert_eq!(window.value_at(offset), Some(cells[offset]), "{offset}");
        }
        assert_eq!(window.value_at(70_000), None);
        assert_eq!(window.unpacked().as_deref(), Some(&cells[..]));
        assert_eq!(window.cells_mut(cells.len()), &cells[..]);
        assert_eq!(
            (
                window.packed_bytes(),
                window.info(WindowKey { x: 0, y: 0 }).drops
            ),
            (0, 1)
        );

        // Forgotten cells come back unobserved.
        assert!(window.drop_cells(Keep::Nothing));
        assert_eq!((window.value_at(3), window.unpacked()), (None, None));
        assert!(!window.restore());
        assert!(window
            .cells_mut(cells.len())
            .iter()
            .all(|&v| v == UNOBSERVED));
    }

    #[test]
    fn dropped_cells_kept_as_states_come_back_at_their_states_clamp() {
        let model = super::super::GridSettings::default().log_odds_model();
        let (free, occupied) = (model.min, model.max);
        // Free, occupied and unknown (unobserved or undecided) cells in a window of 100 × 100.
        let mut cells = vec![UNOBSERVED; 10_000];
        cells[0] = -100; // between the thresholds: unknown
        cells[1..131].fill(-415); // one miss: free
        cells[131] = -2040;
        cells[132] = 868; // one hit: occupied
        cells[133] = 0;
        cells[9_999] = 3560;
        let mut window = Window::new();
        window.cells_mut(cells.len()).copy_from_slice(&cells);
        assert!(window.drop_cells(Keep::States { model, side: 100 }));
        // The three levels, then 156 bits: rows 0, 1, 2 and 99 coded (9, 24, 6, 21 bits), the
        // 96 rows like the one before a bit each.
        assert_eq!(window.packed_bytes(), 6 + 20);
        let expected: Vec<i16> = cells
            .iter()
            .map(|&v| match model.state(v) {
                CellState::Free => free,
                CellState::Occupied => occupied,
                CellState::Unknown => UNOBSERVED,
            })
            .collect();
        assert_eq!(&expected[..4], &[UNOBSERVED, free, free, free]);
        assert_eq!(&expected[130..134], &[free, free, occupied, UNOBSERVED]);
        for offset in [0, 1, 64, 65, 128, 130, 131, 132, 133, 5_000, 9_998, 9_999] {
            assert_eq!(window.value_at(offset), Some(expected[offset]), "{offset}");
        }
        assert_eq!(window.value_at(10_000), None);
        assert_eq!(window.unpacked().as_deref(), Some(&expected[..]));
        assert_eq!(window.cells_mut(cells.len()), &expected[..]);
        assert_eq!(window.packed_bytes(), 0);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// Kept as states, every cell of a window of any side reads and comes back at its
        /// state's level.
        #[test]
        fn states_round_trip_as_their_levels(
            side in 1usize..=40,
            runs in proptest::collection::vec((0u8..4, 1usize..150), 1..40),
        ) {
            let model = super::super::GridSettings::default().log_odds_model();
            // Runs of values in the three states and between the thresholds, laid row-major.
            let values = [UNOBSERVED, -2040, -415, -100, 0, 150, 868, 3560];
            let cells: Vec<i16> = runs
                .iter()
                .enumerate()
                .flat_map(|(i, &(kind, count))| {
                    let value = values[(usize::from(kind) * 2 + i % 2) % values.len()];
                    std::iter::repeat_n(value, count)
                })
                .cycle()
                .take(side * side)
                .collect();
            let level = |v: i16| match model.state(v) {
                CellState::Free => model.min,
                CellState::Occupied => model.max,
                CellState::Unknown => UNOBSERVED,
            };
            let expected: Vec<i16> = cells.iter().map(|&v| level(v)).collect();
            let mut window = Window::new();
            window.cells_mut(cells.len()).copy_from_slice(&cells);
            let keep = Keep::States { model, side };
            proptest::prop_assert!(window.drop_cells(keep));
            for (offset, &value) in expected.iter().enumerate() {
                proptest::prop_assert_eq!(window.value_at(offset), Some(value));
            }
            proptest::prop_assert_eq!(window.value_at(cells.len()), None);
            proptest::prop_assert_eq!(window.cells_mut(cells.len()), &expected[..]);
        }
    }
}
