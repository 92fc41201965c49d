//! The global skeleton, kept per window as chain codes: it outlives the grid's cells.

use std::cell::RefCell;

use crate::grid::{CellIndex, CellRect, WindowGeometry, WindowKey};
use crate::thinning::BitGrid;

use super::chain_code::{self, CodedCell};
use crate::fast_hash::FastMap;

/// Clearance is kept per skeleton cell in half cells, up to 254; this value means "at least
/// this far, or no obstacle in reach".
const CLEARANCE_SATURATED: u8 = u8::MAX;

/// A skeleton cell's free radius before it was measured (its window has kept its grid).
const FREE_RADIUS_UNMEASURED: u8 = u8::MAX;

/// The largest window side the store packs: a cell's offset in its window fits 16 bits.
pub const MAX_STORE_WINDOW_CELLS: u32 = 256;

/// The skeleton of every window touched, sparse: a window's skeleton cells with each one's
/// clearance in half cells and, once its window has dropped its grid, its free radius (see
/// [`free_radius_quarter_cells`](Self::free_radius_quarter_cells)), kept only where windows
/// forget their cells: a grid that keeps them (as runs or states) gives them back instead.
/// Each window is kept packed as chain codes ([`chain_code`]), a few bits a cell; the windows
/// in use are read from a small cache of decoded ones, scratch that the packed windows can
/// always rebuild.
#[derive(Clone, Debug)]
pub(crate) struct SkeletonStore {
    geometry: WindowGeometry,
    keeps_free_radii: bool,
    windows: FastMap<WindowKey, PackedWindow>,
    cache: RefCell<DecodedWindows>,
}

#[derive(Clone, Debug)]
struct PackedWindow {
    code: Box<[u8]>,
    cells: u32,
}

/// The most windows kept decoded: a thinned region and the chains walked out of it span a few.
const DECODED_WINDOWS: usize = 16;

/// Recently used windows, decoded: (offset, clearance, free radius) by offset, the free radius
/// [`FREE_RADIUS_UNMEASURED`] where none is kept. A window written is kept here newer than its
/// packed code (written back): the windows near the robot change scan after scan, and are
/// encoded once when they leave the cache rather than at every write.
#[derive(Clone, Debug, Default)]
struct DecodedWindows {
    entries: Vec<Decoded>,
    clock: u64,
    bytes_peak: usize,
}

#[derive(Clone, Debug)]
struct Decoded {
    key: WindowKey,
    used: u64,
    cells: Vec<CodedCell>,
    /// Newer than the window's packed code, which must be written from it before it goes.
    written: bool,
}

impl DecodedWindows {
    /// The entry of `key`, made the most recent; decoded by `decode` when absent, in place of
    /// the least recent entry that is not newer than its code when full (one always is).
    fn get(&mut self, key: WindowKey, decode: impl FnOnce() -> Vec<CodedCell>) -> &[CodedCell] {
        self.clock += 1;
        let i = match self.entries.iter().position(|e| e.key == key) {
            Some(i) => i,
            None => {
                let victim = (self.entries.len() >= DECODED_WINDOWS).then(|| {
                    self.least_recent(|e| !e.written)
                        .expect("put_written leaves an entry that is not newer than its code")
                });
                self.insert(victim, key, decode(), false)
            }
        };
        self.entries[i].used = self.clock;
        &self.entries[i].cells
    }

    /// Puts `cells`, just written, as `key`'s entry, first dropping the least recent entries
    /// until there is room and fewer than the limit less one are newer than their code (so a
    /// read always finds an entry to replace); returns those dropped that were newer.
    fn put_written(&mut self, key: WindowKey, cells: Vec<CodedCell>) -> Vec<Decoded> {
        self.clock += 1;
        // Superseded by `cells`, whatever it held.
        if let Some(i) = self.entries.iter().position(|e| e.key == key) {
            self.entries.swap_remove(i);
        }
        let mut dropped = Vec::new();
        loop {
            let written = self.entries.iter().filter(|e| e.written).count();
            let full = self.entries.len() >= DECODED_WINDOWS;
            if !full && written + 1 < DECODED_WINDOWS {
                break;
            }
            let i = (self.least_recent(|e| full || e.written)).expect("a full cache has entries");
            let old = self.entries.swap_remove(i);
            if old.written {
                dropped.push(old);
            }
        }
        self.insert(None, key, cells, true);
        dropped
    }

