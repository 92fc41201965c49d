//! Extraction of a rectangle of cells as bit rasters, the input of thinning.

use crate::geom::{CellState, RasterFrame, MAX_RASTER_CELLS};
use crate::thinning::BitGrid;

use super::window::Window;
use super::{CellIndex, CellRect, GridError, LogOddsModel, OccupancyGrid, WindowKey, UNOBSERVED};

/// A rectangle of the grid as three bit rasters in image order (row 0 = top = largest y).
/// Every cell is set in exactly one of `free`, `occupied` and `unknown`.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalRaster {
    /// Where the raster lies in the world.
    pub frame: RasterFrame,
    /// The grid cells it covers: column 0 is `cells.min.x`, row 0 is `cells.max.y`.
    pub cells: CellRect,
    pub free: BitGrid,
    pub occupied: BitGrid,
    /// Cells never observed, dropped, or between the thresholds.
    pub unknown: BitGrid,
}

impl LocalRaster {
    /// The holes of the raster's free space (see [`holes`](super::holes)).
    pub fn holes(&self) -> super::Holes {
        super::holes(&self.free, &self.occupied)
    }

    /// The grid cell at (`col`, `row`) of the raster.
    pub fn cell_at(&self, col: usize, row: usize) -> CellIndex {
        self.cells.cell_at(col, row)
    }

    /// The state at (`col`, `row`), `None` outside the raster.
    pub fn state(&self, col: usize, row: usize) -> Option<CellState> {
        if self.free.get(col, row) {
            Some(CellState::Free)
        } else if self.occupied.get(col, row) {
            Some(CellState::Occupied)
        } else if self.unknown.get(col, row) {
            Some(CellState::Unknown)
        } else {
            None
        }
    }

    /// Every cell's state, row-major in image order (row 0 the top), unknown where unset.
    pub fn states(&self) -> Vec<CellState> {
        let (width, height) = (self.frame.width, self.frame.height);
        (0..width * height)
            .map(|i| {
                self.state(i % width, i / width)
                    .unwrap_or(CellState::Unknown)
            })
            .collect()
    }

    /// The raster as ASCII art: `#` occupied, `.` free, `?` unknown, one line a row.
    pub fn to_ascii(&self) -> String {
        let mut out = String::with_capacity((self.frame.width + 1) * self.frame.height);
        for row in 0..self.frame.height {
            for col in 0..self.frame.width {
                out.push(match self.state(col, row) {
                    Some(CellState::Free) => '.',
                    Some(CellState::Occupied) => '#',
                    _ => '?',
                });
            }
            out.push('\n');
        }
        out
    }
}

/// Sets the bits of `values` (cells from column `col` on) in the free, occupied and unknown rows,
/// one destination word at a time and without a branch per cell.
fn classify_span(model: &LogOddsModel, values: &[i16], col: usize, rows: [&mut [u64]; 3]) {
    let [free_row, occupied_row, unknown_row] = rows;
    // Free is `UNOBSERVED < value < free_below`: one unsigned comparison after moving the
    // sentinel to zero.
    let free_span = model.free_below.wrapping_sub(UNOBSERVED + 1) as u16;
    let mut c = col;
    let mut rest = values;
    while !rest.is_empty() {
        let shift = c % 64;
        let (chunk, tail) = rest.split_at((64 - shift).min(rest.len()));
        let (mut free, mut occupied) = (0u64, 0u64);
        for (i, &value) in chunk.iter().enumerate() {
            let is_free = (value.wrapping_sub(UNOBSERVED + 1) as u16) < free_span;
            free |= u64::from(is_free) << i;
            occupied |= u64::from(model.is_occupied(value)) << i;
        }
        let span_mask = u64::MAX >> (64 - chunk.len());
        if let (Some(f), Some(o), Some(u)) = (
            free_row.get_mut(c / 64),
            occupied_row.get_mut(c / 64),
            unknown_row.get_mut(c / 64),
        ) {
            *f |= free << shift;
            *o |= occupied << shift;
            *u |= (!(free | occupied) & span_mask) << shift;
        }
        c += chunk.len();
        rest = tail;
    }
}

