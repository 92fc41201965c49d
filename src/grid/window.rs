use super::{WindowKey, UNOBSERVED};

/// One window of the grid: its cells while it has them, and what is remembered once they are
/// dropped.
///
/// A window whose cells were dropped stays in the hash as "visited, grid dropped". When a scan
/// touches it again its cells come back empty (every cell unobserved) and fill up from new scans
/// only: the old evidence is gone, and the caller's global topology, which outlives the grid, is
/// what keeps the map consistent there. Unless it kept them run-length coded
/// ([`EvictedCells::RunLength`](super::EvictedCells)): then they come back as they were.
#[derive(Clone, Debug)]
pub(crate) struct Window {
    /// Log-odds cells row-major from the window's lower-left cell; `None` once dropped.
    cells: Option<Box<[i16]>>,
    /// The dropped cells as runs of equal values, when the grid keeps them.
    packed: Option<Box<[Run]>>,
    /// How many times this window's cells were dropped.
    drops: u32,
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

fn unpack(runs: &[Run]) -> Box<[i16]> {
    runs.iter()
        .flat_map(|run| std::iter::repeat_n(run.value, usize::from(run.count)))
        .collect()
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

    /// The cells, restored from their runs or (re)created unobserved when the window has none.
    pub(crate) fn cells_mut(&mut self, cells_per_window: usize) -> &mut [i16] {
        self.restore();
        self.cells
            .get_or_insert_with(|| vec![UNOBSERVED; cells_per_window].into_boxed_slice())
    }

    /// Unpacks the cells kept run-length coded, if any; returns whether it did.
    pub(crate) fn restore(&mut self) -> bool {
        let Some(runs) = self.packed.take() else {
            return false;
        };
        self.cells = Some(unpack(&runs));
        true
    }

    /// Drops the cells, keeping them run-length coded when `keep`; returns whether there were
    /// any.
    pub(crate) fn drop_cells(&mut self, keep: bool) -> bool {
        let Some(cells) = self.cells.take() else {
            return false;
        };
        if keep {
            self.packed = Some(pack(&cells));
        }
        self.drops += 1;
        true
    }

    /// A copy of the cells kept run-length coded, if that is how the window holds them.
    pub(crate) fn unpacked(&self) -> Option<Box<[i16]>> {
        self.packed.as_deref().map(unpack)
    }

    /// The log-odds at `offset`, from the cells or their runs; `None` when the window has
    /// neither (never touched, or dropped and forgotten).
    pub(crate) fn value_at(&self, offset: usize) -> Option<i16> {
        if let Some(cells) = &self.cells {
            return cells.get(offset).copied();
        }
        let mut start = 0;
        for run in self.packed.as_deref()? {
            start += usize::from(run.count);
            if offset < start {
                return Some(run.value);
            }
        }
        None
    }

    /// Bytes of the run-length copy held now.
    pub(crate) fn packed_bytes(&self) -> usize {
        self.packed
            .as_ref()
            .map_or(0, |runs| runs.len() * std::mem::size_of::<Run>())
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
        assert!(window.drop_cells(true));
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
        assert!(window.drop_cells(false));
        assert_eq!((window.value_at(3), window.unpacked()), (None, None));
        assert!(!window.restore());
        assert!(window
            .cells_mut(cells.len())
            .iter()
            .all(|&v| v == UNOBSERVED));
    }
}
