//! Which skeleton cells are linked: the neighbour rule that makes junctions real junctions.
//!
//! Raw 8-neighbour counts over-count: at a staircase corner of a thin line a cell sees both a
//! 4-neighbour and the diagonal cell behind it, and every 2 × 2 clump is a 4-cycle. The rule here is
//! the "m-adjacency" of digital topology (Gonzalez and Woods, Digital Image Processing, §2.5),
//! plus one cut per clump:
//!
//! 1. 4-neighbours are linked;
//! 2. diagonal neighbours are linked only when neither cell between them (their two common
//!    4-neighbours) is a skeleton cell, so a bend is a path, not a triangle;
//! 3. in every full 2 × 2 window of skeleton cells the link along its top side is cut, so a clump
//!    is a short path, not a cycle around no hole.
//!
//! Rules 1-2 connect exactly the 8-connected components and draw a planar graph whose bounded
//! faces are the 2 × 2 windows and one face per hole (4-connected background component off the
//! border). Rule 3 removes one edge per window; each cut merges a window's face into the face
//! above it, and those merges form a forest (they only go upwards), so after the cuts
//! E − V + C is the number of holes. A cell's degree is its number of links.

use super::Cell;
use crate::thinning::BitGrid;

/// Neighbour offsets (dcol, drow) in the paper's order p2 … p9: north, then clockwise.
pub(crate) const DIRECTIONS: [(isize, isize); 8] = [
    (0, -1),
    (1, -1),
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
];

/// The skeleton cells in row-major order with a per-row index, and each cell's links.
pub(crate) struct Adjacency {
    pub cells: Vec<Cell>,
    row_start: Vec<usize>,
    /// Bit `d` set: linked to the neighbour in `DIRECTIONS[d]`.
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
        let cell = self.cells[index];
        let mask = self.links[index];
        DIRECTIONS
            .iter()
            .enumerate()
            .filter(move |(d, _)| mask >> d & 1 == 1)
            .filter_map(move |(_, &(dc, dr))| {
                self.index_of(cell.col() as isize + dc, cell.row() as isize + dr)
            })
    }

    /// The skeleton cells 8-adjacent to cell `index`, linked or not.
    pub fn touching(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        let cell = self.cells[index];
        DIRECTIONS.iter().filter_map(move |&(dc, dr)| {
            self.index_of(cell.col() as isize + dc, cell.row() as isize + dr)
        })
    }
}

fn links_of(grid: &BitGrid, col: isize, row: isize) -> u8 {
    let at = |dc: isize, dr: isize| grid.get_signed(col + dc, row + dr);
    let mut mask = 0u8;
    for (d, &(dc, dr)) in DIRECTIONS.iter().enumerate() {
        if !at(dc, dr) {
            continue;
        }
        let linked = if dc != 0 && dr != 0 {
            !at(dc, 0) && !at(0, dr)
        } else if dr == 0 {
            // A horizontal link is the top side of the window below it: cut when that is full.
            !(at(0, 1) && at(dc, 1))
        } else {
            true
        };
        if linked {
            mask |= 1 << d;
        }
    }
    mask
}
