use super::{WindowKey, UNOBSERVED};

/// One window of the grid: its cells while it has them, and what is remembered once they are
/// dropped.
///
/// A window whose cells were dropped stays in the hash as "visited, grid dropped". When a scan
/// touches it again its cells come back empty (every cell unobserved) and fill up from new scans
/// only: the old evidence is gone, and the caller's global topology, which outlives the grid, is
/// what keeps the map consistent there.
#[derive(Clone, Debug)]
pub(crate) struct Window {
    /// Log-odds cells row-major from the window's lower-left cell; `None` once dropped.
    cells: Option<Box<[i16]>>,
    /// How many times this window's cells were dropped.
    drops: u32,
}

impl Window {
    pub(crate) fn new() -> Self {
        Self {
            cells: None,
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

    /// The cells, (re)created unobserved when the window has none.
    pub(crate) fn cells_mut(&mut self, cells_per_window: usize) -> &mut [i16] {
        self.cells
            .get_or_insert_with(|| vec![UNOBSERVED; cells_per_window].into_boxed_slice())
    }

    /// Drops the cells; returns whether there were any.
    pub(crate) fn drop_cells(&mut self) -> bool {
        let had = self.cells.take().is_some();
        self.drops += u32::from(had);
        had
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