    /// The index of the least recently used entry that is `eligible`.
    fn least_recent(&self, eligible: impl Fn(&Decoded) -> bool) -> Option<usize> {
        (self.entries.iter().enumerate())
            .filter(|(_, e)| eligible(e))
            .min_by_key(|(_, e)| e.used)
            .map(|(i, _)| i)
    }

    /// Puts an entry at `at`, or at the end; its index.
    fn insert(
        &mut self,
        at: Option<usize>,
        key: WindowKey,
        mut cells: Vec<CodedCell>,
        written: bool,
    ) -> usize {
        cells.shrink_to_fit();
        let entry = Decoded {
            key,
            used: self.clock,
            cells,
            written,
        };
        let i = match at {
            Some(i) => {
                self.entries[i] = entry;
                i
            }
            None => {
                self.entries.push(entry);
                self.entries.len() - 1
            }
        };
        let bytes = self.bytes();
        self.bytes_peak = self.bytes_peak.max(bytes);
        i
    }

    fn forget(&mut self, key: WindowKey) {
        self.entries.retain(|e| e.key != key);
    }

    /// The entry of `key` when it is newer than the window's code.
    fn written(&self, key: WindowKey) -> Option<&[CodedCell]> {
        (self.entries.iter())
            .find(|e| e.key == key && e.written)
            .map(|e| e.cells.as_slice())
    }

    fn bytes(&self) -> usize {
        let cell = std::mem::size_of::<CodedCell>();
        self.entries.iter().map(|e| cell * e.cells.capacity()).sum()
    }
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
            cache: RefCell::default(),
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

    fn decode(&self, window: &PackedWindow) -> Vec<CodedCell> {
        let n = self.geometry.window_cells();
        let mut cells = chain_code::decode(&window.code, n, self.keeps_free_radii);
        if !self.keeps_free_radii {
            for cell in &mut cells {
                cell.2 = FREE_RADIUS_UNMEASURED;
            }
        }
        cells
    }

    /// `f` of window `key`'s cells, decoded; `None` for a window without skeleton. `f` runs
    /// while the cache is borrowed: it must not read the store.
    fn read<R>(&self, key: WindowKey, f: impl FnOnce(&[CodedCell]) -> R) -> Option<R> {
        let window = self.windows.get(&key)?;
        let mut cache = self.cache.borrow_mut();
        Some(f(cache.get(key, || self.decode(window))))
    }

    /// Keeps `cells` (sorted by offset) as window `key`'s skeleton.
    fn write(&mut self, key: WindowKey, cells: Vec<CodedCell>) {
        let cache = self.cache.get_mut();
        if cells.is_empty() {
            self.windows.remove(&key);
            cache.forget(key);
            return;
        }
        let count = cells.len() as u32;
        let window = self.windows.entry(key).or_insert(PackedWindow {
            code: Box::default(),
            cells: count,
        });
        window.cells = count;
        for evicted in cache.put_written(key, cells) {
            let n = self.geometry.window_cells();
            let code = chain_code::encode(&evicted.cells, n, self.keeps_free_radii);
            if let Some(window) = self.windows.get_mut(&evicted.key) {
                window.code = code;
            }
        }
    }

    /// The chain code window `key` is kept as, from its decoded cells where those are newer.
    fn code_len(&self, key: WindowKey, window: &PackedWindow) -> usize {
        let cache = self.cache.borrow();
        cache.written(key).map_or(window.code.len(), |cells| {
            chain_code::encode(cells, self.geometry.window_cells(), self.keeps_free_radii).len()
        })
    }

    /// The value of skeleton cell `cell` that `pick` takes, `None` off the skeleton.
    fn value_at(&self, cell: CellIndex, pick: impl Fn(&CodedCell) -> u8) -> Option<u8> {
        let (key, offset) = self.locate(cell);
        self.read(key, |cells| {
            let i = cells.binary_search_by_key(&offset, |c| c.0).ok()?;
            Some(pick(&cells[i]))
        })?
    }

    pub fn contains(&self, cell: CellIndex) -> bool {
        self.value_at(cell, |_| 0).is_some()
    }

