//! The global topological map: nodes with stable ids and a per-window index that finds what a
//! scan's zone touches.
//!
//! Kept lean because it outlives the grid: a node is stored as its kind, by id, and its cells
//! in each window's index as 16-bit offsets with the node's id (a node's cells are the
//! 8-connected cells of its id; its place and clearance are derived from them). Edges are not
//! stored at all: each is the skeleton chain between two node cells, so the skeleton and the
//! nodes determine them, and [`export`](super::export) traces them.

use std::collections::BTreeMap;

use crate::grid::{CellIndex, WindowGeometry, WindowKey};
use crate::topology::NodeKind;

use super::skeleton_store::SkeletonStore;
use crate::fast_hash::FastMap;
use crate::geom::{row_major_key, NEIGHBOURS};

/// A node of the global map, as read from the graph (its cells are not stored with it). Its id
/// survives every scan that does not replace it.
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
        let (_, nearest) = Self::place(&self.cells, geometry);
        store.clearance_m(nearest).unwrap_or(f64::NAN)
    }
}

/// What lies in one window: the cells of nodes there.
#[derive(Clone, Debug, Default)]
pub(crate) struct WindowIndex {
    /// Offsets of node cells in the window, sorted; `ids[i]` is the node of `offsets[i]`.
    offsets: Vec<u16>,
    ids: Vec<u32>,
}

/// The global graph, with the lookups the re-trace needs.
#[derive(Clone, Debug)]
pub(crate) struct GlobalGraph {
    pub geometry: WindowGeometry,
    /// Every node's kind, by id.
    kinds: BTreeMap<u32, NodeKind>,
    index: FastMap<WindowKey, WindowIndex>,
    pub next_node_id: u32,
}

impl GlobalGraph {
    pub fn new(geometry: WindowGeometry) -> Self {
        Self {
            geometry,
            kinds: BTreeMap::new(),
            index: FastMap::default(),
            next_node_id: 0,
        }
    }

    pub fn node_count(&self) -> usize {
        self.kinds.len()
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
        let window = self.index.get(&key)?;
        let i = window.offsets.binary_search(&offset).ok()?;
        Some(window.ids[i])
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
            .flat_map(|w| w.offsets.iter().zip(&w.ids))
            .map(move |(&o, &id)| {
                let o = i64::from(o);
                (CellIndex::new(first.x + o % n, first.y + o / n), id)
            })
    }

    pub fn kind(&self, id: u32) -> Option<NodeKind> {
        self.kinds.get(&id).copied()
    }

    /// Node `id` read through one of its cells, `cell`: its cells are those of its id
    /// 8-connected to it, in row-major order. `None` when `cell` is not the node's.
    pub fn node(&self, id: u32, cell: CellIndex) -> Option<GlobalNode> {
        if self.node_at(cell) != Some(id) {
            return None;
        }
        let kind = *self.kinds.get(&id)?;
        let mut cells = vec![cell];
        let mut k = 0;
        while k < cells.len() {
            let c = cells[k];
            for (dx, dy) in NEIGHBOURS {
                let j = CellIndex::new(c.x + dx, c.y + dy);
                if self.node_at(j) == Some(id) && !cells.contains(&j) {
                    cells.push(j);
                }
            }
            k += 1;
        }
        cells.sort_unstable_by_key(|&c| row_major_key(c));
        Some(GlobalNode {
            id,
            kind,
            cells: cells.into_boxed_slice(),
        })
    }

    /// Every node, in id order.
    pub fn nodes(&self) -> Vec<GlobalNode> {
        let mut keys: Vec<WindowKey> = self.index.keys().copied().collect();
        keys.sort_unstable();
        let mut cells: Vec<(u32, (i64, i64), CellIndex)> = keys
            .into_iter()
            .flat_map(|key| self.node_cells_in(key))
            .map(|(cell, id)| (id, row_major_key(cell), cell))
            .collect();
        cells.sort_unstable();
        let mut nodes: Vec<GlobalNode> = Vec::with_capacity(self.kinds.len());
        for part in cells.chunk_by(|a, b| a.0 == b.0) {
            let id = part[0].0;
            nodes.push(GlobalNode {
                id,
                kind: self.kinds[&id],
                cells: part.iter().map(|&(_, _, c)| c).collect(),
            });
        }
        nodes
    }

    /// Adds a node; its cells must be 8-connected and belong to no other node.
    pub fn insert_node(&mut self, node: GlobalNode) {
        for &cell in node.cells.iter() {
            let (key, offset) = self.locate(cell);
            let window = self.index.entry(key).or_default();
            let at = window.offsets.partition_point(|&o| o < offset);
            debug_assert!(
                window.offsets.get(at) != Some(&offset),
                "a cell belongs to one node"
            );
            // Room for one more only (and none left after a removal): the index outlives the
            // grid, slack would be most of it.
            window.offsets.reserve_exact(1);
            window.ids.reserve_exact(1);
            window.offsets.insert(at, offset);
            window.ids.insert(at, node.id);
        }
        self.kinds.insert(node.id, node.kind);
    }

    /// Removes node `id`, found through its cell `cell`.
    pub fn remove_node(&mut self, id: u32, cell: CellIndex) -> Option<GlobalNode> {
        let node = self.node(id, cell)?;
        self.kinds.remove(&id);
        for &cell in node.cells.iter() {
            let (key, offset) = self.locate(cell);
            if let Some(window) = self.index.get_mut(&key) {
                if let Ok(i) = window.offsets.binary_search(&offset) {
                    window.offsets.remove(i);
                    window.ids.remove(i);
                    window.offsets.shrink_to_fit();
                    window.ids.shrink_to_fit();
                }
                if window.offsets.is_empty() {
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
        let nodes = self.kinds.len() * (size_of::<u32>() + size_of::<NodeKind>());
        let index: usize = self.index.capacity()
            * (size_of::<WindowKey>() + size_of::<WindowIndex>() + 1)
            + self
                .index
                .values()
                .map(|w| 2 * w.offsets.capacity() + 4 * w.ids.capacity())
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
        // Read through either cell, the junction is both; all nodes come in id order.
        assert_eq!(graph.node(7, c(100, 5)), graph.node(7, c(99, 5)));
        assert_eq!(
            graph.node(7, c(100, 5)).unwrap().cells[..],
            [c(99, 5), c(100, 5)]
        );
        let ids: Vec<u32> = graph.nodes().iter().map(|n| n.id).collect();
        assert_eq!(ids, [3, 7]);
        graph.remove_node(7, c(100, 5));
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
