//! The one cell space. Three frames meet here, with the only conversions between them:
//!
//! - the world, metres, x east and y north;
//! - grid cells ([`CellIndex`]): integers, x east and y north, cell `(i, j)` covering
//!   `[i·cell_m, (i+1)·cell_m) × [j·cell_m, (j+1)·cell_m)`;
//! - raster cells ([`Cell`], or `(col, row)`): image order, column east and row 0 at the top
//!   (largest y), rows going south, as PGM and map_server images and Zhang-Suen's p2 (north =
//!   row − 1, as in OpenCV) have them.
//!
//! No other file flips y. The eight-neighbour table and the rule that links two skeleton cells
//! live here too, so that the incremental map, the batch map and the truth draw one graph from
//! the same cells.

use serde::{Deserialize, Serialize};

/// The largest raster any reader or region accepts (cells), checked before allocating: 10^8
/// cells is a 1 km × 1 km map at 10 cm, far beyond any building, and 100 MB as bytes. Below
/// 2³², so a [`Cell`]'s column and row fit `u32`.
pub const MAX_RASTER_CELLS: usize = 100_000_000;

/// What a grid cell is, for thinning and drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CellState {
    Free,
    Occupied,
    Unknown,
}

/// Where a raster of `width × height` square cells lies in the world.
///
/// Rasters are stored in image order: row 0 is the top row (largest y), columns run with +x.
/// `origin_m` is the world position of the lower-left corner of the lower-left cell
/// (`col 0, row height − 1`), which is the map_server convention.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RasterFrame {
    pub width: usize,
    pub height: usize,
    pub resolution_m: f64,
    pub origin_m: [f64; 2],
}

impl RasterFrame {
    /// World position of the centre of cell (`col`, `row`).
    pub fn cell_center_in_world(&self, col: usize, row: usize) -> [f64; 2] {
        [
            self.origin_m[0] + (col as f64 + 0.5) * self.resolution_m,
            self.origin_m[1] + (self.row_from_bottom(row) as f64 + 0.5) * self.resolution_m,
        ]
    }

    /// The cell that contains a world point, if it lies inside the raster.
    pub fn cell_of_world(&self, point_in_world: [f64; 2]) -> Option<(usize, usize)> {
        let fx = (point_in_world[0] - self.origin_m[0]) / self.resolution_m;
        let fy = (point_in_world[1] - self.origin_m[1]) / self.resolution_m;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (col, row_from_bottom) = (fx.floor() as usize, fy.floor() as usize);
        (col < self.width && row_from_bottom < self.height)
            .then(|| (col, self.row_from_bottom(row_from_bottom)))
    }

    /// World y of the lower edge of raster row `row`, metres.
    pub fn row_bottom_y_m(&self, row: usize) -> f64 {
        self.origin_m[1] + self.row_from_bottom(row) as f64 * self.resolution_m
    }

    /// A row counted from the bottom, or (the same map) the row of a count from the bottom.
    fn row_from_bottom(&self, row: usize) -> usize {
        self.height - 1 - row
    }
}

/// A cell of the global grid: integer coordinates, x with +x and y up (cell `(i, j)` covers
/// `[i·cell_m, (i+1)·cell_m) × [j·cell_m, (j+1)·cell_m)` in the world).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct CellIndex {
    pub x: i64,
    pub y: i64,
}

impl CellIndex {
    pub const fn new(x: i64, y: i64) -> Self {
        Self { x, y }
    }

    /// The cell containing a world point; points on an edge belong to the cell above or right.
    /// Non-finite coordinates saturate (floor of NaN gives cell 0), so callers check finiteness.
    pub fn of_point(point_in_world: [f64; 2], cell_m: f64) -> Self {
        Self::new(
            (point_in_world[0] / cell_m).floor() as i64,
            (point_in_world[1] / cell_m).floor() as i64,
        )
    }

    /// World position of the cell's centre.
    pub fn center_m(self, cell_m: f64) -> [f64; 2] {
        [
            (self.x as f64 + 0.5) * cell_m,
            (self.y as f64 + 0.5) * cell_m,
        ]
    }

    /// The neighbour one step away in direction `d` of [`NEIGHBOURS`].
    pub fn step(self, d: usize) -> Self {
        let (dx, dy) = NEIGHBOURS[d];
        Self::new(self.x + dx, self.y + dy)
    }
}

/// Row-major order of the images: top row (largest y) first, then by x. Ids are handed out in
/// this order, by the batch graph and the incremental one alike.
pub fn row_major_key(cell: CellIndex) -> (i64, i64) {
    (-cell.y, cell.x)
}

/// An axis-aligned rectangle of cells, both corners included. As a raster it is in image order:
/// column 0 is `min.x`, row 0 is `max.y`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct CellRect {
    pub min: CellIndex,
    pub max: CellIndex,
}

impl CellRect {
    /// The one-cell rectangle.
    pub fn of_cell(cell: CellIndex) -> Self {
        Self {
            min: cell,
            max: cell,
        }
    }

