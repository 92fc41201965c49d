//! The global topological map: nodes with stable ids and a per-window index that finds what a
//! scan's zone touches.
//!
//! Kept lean because it outlives the grid: a node holds only its kind and cells (its place and
//! clearance are derived from them), and each window's index the node cells in it as 16-bit
//! offsets. Edges are not stored at all: each is the skeleton chain between two node cells, so
//! the skeleton and the nodes determine them, and [`export`](super::export) traces them.

use std::collections::BTreeMap;

use crate::grid::{CellIndex, WindowGeometry, WindowKey};
use crate::topology::NodeKind;

use super::fast_hash::FastMap;
use super::skeleton_store::SkeletonStore;

/// A node of the global map. Its id survives every scan that does not replace it.
#[derive(Clone, Debug, PartialEq)]
pub struct GlobalNode {
    pub id: u32,
    pub kind: NodeKind,
    /// Its skeleton cells in row-major order (top row first); the first is its anchor.
    pub cells: Box<[CellIndex]>,
}

impl GlobalNode {
    /// The mean of its cells' centres, world metres, and its cell nearest that point (the first
    /// such in row-major order).
    pub fn place(cells: &[CellIndex], geometry: &WindowGeometry) -> ([f64; 2], CellIndex) {
        let n = cells.len() as f64;
        let sum = cells
            .iter()
            .map(|&c| geometry.cell_center(c))
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        let position_m = [sum[0] / n, sum[1] / n];
        let distance = |p: [f64; 2]| (p[0] - position_m[0]).hypot(p[1] - position_m[1]);
        let nearest = cells
            .iter()
            .copied()
            .min_by(|&a, &b| {
                distance(geometry.cell_center(a)).total_cmp(&distance(geometry.cell_center(b)))
            })
            .unwrap_or(CellIndex::new(0, 0));
        (position_m, nearest)
    }

    /// The mean of its cells' centres, world metres.
    pub fn position_m(&self, geometry: &WindowGeometry) -> [f64; 2] {
        Self::place(&self.cells, geometry).0
    }

    /// Clearance at its cell nearest [`position_m`](Self::position_m), metres (infinite with no
    /// obstacle in reach, NaN off the skeleton).
    pub(crate) fn clearance_m(&self, geometry: &WindowGeometry, store: &SkeletonStore) -> f64 {
        if self.cells.is_empty() {
            return f64::NAN;
        }
        let (_, nearest) = Self::place(&self.cells, geometry);
        store.clearance_m(nearest).unwrap_or(f64::NAN)
    }
}

/// What lies in one window: the cells of nodes there.
#[derive(Clone, Debug, Default)]
pub(crate) struct WindowIndex {
    /// (offset of a node cell in the window, its node), sorted by offset.
    pub node_cells: Vec<(u16, u32)>,
}

/// The global graph, with the lookups the re-trace needs.
#[derive(Clone, Debug)]
pub(crate) struct GlobalGraph {
    pub geometry: WindowGeometry,
    pub nodes: BTreeMap<u32, GlobalNode>,
    pub index: FastMap<WindowKey, WindowIndex>,
    pub next_node_id: u32,
}

impl GlobalGraph {
    pub fn new(geometry: WindowGeometry) -> Self {
        Self {
            geometry,
            nodes: BTreeMap::new(),
            index: FastMap::default(),
            next_node_id: 0,
        }
    }

    /// The window of a cell and the cell's offset there (windows are at most 256 cells wide).
    fn locate(&self, cell: CellIndex) -> (WindowKey, u16) {
        (
            self.geometry.window_of(cell),
            self.geometry.offset_in_window(cell) as u16,
        )
    }

    /// The node that has `cell`, if any.
    pub fn node_at(&self, cell: CellIndex) -> Option<u32> {
        let (key, offset) = self.locate(cell);
        let cells = &self.index.get(&key)?.node_cells;
        let i = cells.binary_search_by_key(&offset, |&(o, _)| o).ok()?;
        Some(cells[i].1)
    }