    /// Clearance of a skeleton cell in metres (infinite where saturated), `None` off the skeleton.
    pub fn clearance_m(&self, cell: CellIndex) -> Option<f64> {
        let half_cells = self.value_at(cell, |c| c.1)?;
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
        let quarters = self.value_at(cell, |c| c.2)?;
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
        if !self.keeps_free_radii {
            return;
        }
        let most = 4.0 * f64::from(most_cells.min(63));
        let Some(mut cells) = self.read(key, <[CodedCell]>::to_vec) else {
            return;
        };
        for (offset, _, radius) in &mut cells {
            let cell = self.cell_of(key, *offset);
            *radius = free_sq_cells(cell)
                .map_or(most, |d2| (4.0 * (d2 as f64).sqrt()).floor().min(most))
                as u8;
        }
        self.write(key, cells);
    }

    /// Windows whose square meets `rect`, in key order.
    pub fn window_keys_over(&self, rect: CellRect) -> Vec<WindowKey> {
        self.geometry.windows_over(rect).collect()
    }

    /// Every skeleton cell in `rect`, in no particular order.
    pub fn cells_in(&self, rect: CellRect) -> Vec<CellIndex> {
        let mut found = Vec::new();
        for key in self.window_keys_over(rect) {
            self.read(key, |cells| {
                let inside = cells.iter().map(|c| self.cell_of(key, c.0));
                found.extend(inside.filter(|&c| rect.contains(c)));
            });
        }
        found
    }

    /// Every skeleton cell, in window-key order.
    pub fn all_cells(&self) -> Vec<CellIndex> {
        let mut windows: Vec<(&WindowKey, &PackedWindow)> = self.windows.iter().collect();
        windows.sort_unstable_by_key(|(key, _)| **key);
        let mut cells = Vec::with_capacity(self.cell_count());
        for (&key, _) in windows {
            self.read(key, |coded| {
                cells.extend(coded.iter().map(|c| self.cell_of(key, c.0)));
            });
        }
        cells
    }

    pub fn cell_count(&self) -> usize {
        self.windows.values().map(|w| w.cells as usize).sum()
    }

    /// Bytes of skeleton as stored: the hash map's buckets (key, packed window and a control
    /// byte each) and the chain codes.
    pub fn bytes(&self) -> usize {
        let per_bucket = std::mem::size_of::<WindowKey>() + std::mem::size_of::<PackedWindow>() + 1;
        self.windows.capacity() * per_bucket
            + (self.windows.iter())
                .map(|(&key, w)| self.code_len(key, w))
                .sum::<usize>()
    }

