//! Which skeleton cells are linked: the neighbour rule that makes junctions real junctions.
//!
//! The rule itself is [`crate::geom::link_mask`], the one the incremental map uses too; this is
//! its index over a raster's skeleton cells.

use super::Cell;
use crate::geom::{link_mask, raster_step};
use crate::thinning::BitGrid;

/// The skeleton cells in row-major order with a per-row index, and each cell's links.
pub(crate) struct Adjacency {
    pub cells: Vec<Cell>,
    row_start: Vec<usize>,
    /// Bit `d` set: linked to the neighbour in `NEIGHBOURS[d]`.
    links: Vec<u8>,
}

impl Adjacency {
    pub fn new(skeleton: &BitGrid) -> Self {
        let cells: Vec<Cell> = skeleton
            .iter_ones()
            .map(|(col, row)| Cell::new(col, row))
            .collect();
        let mut row_start = vec![0; skeleton.height() + 1];
        for cell in &cells {
            row_start[cell.row() + 1] += 1;
        }
        for row in 0..skeleton.height() {
            row_start[row + 1] += row_start[row];
        }
        let links = cells
            .iter()
            .map(|cell| links_of(skeleton, cell.col() as isize, cell.row() as isize))
            .collect();
        Self {
            cells,
            row_start,
            links,
        }
    }

    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// The index of skeleton cell (`col`, `row`), if it is one.
    pub fn index_of(&self, col: isize, row: isize) -> Option<usize> {
        if col < 0 || row < 0 || row as usize + 1 >= self.row_start.len() {
            return None;
        }
        let (start, end) = (
            self.row_start[row as usize],
            self.row_start[row as usize + 1],
        );
        let in_row = &self.cells[start..end];
        in_row
            .binary_search_by_key(&(col as u32), |c| c.col)
            .ok()
            .map(|i| start + i)
    }

    pub fn degree(&self, index: usize) -> usize {
        self.links[index].count_ones() as usize
    }

    /// The indices of the cells linked to cell `index`, in direction order.
    pub fn linked(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        let mask = self.links[index];
        (0..8)
            .filter(move |d| mask >> d & 1 == 1)
            .filter_map(move |d| self.neighbour(index, d))
    }

    /// The skeleton cells 8-adjacent to cell `index`, linked or not.
    pub fn touching(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        (0..8).filter_map(move |d| self.neighbour(index, d))
    }

    /// The index of the skeleton cell one step from cell `index` in direction `d`, if any.
    fn neighbour(&self, index: usize, d: usize) -> Option<usize> {
        let cell = self.cells[index];
        let (dc, dr) = raster_step(d);
        self.index_of(cell.col() as isize + dc, cell.row() as isize + dr)
    }
}

fn links_of(grid: &BitGrid, col: isize, row: isize) -> u8 {
    // Grid axes to raster: rows go south.
    link_mask(|dx, dy| grid.get_signed(col + dx as isize, row - dy as isize))
}