    /// The node cells of window `key` with their nodes.
    pub fn node_cells_in(&self, key: WindowKey) -> impl Iterator<Item = (CellIndex, u32)> + '_ {
        let (first, n) = (
            self.geometry.first_cell(key),
            self.geometry.window_cells() as i64,
        );
        self.index
            .get(&key)
            .into_iter()
            .flat_map(|w| w.node_cells.iter())
            .map(move |&(o, id)| {
                let o = i64::from(o);
                (CellIndex::new(first.x + o % n, first.y + o / n), id)
            })
    }

    pub fn insert_node(&mut self, node: GlobalNode) {
        for &cell in node.cells.iter() {
            let (key, offset) = self.locate(cell);
            let cells = &mut self.index.entry(key).or_default().node_cells;
            let at = cells.partition_point(|&(o, _)| o < offset);
            debug_assert!(
                cells.get(at).is_none_or(|&(o, _)| o != offset),
                "a cell belongs to one node"
            );
            cells.insert(at, (offset, node.id));
        }
        self.nodes.insert(node.id, node);
    }

    pub fn remove_node(&mut self, id: u32) -> Option<GlobalNode> {
        let node = self.nodes.remove(&id)?;
        for &cell in node.cells.iter() {
            let (key, offset) = self.locate(cell);
            if let Some(index) = self.index.get_mut(&key) {
                if let Some(i) = index.node_cells.iter().position(|&e| e == (offset, id)) {
                    index.node_cells.remove(i);
                }
                if index.node_cells.is_empty() {
                    self.index.remove(&key);
                }
            }
        }
        Some(node)
    }

    /// Bytes of the graph as stored: nodes and the window index.
    pub fn bytes(&self) -> usize {
        self.bytes_by_part().iter().sum()
    }

    /// [`bytes`](Self::bytes) by part: nodes, the window index.
    pub fn bytes_by_part(&self) -> [usize; 2] {
        // What is allocated: vectors by capacity, hash maps by bucket count (each bucket a key,
        // a value and a control byte); a B-tree entry by its key and value (its nodes' own
        // slack, up to half of each node, is not counted).
        use std::mem::size_of;
        let nodes: usize = self
            .nodes
            .values()
            .map(|n| 4 + size_of::<GlobalNode>() + n.cells.len() * size_of::<CellIndex>())
            .sum();
        let index: usize = self.index.capacity()
            * (size_of::<WindowKey>() + size_of::<WindowIndex>() + 1)
            + self
                .index
                .values()
                .map(|w| w.node_cells.capacity() * size_of::<(u16, u32)>())
                .sum::<usize>();
        [nodes, index]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(id: u32, cells: &[(i64, i64)]) -> GlobalNode {
        GlobalNode {
            id,
            kind: NodeKind::End,
            cells: cells.iter().map(|&(x, y)| CellIndex::new(x, y)).collect(),
        }
    }

    #[test]
    fn node_cells_find_their_nodes_across_a_seam() {
        let geometry = WindowGeometry::new(0.1, 100);
        let mut graph = GlobalGraph::new(geometry);
        // A junction of two cells on the seam x = 100 and an end far left, in another window.
        graph.insert_node(node(7, &[(99, 5), (100, 5)]));
        graph.insert_node(node(3, &[(-40, 5)]));
        let c = |x, y| CellIndex::new(x, y);
        assert_eq!(graph.node_at(c(100, 5)), Some(7));
        assert_eq!(graph.node_at(c(99, 5)), Some(7));
        assert_eq!(graph.node_at(c(98, 5)), None);
        assert_eq!(graph.node_at(c(-40, 5)), Some(3));
        let right: Vec<_> = graph.node_cells_in(WindowKey { x: 1, y: 0 }).collect();
        assert_eq!(right, [(c(100, 5), 7)]);
        graph.remove_node(7);
        assert_eq!(graph.node_at(c(100, 5)), None);
        assert_eq!(graph.node_at(c(99, 5)), None);
        assert_eq!(graph.node_at(c(-40, 5)), Some(3));
        // A window whose last node cell went takes no room in the index.
        assert_eq!(graph.index.len(), 1);
    }

    #[test]
    fn the_largest_windows_pack_their_last_cells() {
        // 256-cell windows: cell (-1, -1) is the last of window (-1, -1), offset 65535.
        let geometry = WindowGeometry::new(0.1, 256);
        let mut graph = GlobalGraph::new(geometry);
        let c = |x, y| CellIndex::new(x, y);
        graph.insert_node(node(1, &[(-1, -1)]));
        graph.insert_node(node(2, &[(255, 255)]));
        assert_eq!(graph.node_at(c(-1, -1)), Some(1));
        assert_eq!(graph.node_at(c(255, 255)), Some(2));
        assert_eq!(graph.node_at(c(-257, -1)), None);
        let last: Vec<_> = graph.node_cells_in(WindowKey { x: -1, y: -1 }).collect();
        assert_eq!(last, [(c(-1, -1), 1)]);
    }
}
