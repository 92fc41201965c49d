//! The global skeleton, kept per window as sorted cell offsets: it outlives the grid's cells.

use crate::grid::{CellIndex, CellRect, WindowGeometry, WindowKey};
use crate::thinning::BitGrid;

use super::fast_hash::FastMap;

/// Clearance is kept per skeleton cell in half cells, one byte; this value means "at least this
/// far, or no obstacle in reach".
const CLEARANCE_SATURATED: u8 = u8::MAX;

/// A skeleton cell's free radius before it was measured (its window has kept its grid).
const FREE_RADIUS_UNMEASURED: u8 = u8::MAX;

/// The largest window side the store packs: a cell's offset in its window fits 16 bits.
pub const MAX_STORE_WINDOW_CELLS: u32 = 256;

/// The skeleton of every window touched, sparse: a window's skeleton cells as sorted 16-bit
/// offsets (row-major from its lower-left cell), each one's clearance in half cells and, once
/// its window has dropped its grid, its free radius (see
/// [`free_radius_quarter_cells`](Self::free_radius_quarter_cells)), kept only where windows
/// forget their cells: a grid that keeps them (as runs or states) gives them back instead.
/// Four bytes a skeleton cell (three without free radii), against two bytes a grid cell for the
/// whole window.
#[derive(Clone, Debug)]
pub(crate) struct SkeletonStore {
    geometry: WindowGeometry,
    keeps_free_radii: bool,
    windows: FastMap<WindowKey, WindowSkeleton>,
}

#[derive(Clone, Debug, Default)]
struct WindowSkeleton {
    offsets: Vec<u16>,
    clearance: Vec<u8>,
    /// In quarter cells, rounded down; empty when the store keeps none.
    free_radius: Vec<u8>,
}

/// A distance in cells² as half cells in a byte, `saturated` where there is none.
fn half_cells(distance_sq_cells: Option<u64>, saturated: u8) -> u8 {
    distance_sq_cells.map_or(saturated, |d2| {
        ((d2 as f64).sqrt() * 2.0).round().min(254.0) as u8
    })
}

impl SkeletonStore {
    pub fn new(geometry: WindowGeometry, keeps_free_radii: bool) -> Self {
        Self {
            geometry,
            keeps_free_radii,
            windows: FastMap::default(),
        }
    }

    fn locate(&self, cell: CellIndex) -> (WindowKey, u16) {
        // In range: window sides are at most MAX_STORE_WINDOW_CELLS (checked by MappingConfig).
        let offset = self.geometry.offset_in_window(cell) as u16;
        (self.geometry.window_of(cell), offset)
    }

    fn cell_of(&self, key: WindowKey, offset: u16) -> CellIndex {
        let n = self.geometry.window_cells() as i64;
        let first = self.geometry.first_cell(key);
        CellIndex::new(
            first.x + i64::from(offset) % n,
            first.y + i64::from(offset) / n,
        )
    }

    pub fn contains(&self, cell: CellIndex) -> bool {
        let (key, offset) = self.locate(cell);
        self.windows
            .get(&key)
            .is_some_and(|w| w.offsets.binary_search(&offset).is_ok())
    }

    /// Clearance of a skeleton cell in metres (infinite where saturated), `None` off the skeleton.
    pub fn clearance_m(&self, cell: CellIndex) -> Option<f64> {
        let (key, offset) = self.locate(cell);
        let window = self.windows.get(&key)?;
        let i = window.offsets.binary_search(&offset).ok()?;
        let half_cells = *window.clearance.get(i)?;
        Some(if half_cells == CLEARANCE_SATURATED {
            f64::INFINITY
        } else {
            f64::from(half_cells) * 0.5 * self.geometry.cell_m()
        })
    }

    /// Distance from a skeleton cell to the nearest cell that was not free (occupied or
    /// unknown) when its window dropped its grid, in quarter cells rounded down: every cell
    /// strictly nearer was free. `None` off the skeleton or before the window dropped its grid.
    pub fn free_radius_quarter_cells(&self, cell: CellIndex) -> Option<u8> {
        let (key, offset) = self.locate(cell);
        let window = self.windows.get(&key)?;
        let i = window.offsets.binary_search(&offset).ok()?;
        let quarters = *window.free_radius.get(i)?;
        (quarters != FREE_RADIUS_UNMEASURED).then_some(quarters)
    }

    /// Measures the free radius of every skeleton cell of window `key`: `free_sq_cells(cell)`
    /// is the squared distance in cells to the nearest cell that is not free, `None` for none in
    /// reach; both are kept up to `most_cells` (at most 63).
    pub fn measure_free_radii(
        &mut self,
        key: WindowKey,
        most_cells: u8,
        free_sq_cells: impl Fn(CellIndex) -> Option<u64>,
    ) {
        let most = 4.0 * f64::from(most_cells.min(63));
        let n = self.geometry.window_cells() as i64;
        let first = self.geometry.first_cell(key);
        let Some(window) = self.windows.get_mut(&key) else {
            return;
        };
        for (radius, &o) in window.free_radius.iter_mut().zip(&window.offsets) {
            let cell = CellIndex::new(first.x + i64::from(o) % n, first.y + i64::from(o) / n);
            *radius = free_sq_cells(cell)
                .map_or(most, |d2| (4.0 * (d2 as f64).sqrt()).floor().min(most))
                as u8;
        }
    }

