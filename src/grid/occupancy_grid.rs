use crate::fast_hash::FastMap;
use crate::geom::CellState;

use super::window::{Keep, Window};
use super::{
    CellIndex, CellRect, EvictedCells, GridConfig, WindowGeometry, WindowInfo, WindowKey,
    UNOBSERVED,
};

/// The occupancy grid: log-odds cells in square windows, created on first touch in a hash map
/// keyed by the window's integer coordinates, so the map grows wherever the robot goes and
/// windows far from it can drop their cells.
#[derive(Clone)]
pub struct OccupancyGrid {
    pub(super) config: GridConfig,
    pub(super) windows: FastMap<WindowKey, Window>,
    /// Reused by every insertion so that steady-state insertion does not allocate.
    pub(super) scratch: ScanScratch,
}

/// How much memory the grid's cells take.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct GridMemory {
    /// Windows ever touched, with or without cells now.
    pub windows_total: usize,
    /// Windows holding their cells now.
    pub windows_with_grid: usize,
    /// Bytes of cells held now (cell storage only, not the hash map's own overhead).
    pub grid_bytes: usize,
    /// Bytes the cells of every window touched would take if none were dropped.
    pub grid_bytes_full: usize,
    /// Bytes of the run-length copies evicted windows hold now (0 unless they keep them).
    pub evicted_bytes: usize,
}

impl OccupancyGrid {
    pub fn new(config: GridConfig) -> Self {
        Self {
            config,
            windows: FastMap::default(),
            scratch: ScanScratch::default(),
        }
    }

    pub fn config(&self) -> &GridConfig {
        &self.config
    }

    pub fn geometry(&self) -> &WindowGeometry {
        &self.config.geometry
    }

    /// A cell's quantized log-odds; [`UNOBSERVED`] where never observed or dropped and
    /// forgotten (cells kept run-length coded read as they were, cells kept as states at their
    /// state's clamp, unknown ones unobserved).
    pub fn log_odds(&self, cell: CellIndex) -> i16 {
        let geometry = &self.config.geometry;
        self.windows
            .get(&geometry.window_of(cell))
            .and_then(|w| w.value_at(geometry.offset_in_window(cell)))
            .unwrap_or(UNOBSERVED)
    }

    /// A cell's state for thinning.
    pub fn state(&self, cell: CellIndex) -> CellState {
        self.config.model.state(self.log_odds(cell))
    }

    /// A cell's occupancy probability, or `None` where [`log_odds`](Self::log_odds) is
    /// [`UNOBSERVED`].
    pub fn probability(&self, cell: CellIndex) -> Option<f64> {
        self.config.model.probability(self.log_odds(cell))
    }

    /// The windows holding cells that [`insert_scan`](Self::insert_scan) from a robot at
    /// `point_in_world` would drop after the scan (none without `evict_far_windows`), sorted: a
    /// caller can read them one last time.
    pub fn windows_to_evict(&self, point_in_world: [f64; 2]) -> Vec<WindowKey> {
        if !self.config.evict_far_windows {
            return Vec::new();
        }
        let geometry = self.config.geometry;
        let radius = self.config.keep_radius_m;
        let mut keys: Vec<WindowKey> = self
            .windows
            .iter()
            .filter(|(key, w)| {
                w.cells().is_some() && geometry.distance_to_window(point_in_world, **key) > radius
            })
            .map(|(key, _)| *key)
            .collect();
        keys.sort_unstable();
        keys
    }

    /// Drops the cells of every window farther than `keep_radius_m` from `point_in_world`
    /// (distance to the nearest point of the window); returns how many windows dropped them.
    pub fn evict_far_from(&mut self, point_in_world: [f64; 2], keep_radius_m: f64) -> usize {
        let geometry = self.config.geometry;
        let keep = match self.config.evicted_cells {
            EvictedCells::Forget => Keep::Nothing,
            EvictedCells::RunLength => Keep::Values,
            EvictedCells::States => Keep::States {
                model: self.config.model,
                side: geometry.window_cells(),
            },
        };
        // Counting only: the order of this walk reaches no output.
        self.windows
            .iter_mut()
            .filter(|(key, _)| geometry.distance_to_window(point_in_world, **key) > keep_radius_m)
            .map(|(_, window)| usize::from(window.drop_cells(keep)))
            .sum()
    }

