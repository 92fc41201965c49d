//! The global topological map: nodes with stable ids, edges between them, and a per-window index
//! that finds what a scan's zone touches.

use std::collections::BTreeMap;

use crate::grid::{CellIndex, CellRect, WindowGeometry, WindowKey};
use crate::topology::NodeKind;

use super::fast_hash::FastMap;

/// A node of the global map. Its id survives every scan that does not replace it.
#[derive(Clone, Debug, PartialEq)]
pub struct GlobalNode {
    pub id: u32,
    pub kind: NodeKind,
    /// Its skeleton cells in row-major order (top row first); the first is its anchor.
    pub cells: Vec<CellIndex>,
    /// The mean of its cells' centres, world metres.
    pub position_m: [f64; 2],
    /// Clearance at the cell nearest `position_m`, metres (infinite with no obstacle in reach).
    pub clearance_m: f64,
    /// The edges that end here (a self-loop once).
    pub(crate) edges: Vec<u32>,
}

/// An edge of the global map, stored by its two ends: the node cell it leaves and the cell it
/// steps to, at either end. Its cells are the skeleton chain between, read back from the
/// skeleton when needed, so an edge costs the same whatever its length.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GlobalEdge {
    pub from: u32,
    pub to: u32,
    /// (node cell of `from`, next cell along the edge).
    pub start: (CellIndex, CellIndex),
    /// (node cell of `to`, previous cell along the edge).
    pub end: (CellIndex, CellIndex),
    /// The windows its cells pass through, sorted, each with the bounding box of its cells
    /// there: what finds the edges a zone touches.
    pub windows: Vec<(WindowKey, CellRect)>,
}

/// What lies in one window: the nodes and edges with a cell there.
#[derive(Clone, Debug, Default)]
pub(crate) struct WindowIndex {
    pub nodes: Vec<u32>,
    pub edges: Vec<u32>,
}

/// The global graph, with the lookups the re-trace needs.
#[derive(Clone, Debug)]
pub(crate) struct GlobalGraph {
    pub geometry: WindowGeometry,
    pub nodes: BTreeMap<u32, GlobalNode>,
    pub edges: BTreeMap<u32, GlobalEdge>,
    /// Every node cell → its node.
    pub node_at: FastMap<CellIndex, u32>,
    pub index: FastMap<WindowKey, WindowIndex>,
    pub next_node_id: u32,
    pub next_edge_id: u32,
}

impl GlobalGraph {
    pub fn new(geometry: WindowGeometry) -> Self {
        Self {
            geometry,
            nodes: BTreeMap::new(),
            edges: BTreeMap::new(),
            node_at: FastMap::default(),
            index: FastMap::default(),
            next_node_id: 0,
            next_edge_id: 0,
        }
    }

    fn windows_of(&self, cells: &[CellIndex]) -> Vec<WindowKey> {
        let mut keys: Vec<WindowKey> = cells.iter().map(|&c| self.geometry.window_of(c)).collect();
        keys.sort_unstable();
        keys.dedup();
        keys
    }

    fn boxes_of(&self, cells: &[CellIndex]) -> Vec<(WindowKey, CellRect)> {
        let mut boxes: Vec<(WindowKey, CellRect)> = Vec::new();
        for &cell in cells {
            let key = self.geometry.window_of(cell);
            match boxes.iter_mut().find(|(k, _)| *k == key) {
                Some((_, rect)) => rect.include(cell),
                None => boxes.push((key, CellRect::of_cell(cell))),
            }
        }
        boxes.sort_unstable_by_key(|&(k, _)| k);
        // Kept for the edge's life: no room to grow.
        boxes.shrink_to_fit();
        boxes
    }

    pub fn insert_node(&mut self, node: GlobalNode) {
        for key in self.windows_of(&node.cells) {
            self.index.entry(key).or_default().nodes.push(node.id);
        }
        for &cell in &node.cells {
            self.node_at.insert(cell, node.id);
        }
        self.nodes.insert(node.id, node);
    }

