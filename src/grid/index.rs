use serde::{Deserialize, Serialize};

pub use crate::geom::{CellIndex, CellRect};

/// A window's integer coordinates: window `(i, j)` holds cells `i·n .. (i+1)·n` on x and
/// likewise on y, for windows of `n × n` cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct WindowKey {
    pub x: i64,
    pub y: i64,
}

/// Where cells and windows lie in the world: the cell size and the window size. Cells map to
/// (window, cell within window) by floor division, so negative coordinates and seams are exact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowGeometry {
    cell_m: f64,
    window_cells: i64,
}

impl WindowGeometry {
    /// `cell_m` must be positive and `window_cells` at least 1 (checked by `GridConfig`).
    pub(crate) fn new(cell_m: f64, window_cells: u32) -> Self {
        Self {
            cell_m,
            window_cells: i64::from(window_cells),
        }
    }

    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    pub fn window_cells(&self) -> usize {
        self.window_cells as usize
    }

    /// Cells in one window.
    pub fn cells_per_window(&self) -> usize {
        self.window_cells() * self.window_cells()
    }

    /// A window's side, metres.
    pub fn window_m(&self) -> f64 {
        self.window_cells as f64 * self.cell_m
    }

    /// The cell containing a world point; points on an edge belong to the cell above or right.
    /// Non-finite coordinates saturate (floor of NaN gives cell 0), so callers check finiteness.
    pub fn cell_of_point(&self, point_in_world: [f64; 2]) -> CellIndex {
        CellIndex::of_point(point_in_world, self.cell_m)
    }

    /// World position of a cell's centre.
    pub fn cell_center(&self, cell: CellIndex) -> [f64; 2] {
        cell.center_m(self.cell_m)
    }

    /// The window holding a cell.
    pub fn window_of(&self, cell: CellIndex) -> WindowKey {
        WindowKey {
            x: cell.x.div_euclid(self.window_cells),
            y: cell.y.div_euclid(self.window_cells),
        }
    }

    /// The cell's offset in its window's storage: row-major from the window's lower-left cell.
    pub fn offset_in_window(&self, cell: CellIndex) -> usize {
        let col = cell.x.rem_euclid(self.window_cells);
        let row = cell.y.rem_euclid(self.window_cells);
        (row * self.window_cells + col) as usize
    }

    /// A row of `width` cells from `first` eastward, cut where it crosses into another window:
    /// each run's column in the row, its length and its first cell. Whoever walks a row of the
    /// map looks each window up once per run, not once per cell.
    pub fn row_spans(
        &self,
        first: CellIndex,
        width: usize,
    ) -> impl Iterator<Item = (usize, usize, CellIndex)> {
        let window_cells = self.window_cells;
        let mut col = 0;
        std::iter::from_fn(move || {
            (col < width).then(|| {
                let cell = CellIndex::new(first.x + col as i64, first.y);
                let span =
                    ((window_cells - cell.x.rem_euclid(window_cells)) as usize).min(width - col);
                let run = (col, span, cell);
                col += span;
                run
            })
        })
    }

    /// A window's lower-left cell.
    pub fn first_cell(&self, key: WindowKey) -> CellIndex {
        CellIndex::new(key.x * self.window_cells, key.y * self.window_cells)
    }

    /// The keys of the windows `rect` meets, row by row from its lower-left one.
    pub fn windows_over(&self, rect: CellRect) -> impl Iterator<Item = WindowKey> {
        let (lo, hi) = (self.window_of(rect.min), self.window_of(rect.max));
        (lo.y..=hi.y).flat_map(move |y| (lo.x..=hi.x).map(move |x| WindowKey { x, y }))
    }

    /// A window's cells.
    pub fn cells_of(&self, key: WindowKey) -> CellRect {
        let first = self.first_cell(key);
        let last = self.window_cells - 1;
        CellRect {
            min: first,
            max: CellIndex::new(first.x + last, first.y + last),
        }
    }

    /// Distance from a world point to the nearest point of a window's square, metres (0 inside).
    pub fn distance_to_window(&self, point_in_world: [f64; 2], key: WindowKey) -> f64 {
        let side_m = self.window_m();
        let gap = |p: f64, k: i64| {
            let lo = k as f64 * side_m;
            (lo - p).max(p - (lo + side_m)).max(0.0)
        };
        gap(point_in_world[0], key.x).hypot(gap(point_in_world[1], key.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_division_is_exact_for_negative_cells() {
        let g = WindowGeometry::new(0.1, 100);
        let cell = CellIndex::new(-1, -100);
        assert_eq!(g.window_of(cell), WindowKey { x: -1, y: -1 });
        assert_eq!(g.offset_in_window(cell), 99);
        let cell = CellIndex::new(-101, 100);
        assert_eq!(g.window_of(cell), WindowKey { x: -2, y: 1 });
        assert_eq!(g.offset_in_window(cell), 99);
        assert_eq!(
            g.first_cell(WindowKey { x: -2, y: 1 }),
            CellIndex::new(-200, 100)
        );
    }

    #[test]
    fn points_on_edges_belong_up_and_right() {
        let g = WindowGeometry::new(0.5, 4);
        assert_eq!(g.cell_of_point([0.0, -0.5]), CellIndex::new(0, -1));
        assert_eq!(g.cell_of_point([-0.25, 1.0]), CellIndex::new(-1, 2));
    }

    #[test]
    fn distance_to_window_is_zero_inside() {
        let g = WindowGeometry::new(0.5, 4);
        let key = WindowKey { x: 1, y: 0 };
        assert_eq!(g.distance_to_window([3.0, 1.0], key), 0.0);
        assert_eq!(g.distance_to_window([0.0, 1.0], key), 2.0);
        assert_eq!(g.distance_to_window([7.0, 6.0], key), 5.0);
    }
}
