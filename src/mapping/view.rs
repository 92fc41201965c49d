//! The patched global skeleton as the re-trace reads it, and the link rule on it.

use crate::geom::{link_mask, NEIGHBOURS};
use crate::grid::{CellIndex, CellRect};
use crate::thinning::BitGrid;

use super::skeleton_store::SkeletonStore;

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
            let (col, row) = self.rect.col_row(cell);
            self.dense.get(col, row)
        } else {
            self.store.contains(cell)
        }
    }

    /// The link mask of a skeleton cell, bit `d` for `NEIGHBOURS[d]`: the one link rule
    /// ([`link_mask`]), so the global graph is the one `extract_graph` draws from the same skeleton.
    pub fn links(&self, cell: CellIndex) -> u8 {
        link_mask(|dx, dy| self.get(CellIndex::new(cell.x + dx, cell.y + dy)))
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