    /// Grows the rectangle to cover `cell`.
    pub fn include(&mut self, cell: CellIndex) {
        self.min = CellIndex::new(self.min.x.min(cell.x), self.min.y.min(cell.y));
        self.max = CellIndex::new(self.max.x.max(cell.x), self.max.y.max(cell.y));
    }

    pub fn contains(&self, cell: CellIndex) -> bool {
        (self.min.x..=self.max.x).contains(&cell.x) && (self.min.y..=self.max.y).contains(&cell.y)
    }

    /// Columns; saturates for rectangles spanning the whole i64 range.
    pub fn width(&self) -> u64 {
        self.max.x.abs_diff(self.min.x).saturating_add(1)
    }

    /// Rows; saturates for rectangles spanning the whole i64 range.
    pub fn height(&self) -> u64 {
        self.max.y.abs_diff(self.min.y).saturating_add(1)
    }

    /// The raster (column, row) of a cell of the rectangle.
    pub fn col_row(&self, cell: CellIndex) -> (usize, usize) {
        ((cell.x - self.min.x) as usize, self.row_of(cell.y))
    }

    /// The raster cell of a cell of the rectangle.
    pub fn raster_cell(&self, cell: CellIndex) -> Cell {
        let (col, row) = self.col_row(cell);
        Cell::new(col, row)
    }

    /// The grid cell at raster (`col`, `row`).
    pub fn cell_at(&self, col: usize, row: usize) -> CellIndex {
        CellIndex::new(self.min.x + col as i64, self.y_of(row))
    }

    /// The raster row of grid row `y`.
    pub fn row_of(&self, y: i64) -> usize {
        (self.max.y - y) as usize
    }

    /// The grid row `y` of raster row `row`.
    pub fn y_of(&self, row: usize) -> i64 {
        self.max.y - row as i64
    }
}

/// A raster cell, ordered row-major (row first), the order in which ids are handed out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Cell {
    pub row: u32,
    pub col: u32,
}

impl Cell {
    pub fn new(col: usize, row: usize) -> Self {
        // Rasters are limited to `MAX_RASTER_CELLS` (< 2³²) cells, so both fit.
        Self {
            row: row as u32,
            col: col as u32,
        }
    }

    pub fn col(self) -> usize {
        self.col as usize
    }

    pub fn row(self) -> usize {
        self.row as usize
    }
}

/// Neighbour offsets (dx, dy) in grid axes (y north): north, then clockwise, the paper's order
/// p2 … p9. Bit `d` of a link mask is `NEIGHBOURS[d]`.
pub const NEIGHBOURS: [(i64, i64); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

/// [`NEIGHBOURS`]`[d]` as a raster step (dcol, drow): rows go south.
pub fn raster_step(d: usize) -> (isize, isize) {
    let (dx, dy) = NEIGHBOURS[d];
    (dx as isize, -dy as isize)
}

/// The link mask of a skeleton cell, bit `d` for [`NEIGHBOURS`]`[d]`, given whether the cell
/// `(dx, dy)` away (grid axes) is skeleton. The rule, the "m-adjacency" of digital topology
/// (Gonzalez and Woods, Digital Image Processing, §2.5) plus one cut per clump:
///
/// 1. 4-neighbours are linked;
/// 2. diagonal neighbours are linked only when neither cell between them (their two common
///    4-neighbours) is a skeleton cell, so a bend is a path, not a triangle;
/// 3. in every full 2 × 2 window of skeleton cells the link along its top side is cut, so a
///    clump is a short path, not a cycle around no hole.
///
/// Rules 1-2 connect exactly the 8-connected components and draw a planar graph whose bounded
/// faces are the 2 × 2 windows and one face per hole (4-connected background component off the
/// border). Rule 3 removes one edge per window; each cut merges a window's face into the face
/// above it, and those merges form a forest (they only go upwards), so after the cuts
/// E − V + C is the number of holes. A cell's degree is its number of links.
pub fn link_mask(is_skeleton: impl Fn(i64, i64) -> bool) -> u8 {
    let mut mask = 0u8;
    for (d, &(dx, dy)) in NEIGHBOURS.iter().enumerate() {
        if !is_skeleton(dx, dy) {
            continue;
        }
        let linked = if dx != 0 && dy != 0 {
            !is_skeleton(dx, 0) && !is_skeleton(0, dy)
        } else if dy == 0 {
            // A horizontal link is the top side of the window below it: cut when that is full.
            !(is_skeleton(0, -1) && is_skeleton(dx, -1))
        } else {
            true
        };
        if linked {
            mask |= 1 << d;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_zero_is_the_top() {
        let f = RasterFrame {
            width: 4,
            height: 3,
            resolution_m: 0.5,
            origin_m: [-1.0, 2.0],
        };
        assert_eq!(f.cell_center_in_world(0, 2), [-0.75, 2.25]);
        assert_eq!(f.cell_center_in_world(3, 0), [0.75, 3.25]);
        assert_eq!(f.cell_of_world([0.75, 3.25]), Some((3, 0)));
        assert_eq!(f.cell_of_world([-1.01, 2.0]), None);
        assert_eq!(f.cell_of_world([1.0, 2.0]), None);
    }
}