impl OccupancyGrid {
    /// The cells from `min` to `max` (both included) as free, occupied and unknown rasters.
    /// Window seams are invisible here: the raster is filled one window span of a row at a time.
    pub fn region(&self, min: CellIndex, max: CellIndex) -> Result<LocalRaster, GridError> {
        if min.x > max.x || min.y > max.y {
            return Err(GridError::EmptyRegion { min, max });
        }
        let cells = CellRect { min, max };
        let count = u128::from(cells.width()) * u128::from(cells.height());
        if count > MAX_RASTER_CELLS as u128 {
            return Err(GridError::RegionTooLarge {
                min,
                max,
                cells: count,
                limit: MAX_RASTER_CELLS,
            });
        }
        let (width, height) = (cells.width() as usize, cells.height() as usize);
        let mut free = BitGrid::new(width, height);
        let mut occupied = BitGrid::new(width, height);
        let mut unknown = BitGrid::new(width, height);
        let geometry = &self.config.geometry;
        let model = &self.config.model;
        // Windows whose cells are kept packed (log-odds or states), unpacked once for this region.
        let mut unpacked: Vec<(WindowKey, Box<[i16]>)> = Vec::new();
        for row in 0..height {
            let row_first = CellIndex::new(min.x, cells.y_of(row));
            for (col, span, first) in geometry.row_spans(row_first, width) {
                let values = self.span_values(first, span, &mut unpacked);
                let rows = [
                    free.row_words_mut(row),
                    occupied.row_words_mut(row),
                    unknown.row_words_mut(row),
                ];
                match values {
                    Some(values) => classify_span(model, values, col, rows),
                    None => {
                        for c in col..col + span {
                            rows[2][c / 64] |= 1 << (c % 64);
                        }
                    }
                }
            }
        }
        Ok(LocalRaster {
            frame: RasterFrame {
                width,
                height,
                resolution_m: geometry.cell_m(),
                origin_m: [
                    min.x as f64 * geometry.cell_m(),
                    min.y as f64 * geometry.cell_m(),
                ],
            },
            cells,
            free,
            occupied,
            unknown,
        })
    }

    /// The values of `span` cells of one window from `first`; `None` where no window holds them.
    /// A packed window is unpacked into `unpacked` the first time a span of it is read.
    fn span_values<'a>(
        &'a self,
        first: CellIndex,
        span: usize,
        unpacked: &'a mut Vec<(WindowKey, Box<[i16]>)>,
    ) -> Option<&'a [i16]> {
        let geometry = &self.config.geometry;
        let offset = geometry.offset_in_window(first);
        let key = geometry.window_of(first);
        let window = self.windows.get(&key);
        if window.is_some_and(|w| w.cells().is_none()) && !unpacked.iter().any(|(k, _)| *k == key) {
            if let Some(cells) = window.and_then(Window::unpacked) {
                unpacked.push((key, cells));
            }
        }
        window
            .and_then(|w| w.cells())
            .or_else(|| {
                unpacked
                    .iter()
                    .find(|(k, _)| *k == key)
                    .map(|(_, c)| &c[..])
            })
            .and_then(|c| c.get(offset..offset + span))
    }

    /// The square of cells within `radius_m` of a world point (on each axis), for the local
    /// region around the robot.
    pub fn cells_around(&self, point_in_world: [f64; 2], radius_m: f64) -> CellRect {
        let geometry = &self.config.geometry;
        CellRect {
            min: geometry
                .cell_of_point([point_in_world[0] - radius_m, point_in_world[1] - radius_m]),
            max: geometry
                .cell_of_point([point_in_world[0] + radius_m, point_in_world[1] + radius_m]),
        }
    }
}

/// The unknown cells of `grid` on `frame` (a frame on the grid's lattice); `None` for an empty
/// frame.
pub fn unknown_on(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<BitGrid> {
    let (min, max) = cells_of(grid, frame)?;
    grid.region(min, max).ok().map(|r| r.unknown)
}

/// The known (free or occupied) cells of `grid` on `frame`.
pub fn known_on(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<BitGrid> {
    let mut known = unknown_on(grid, frame)?;
    known.invert();
    Some(known)
}

fn cells_of(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<(CellIndex, CellIndex)> {
    if frame.width == 0 || frame.height == 0 {
        return None;
    }
    let cell_m = grid.geometry().cell_m();
    let min = CellIndex::new(
        (frame.origin_m[0] / cell_m).round() as i64,
        (frame.origin_m[1] / cell_m).round() as i64,
    );
    let max = CellIndex::new(
        min.x + frame.width as i64 - 1,
        min.y + frame.height as i64 - 1,
    );
    Some((min, max))
}