    /// The most bytes the decoded windows took at once (scratch, not in [`bytes`](Self::bytes)).
    pub fn decoded_bytes_peak(&self) -> usize {
        self.cache.borrow().bytes_peak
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
            let (c0, _) = raster.col_row(lo);
            let (c1, _) = raster.col_row(hi);
            for y in lo.y..=hi.y {
                let row = raster.row_of(y);
                for col in skeleton.ones_in_span(row, c0, c1) {
                    let x = raster.min.x + col as i64;
                    let clearance = half_cells(clearance_sq_cells(col, row), CLEARANCE_SATURATED);
                    let offset = ((y - first.y) * n + (x - first.x)) as u16;
                    fresh.push((offset, clearance, FREE_RADIUS_UNMEASURED));
                }
            }
            let old = self.read(key, <[CodedCell]>::to_vec).unwrap_or_default();
            let mut merged: Vec<CodedCell> = old
                .iter()
                .copied()
                .filter(|&(o, _, _)| !part.contains(self.cell_of(key, o)))
                .collect();
            merged.extend(fresh);
            merged.sort_unstable_by_key(|&(o, _, _)| o);
            if merged != old {
                self.write(key, merged);
            }
        }
    }

    /// Sets, in `dense` (which covers `raster` in image order), every skeleton cell of `raster`.
    pub fn fill(&self, raster: CellRect, dense: &mut BitGrid) {
        for cell in self.cells_in(raster) {
            let (col, row) = raster.col_row(cell);
            dense.set(col, row, true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// Writes and reads in any order: a read gives the last cells written, whether they
        /// are still decoded or were written back to the code when they left; the cache stays
        /// within its limit, with room for a read.
        #[test]
        fn a_written_window_reads_back_its_last_cells(
            ops in proptest::collection::vec((proptest::bool::ANY, 0i64..40), 1..300),
        ) {
            let mut cache = DecodedWindows::default();
            let mut packed: std::collections::HashMap<WindowKey, Vec<CodedCell>> =
                std::collections::HashMap::new();
            let mut latest = packed.clone();
            for (step, (write, x)) in ops.into_iter().enumerate() {
                let key = WindowKey { x, y: 0 };
                let cells = vec![(step as u16, 1, 2)];
                if write {
                    latest.insert(key, cells.clone());
                    for dropped in cache.put_written(key, cells) {
                        packed.insert(dropped.key, dropped.cells);
                    }
                } else if let Some(expected) = latest.get(&key) {
                    let read = cache.get(key, || packed[&key].clone()).to_vec();
                    proptest::prop_assert_eq!(&read, expected);
                }
                let written = cache.entries.iter().filter(|e| e.written).count();
                proptest::prop_assert!(cache.entries.len() <= DECODED_WINDOWS);
                proptest::prop_assert!(written < DECODED_WINDOWS);
            }
        }
    }

    /// A store of 10-cell windows holding the row y = 5 from x = 0 to 249 (25 windows, more
    /// than are kept decoded), each cell's clearance x cells, saturated past x = 100.
    fn row_store(keeps_free_radii: bool) -> SkeletonStore {
        let geometry = WindowGeometry::new(0.1, 10);
        let mut store = SkeletonStore::new(geometry, keeps_free_radii);
        let raster = CellRect {
            min: CellIndex::new(0, 0),
            max: CellIndex::new(249, 9),
        };
        let mut skeleton = BitGrid::new(250, 10);
        for x in 0..250 {
            skeleton.set(x, 4, true);
        }
        store.replace_zone(raster, raster, &skeleton, |col, _| {
            (col <= 100).then_some((col * col) as u64)
        });
        store
    }

    #[test]
    fn every_window_reads_back_after_the_decoded_ones_moved_on() {
        let store = row_store(false);
        assert_eq!(store.cell_count(), 250);
        assert_eq!(store.all_cells().len(), 250);
        // Every window in turn, twice: each read past the sixteenth decodes a dropped one again.
        for _ in 0..2 {
            for x in 0..250 {
                let cell = CellIndex::new(x, 5);
                assert!(store.contains(cell) && !store.contains(CellIndex::new(x, 4)));
                let expected = if x <= 100 {
                    (2 * x) as f64 * 0.5 * 0.1
                } else {
                    f64::INFINITY
                };
                assert_eq!(store.clearance_m(cell), Some(expected), "x = {x}");
                assert_eq!(store.free_radius_quarter_cells(cell), None);
            }
        }
        let rect = CellRect {
            min: CellIndex::new(95, 0),
            max: CellIndex::new(104, 9),
        };
        let mut inside = store.cells_in(rect);
        inside.sort_unstable();
        assert_eq!(
            inside,
            (95..105).map(|x| CellIndex::new(x, 5)).collect::<Vec<_>>()
        );
        assert!(store.decoded_bytes_peak() <= DECODED_WINDOWS * 10 * 4);
    }

    #[test]
    fn free_radii_are_kept_only_by_a_store_that_keeps_them() {
        // Window 20 (x 200..209) is among the decoded ones: its reads see the new radii.
        let key = WindowKey { x: 20, y: 0 };
        let radius = |cell: CellIndex| Some((cell.x - 198) as u64);
        let mut keeping = row_store(true);
        let mut not = row_store(false);
        assert_eq!(
            keeping.free_radius_quarter_cells(CellIndex::new(200, 5)),
            None
        );
        keeping.measure_free_radii(key, 40, radius);
        not.measure_free_radii(key, 40, radius);
        for x in 195..215 {
            let cell = CellIndex::new(x, 5);
            // 4 √(x − 198) quarter cells, rounded down.
            let expected = (200..210)
                .contains(&x)
                .then(|| (4.0 * ((x - 198) as f64).sqrt()).floor() as u8);
            assert_eq!(keeping.free_radius_quarter_cells(cell), expected, "x = {x}");
            assert_eq!(not.free_radius_quarter_cells(cell), None);
            assert_eq!(keeping.clearance_m(cell), not.clearance_m(cell));
        }
        assert!(keeping.bytes() > not.bytes());
    }
}
