//! The patched global skeleton as the re-trace reads it, and the link rule on it.

use crate::grid::{CellIndex, CellRect};
use crate::thinning::BitGrid;

use super::skeleton_store::SkeletonStore;

/// Neighbour offsets (dx, dy) in world axes (y up), in the order of the topology module's
/// directions: north, then clockwise.
pub(crate) const NEIGHBOURS: [(i64, i64); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

/// The global skeleton: a dense raster over the region just thinned (bit lookups where the
/// re-trace does most of its work), the sparse store everywhere else.
pub(crate) struct SkeletonView<'a> {
    pub dense: &'a BitGrid,
    /// The cells `dense` covers, image order (row 0 is `rect.max.y`).
    pub rect: CellRect,
    pub store: &'a SkeletonStore,
}

impl SkeletonView<'_> {
    pub fn get(&self, cell: CellIndex) -> bool {
        if self.rect.contains(cell) {
            self.dense.get(
                (cell.x - self.rect.min.x) as usize,
                (self.rect.max.y - cell.y) as usize,
            )
        } else {
            self.store.contains(cell)
        }
    }

    /// The link mask of a skeleton cell, bit `d` for `NEIGHBOURS[d]`: the rule of
    /// `topology::adjacency` (4-neighbours linked; diagonals only when neither cell between is
    /// skeleton; the top side of every full 2 × 2 window cut), so the global graph is the one
    /// `extract_graph` would draw from the same skeleton.
    pub fn links(&self, cell: CellIndex) -> u8 {
        let at = |dx: i64, dy: i64| self.get(CellIndex::new(cell.x + dx, cell.y + dy));
        let mut mask = 0u8;
        for (d, &(dx, dy)) in NEIGHBOURS.iter().enumerate() {
            if !at(dx, dy) {
                continue;
            }
            let linked = if dx != 0 && dy != 0 {
                !at(dx, 0) && !at(0, dy)
            } else if dy == 0 {
                // A horizontal link is the top side of the window below it.
                !(at(0, -1) && at(dx, -1))
            } else {
                true
            };
            if linked {
                mask |= 1 << d;
            }
        }
        mask
    }

    pub fn degree(&self, cell: CellIndex) -> usize {
        self.links(cell).count_ones() as usize
    }

    /// The cells linked to `cell`, in direction order.
    pub fn linked(&self, cell: CellIndex) -> impl Iterator<Item = CellIndex> {
        let mask = self.links(cell);
        NEIGHBOURS
            .iter()
            .enumerate()
            .filter(move |(d, _)| mask >> d & 1 == 1)
            .map(move |(_, &(dx, dy))| CellIndex::new(cell.x + dx, cell.y + dy))
    }

    /// The skeleton cells 8-adjacent to `cell`, linked or not.
    pub fn touching(&self, cell: CellIndex) -> impl Iterator<Item = CellIndex> + '_ {
        NEIGHBOURS
            .iter()
            .map(move |&(dx, dy)| CellIndex::new(cell.x + dx, cell.y + dy))
            .filter(|&c| self.get(c))
    }
}

/// Row-major order of the images: top row (largest y) first, then by x. Node anchors and ring
/// nodes follow it, as `extract_graph` hands out ids.
pub(crate) fn row_major_key(cell: CellIndex) -> (i64, i64) {
    (-cell.y, cell.x)
}