    /// Removes a node that has no edges left.
    pub fn remove_node(&mut self, id: u32) -> Option<GlobalNode> {
        let node = self.nodes.remove(&id)?;
        debug_assert!(node.edges.is_empty(), "a node is removed after its edges");
        for key in self.windows_of(&node.cells) {
            if let Some(index) = self.index.get_mut(&key) {
                index.nodes.retain(|&n| n != id);
            }
        }
        for cell in &node.cells {
            self.node_at.remove(cell);
        }
        Some(node)
    }

    /// Adds the edge along `path` (node cell, chain cells, node cell); returns its id.
    pub fn insert_edge(&mut self, from: u32, to: u32, path: &[CellIndex]) -> u32 {
        let id = self.next_edge_id;
        self.next_edge_id += 1;
        let n = path.len();
        let edge = GlobalEdge {
            from,
            to,
            start: (path[0], path[1]),
            end: (path[n - 1], path[n - 2]),
            windows: self.boxes_of(path),
        };
        for &(key, _) in &edge.windows {
            self.index.entry(key).or_default().edges.push(id);
        }
        for end in [from, to] {
            if let Some(node) = self.nodes.get_mut(&end) {
                if !node.edges.contains(&id) {
                    node.edges.push(id);
                }
            }
        }
        self.edges.insert(id, edge);
        id
    }

    pub fn remove_edge(&mut self, id: u32) -> Option<GlobalEdge> {
        let edge = self.edges.remove(&id)?;
        for (key, _) in &edge.windows {
            if let Some(index) = self.index.get_mut(key) {
                index.edges.retain(|&e| e != id);
                if index.edges.is_empty() && index.nodes.is_empty() {
                    self.index.remove(key);
                }
            }
        }
        for end in [edge.from, edge.to] {
            if let Some(node) = self.nodes.get_mut(&end) {
                node.edges.retain(|&e| e != id);
            }
        }
        Some(edge)
    }

    /// The edge of `node` that leaves its cell `cell` towards `next`, if any.
    pub fn edge_at_half(&self, node: u32, cell: CellIndex, next: CellIndex) -> Option<u32> {
        let node = self.nodes.get(&node)?;
        node.edges.iter().copied().find(|e| {
            self.edges
                .get(e)
                .is_some_and(|e| e.start == (cell, next) || e.end == (cell, next))
        })
    }

    /// Whether an edge already leaves node cell `cell` towards `next`.
    pub fn has_half_edge(&self, node: u32, cell: CellIndex, next: CellIndex) -> bool {
        self.edge_at_half(node, cell, next).is_some()
    }

    /// Bytes of the graph as stored: nodes, edges, the cell → node lookup and the window index.
    pub fn bytes(&self) -> usize {
        self.bytes_by_part().iter().map(|&(_, b)| b).sum()
    }

    /// [`bytes`](Self::bytes) by part: nodes, edges, the cell → node lookup, the window index.
    pub fn bytes_by_part(&self) -> [(&'static str, usize); 4] {
        // What is allocated: vectors by capacity, hash maps by bucket count (each bucket a key,
        // a value and a control byte); a B-tree entry by its key and value (its nodes' own
        // slack, up to half of each node, is not counted).
        use std::mem::size_of;
        let cell = size_of::<CellIndex>();
        let nodes: usize = self
            .nodes
            .values()
            .map(|n| {
                4 + size_of::<GlobalNode>() + n.cells.capacity() * cell + n.edges.capacity() * 4
            })
            .sum();
        let edges: usize = self
            .edges
            .values()
            .map(|e| {
                4 + size_of::<GlobalEdge>()
                    + e.windows.capacity() * size_of::<(WindowKey, CellRect)>()
            })
            .sum();
        let node_at = self.node_at.capacity() * (cell + 4 + 1);
        let index: usize = self.index.capacity()
            * (size_of::<WindowKey>() + size_of::<WindowIndex>() + 1)
            + self
                .index
                .values()
                .map(|w| 4 * (w.nodes.capacity() + w.edges.capacity()))
                .sum::<usize>();
        [
            ("nodes", nodes),
            ("edges", edges),
            ("node_at", node_at),
            ("window_index", index),
        ]
    }
}