    /// Windows whose square meets `rect`, in key order.
    pub fn window_keys_over(&self, rect: CellRect) -> Vec<WindowKey> {
        let (lo, hi) = (
            self.geometry.window_of(rect.min),
            self.geometry.window_of(rect.max),
        );
        (lo.y..=hi.y)
            .flat_map(|y| (lo.x..=hi.x).map(move |x| WindowKey { x, y }))
            .collect()
    }

    /// Every skeleton cell in `rect`, in no particular order.
    pub fn cells_in(&self, rect: CellRect) -> impl Iterator<Item = CellIndex> + '_ {
        self.window_keys_over(rect)
            .into_iter()
            .flat_map(move |key| {
                self.windows
                    .get(&key)
                    .into_iter()
                    .flat_map(move |w| w.offsets.iter().map(move |&o| self.cell_of(key, o)))
                    .filter(move |&c| rect.contains(c))
            })
    }

    /// Every skeleton cell, in window-key order.
    pub fn all_cells(&self) -> Vec<CellIndex> {
        let mut windows: Vec<(&WindowKey, &WindowSkeleton)> = self.windows.iter().collect();
        windows.sort_unstable_by_key(|(key, _)| **key);
        windows
            .into_iter()
            .flat_map(|(&key, w)| w.offsets.iter().map(move |&o| self.cell_of(key, o)))
            .collect()
    }

    pub fn cell_count(&self) -> usize {
        self.windows.values().map(|w| w.offsets.len()).sum()
    }

    /// Bytes of skeleton as allocated: the hash map's buckets (key, three vectors and a control
    /// byte each) and the offsets', clearances' and free radii's capacity.
    pub fn bytes(&self) -> usize {
        let per_bucket =
            std::mem::size_of::<WindowKey>() + std::mem::size_of::<WindowSkeleton>() + 1;
        self.windows.capacity() * per_bucket
            + self
                .windows
                .values()
                .map(|w| {
                    2 * w.offsets.capacity() + w.clearance.capacity() + w.free_radius.capacity()
                })
                .sum::<usize>()
    }

    /// Replaces the skeleton in `zone` by the set cells of `skeleton` there. `skeleton` covers
    /// `raster` (image order: row 0 is `raster.max.y`), which must contain `zone`;
    /// `clearance_sq_cells(col, row)` gives each new cell's squared clearance in cells².
    pub fn replace_zone(
        &mut self,
        zone: CellRect,
        raster: CellRect,
        skeleton: &BitGrid,
        clearance_sq_cells: impl Fn(usize, usize) -> Option<u64>,
    ) {
        let n = self.geometry.window_cells() as i64;
        for key in self.window_keys_over(zone) {
            let window_rect = self.geometry.cells_of(key);
            let first = window_rect.min;
            let lo = CellIndex::new(
                zone.min.x.max(window_rect.min.x),
                zone.min.y.max(window_rect.min.y),
            );
            let hi = CellIndex::new(
                zone.max.x.min(window_rect.max.x),
                zone.max.y.min(window_rect.max.y),
            );
            let part = CellRect { min: lo, max: hi };
            let mut fresh: Vec<(u16, u8, u8)> = Vec::new();
            for y in lo.y..=hi.y {
                let row = (raster.max.y - y) as usize;
                for x in lo.x..=hi.x {
                    let col = (x - raster.min.x) as usize;
                    if skeleton.get(col, row) {
                        let clearance =
                            half_cells(clearance_sq_cells(col, row), CLEARANCE_SATURATED);
                        let offset = ((y - first.y) * n + (x - first.x)) as u16;
                        fresh.push((offset, clearance, FREE_RADIUS_UNMEASURED));
                    }
                }
            }
            let window = self.windows.entry(key).or_default();
            let mut merged: Vec<(u16, u8, u8)> = (window.offsets.iter())
                .zip(&window.clearance)
                .enumerate()
                .map(|(i, (&o, &c))| {
                    let f = window.free_radius.get(i);
                    (o, c, f.copied().unwrap_or(FREE_RADIUS_UNMEASURED))
                })
                .filter(|&(o, _, _)| {
                    let cell =
                        CellIndex::new(first.x + i64::from(o) % n, first.y + i64::from(o) / n);
                    !part.contains(cell)
                })
                .collect();
            merged.extend(fresh);
            merged.sort_unstable_by_key(|&(o, _, _)| o);
            window.offsets = merged.iter().map(|&(o, _, _)| o).collect();
            window.clearance = merged.iter().map(|&(_, c, _)| c).collect();
            if self.keeps_free_radii {
                window.free_radius = merged.iter().map(|&(_, _, f)| f).collect();
            }
            if window.offsets.is_empty() {
                self.windows.remove(&key);
            }
        }
    }

    /// Sets, in `dense` (which covers `raster` in image order), every skeleton cell of `raster`.
    pub fn fill(&self, raster: CellRect, dense: &mut BitGrid) {
        for cell in self.cells_in(raster) {
            dense.set(
                (cell.x - raster.min.x) as usize,
                (raster.max.y - cell.y) as usize,
                true,
            );
        }
    }
}