    /// Gives back a grid, every cell unobserved, to each window meeting `rect` that dropped
    /// and forgot its cells; returns how many. (A window never touched stays untouched: there
    /// is nothing to give back.)
    pub fn revive_over(&mut self, rect: CellRect) -> usize {
        let cells_per_window = self.config.geometry.cells_per_window();
        self.count_over(rect, |key, window| {
            let forgot = window.cells().is_none() && window.info(key).drops > 0;
            if forgot {
                window.cells_mut(cells_per_window);
            }
            forgot
        })
    }

    /// Unpacks the run-length copies of the windows that meet `rect`, so that they can be
    /// written; returns how many it unpacked.
    pub fn restore_over(&mut self, rect: CellRect) -> usize {
        self.count_over(rect, |_, window| window.restore())
    }

    /// Calls `f` on every existing window meeting `rect`; how many times it returned true.
    fn count_over(
        &mut self,
        rect: CellRect,
        mut f: impl FnMut(WindowKey, &mut Window) -> bool,
    ) -> usize {
        let geometry = self.config.geometry;
        let (lo, hi) = (geometry.window_of(rect.min), geometry.window_of(rect.max));
        let mut count = 0;
        for y in lo.y..=hi.y {
            for x in lo.x..=hi.x {
                let key = WindowKey { x, y };
                if let Some(window) = self.windows.get_mut(&key) {
                    count += usize::from(f(key, window));
                }
            }
        }
        count
    }

    /// What is known of one window, `None` if it was never touched.
    pub fn window_info(&self, key: WindowKey) -> Option<WindowInfo> {
        self.windows.get(&key).map(|w| w.info(key))
    }

    /// Marks free, at the clamp, the cells of window `key` that are unobserved and set in `free`
    /// (one flag per cell, row-major from the window's lower-left cell); a window without cells
    /// is left alone (a window that kept its cells needs no seeding). At the clamp, not as one
    /// miss would: the cell was free after every scan that saw it, and one stray hit of the
    /// revisit near a wall would flip a one-miss cell to occupied, narrowing the free space the
    /// batch grid keeps (measured on the large floor: 73 cycles at one miss, 74 at the clamp,
    /// against batch's 78). Returns how many cells it marked.
    pub fn seed_free(&mut self, key: WindowKey, free: &[bool]) -> usize {
        let model = self.config.model;
        let Some(cells) = self.windows.get_mut(&key).and_then(Window::cells_if_any) else {
            return 0;
        };
        let mut marked = 0;
        for (value, _) in cells
            .iter_mut()
            .zip(free)
            .filter(|(v, &f)| f && **v == UNOBSERVED)
        {
            *value = model.min;
            marked += 1;
        }
        marked
    }

    pub fn memory(&self) -> GridMemory {
        let windows_total = self.windows.len();
        let windows_with_grid = self
            .windows
            .values()
            .filter(|w| w.cells().is_some())
            .count();
        let window_bytes = self.config.geometry.cells_per_window() * std::mem::size_of::<i16>();
        GridMemory {
            windows_total,
            windows_with_grid,
            grid_bytes: windows_with_grid * window_bytes,
            grid_bytes_full: windows_total * window_bytes,
            evicted_bytes: self.windows.values().map(Window::packed_bytes).sum(),
        }
    }

    /// Every window touched, sorted by key.
    pub fn windows(&self) -> Vec<WindowInfo> {
        let mut infos: Vec<WindowInfo> = self.windows.iter().map(|(k, w)| w.info(*k)).collect();
        infos.sort_unstable_by_key(|info| info.key);
        infos
    }
}

/// A summary: the cells themselves would be megabytes, and the hash's order is not stable.
impl std::fmt::Debug for OccupancyGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OccupancyGrid")
            .field("settings", &self.config.settings)
            .field("memory", &self.memory())
            .finish_non_exhaustive()
    }
}

/// One beam of a scan as insertion walks it.
#[derive(Clone, Copy, Debug)]
pub(super) struct BeamEnd {
    /// Where the walk ends, relative to the laser's cell, in cells.
    pub(super) end: [f64; 2],
    /// Whether it ends in a return (else it is a no-return's clearing).
    pub(super) hit: bool,
    /// The beam's index in its scan.
    pub(super) beam: usize,
    /// Its length, cells.
    pub(super) length_cells: f64,
}

/// Per-scan working memory, kept between scans.
#[derive(Clone, Debug, Default)]
pub(super) struct ScanScratch {
    /// The beams walked, in scan order.
    pub(super) ends: Vec<BeamEnd>,
    /// One flag byte per cell of the scan's bounding rectangle, row-major from its lower left.
    pub(super) flags: Vec<u8>,
}
