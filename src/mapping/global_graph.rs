//! The global topological map: nodes with stable ids, edges between them, and a per-window index
//! that finds what a scan's zone touches.
//!
//! Kept lean because it outlives the grid: a node holds only its cells and edges (its place and
//! clearance are derived from them), an edge its two end steps as a cell index of its node and a
//! direction, and each window's index the node cells in it as 16-bit offsets.

use std::collections::BTreeMap;

use crate::grid::{CellIndex, CellRect, WindowGeometry, WindowKey};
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
    /// The edges that end here (a self-loop once).
    pub(crate) edges: Box<[u32]>,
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

/// The 8 steps from a cell to a neighbour, by index.
const STEPS: [(i64, i64); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// One end of an edge: the node cell it leaves, as an index into its node's cells, and the step
/// to the next cell along the edge (an index into [`STEPS`]), packed as `index << 3 | step`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Half(u32);

impl Half {
    /// The half leaving `node`'s cell `cell` towards its neighbour `next`; `None` when `cell` is
    /// not the node's or `next` is not a neighbour.
    fn of(node: &GlobalNode, cell: CellIndex, next: CellIndex) -> Option<Half> {
        let index = node.cells.iter().position(|&c| c == cell)?;
        let step = STEPS
            .iter()
            .position(|&(dx, dy)| (cell.x + dx, cell.y + dy) == (next.x, next.y))?;
        Some(Half(((index as u32) << 3) | step as u32))
    }

    /// The (node cell, next cell) pair it stands for, on `node`.
    fn cells(self, node: &GlobalNode) -> (CellIndex, CellIndex) {
        let cell = node.cells[(self.0 >> 3) as usize];
        let (dx, dy) = STEPS[(self.0 & 7) as usize];
        (cell, CellIndex::new(cell.x + dx, cell.y + dy))
    }
}

/// The bounding box of an edge's cells in one window, as offsets from the window's lower-left
/// cell (windows of the skeleton store are at most 256 cells wide).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EdgeBox {
    pub key: WindowKey,
    lo: [u8; 2],
    hi: [u8; 2],
}

impl EdgeBox {
    fn rect(&self, geometry: &WindowGeometry) -> CellRect {
        let first = geometry.first_cell(self.key);
        let at = |p: [u8; 2]| CellIndex::new(first.x + i64::from(p[0]), first.y + i64::from(p[1]));
        CellRect {
            min: at(self.lo),
            max: at(self.hi),
        }
    }

    /// Whether the box meets `rect`.
    pub fn meets(&self, geometry: &WindowGeometry, rect: CellRect) -> bool {
        let r = self.rect(geometry);
        r.min.x <= rect.max.x
            && rect.min.x <= r.max.x
            && r.min.y <= rect.max.y
            && rect.min.y <= r.max.y
    }
}

/// An edge of the global map, stored by its two ends: the node cell it leaves and the cell it
/// steps to, at either end. Its cells are the skeleton chain between, read back from the
/// skeleton when needed, so an edge costs one box per window it crosses, not a cell per cell.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GlobalEdge {
    pub from: u32,
    pub to: u32,
    start: Half,
    end: Half,
    /// The windows its cells pass through, sorted, each with the bounding box of its cells
    /// there: what finds the edges a zone touches.
    pub windows: Box<[EdgeBox]>,
}

/// What lies in one window: the cells of nodes there and the edges with a cell there.
#[derive(Clone, Debug, Default)]
pub(crate) struct WindowIndex {
    /// (offset of a node cell in the window, its node), sorted by offset.
    pub node_cells: Vec<(u16, u32)>,
    pub edges: Vec<u32>,
}

/// The global graph, with the lookups the re-trace needs.
#[derive(Clone, Debug)]
pub(crate) struct GlobalGraph {
    pub geometry: WindowGeometry,
    pub nodes: BTreeMap<u32, GlobalNode>,
    pub edges: BTreeMap<u32, GlobalEdge>,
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
            index: FastMap::default(),
            next_node_id: 0,
            next_edge_id: 0,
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

    fn boxes_of(&self, cells: &[CellIndex]) -> Box<[EdgeBox]> {
        let mut boxes: Vec<(WindowKey, CellRect)> = Vec::new();
        for &cell in cells {
            let key = self.geometry.window_of(cell);
            match boxes.iter_mut().find(|(k, _)| *k == key) {
                Some((_, rect)) => rect.include(cell),
                None => boxes.push((key, CellRect::of_cell(cell))),
            }
        }
        boxes.sort_unstable_by_key(|&(k, _)| k);
        let n = self.geometry.window_cells() as i64;
        let offset = |c: CellIndex| [c.x.rem_euclid(n) as u8, c.y.rem_euclid(n) as u8];
        boxes
            .into_iter()
            .map(|(key, rect)| EdgeBox {
                key,
                lo: offset(rect.min),
                hi: offset(rect.max),
            })
            .collect()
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

    /// Removes a node that has no edges left.
    pub fn remove_node(&mut self, id: u32) -> Option<GlobalNode> {
        let node = self.nodes.remove(&id)?;
        debug_assert!(node.edges.is_empty(), "a node is removed after its edges");
        for &cell in node.cells.iter() {
            let (key, offset) = self.locate(cell);
            if let Some(index) = self.index.get_mut(&key) {
                if let Some(i) = index.node_cells.iter().position(|&e| e == (offset, id)) {
                    index.node_cells.remove(i);
                }
                if index.edges.is_empty() && index.node_cells.is_empty() {
                    self.index.remove(&key);
                }
            }
        }
        Some(node)
    }

    /// Adds the edge along `path` (node cell, chain cells, node cell) between existing nodes;
    /// returns its id.
    pub fn insert_edge(&mut self, from: u32, to: u32, path: &[CellIndex]) -> u32 {
        let id = self.next_edge_id;
        self.next_edge_id += 1;
        let n = path.len();
        let half = |node: u32, cell, next| {
            self.nodes
                .get(&node)
                .and_then(|node| Half::of(node, cell, next))
                .expect("an edge leaves a cell of its node towards a neighbour")
        };
        let edge = GlobalEdge {
            from,
            to,
            start: half(from, path[0], path[1]),
            end: half(to, path[n - 1], path[n - 2]),
            windows: self.boxes_of(path),
        };
        for b in edge.windows.iter() {
            self.index.entry(b.key).or_default().edges.push(id);
        }
        for end in [from, to] {
            if let Some(node) = self.nodes.get_mut(&end) {
                if !node.edges.contains(&id) {
                    node.edges = node.edges.iter().copied().chain([id]).collect();
                }
            }
        }
        self.edges.insert(id, edge);
        id
    }

    pub fn remove_edge(&mut self, id: u32) -> Option<GlobalEdge> {
        let edge = self.edges.remove(&id)?;
        for b in edge.windows.iter() {
            if let Some(index) = self.index.get_mut(&b.key) {
                index.edges.retain(|&e| e != id);
                if index.edges.is_empty() && index.node_cells.is_empty() {
                    self.index.remove(&b.key);
                }
            }
        }
        for end in [edge.from, edge.to] {
            if let Some(node) = self.nodes.get_mut(&end) {
                node.edges = node.edges.iter().copied().filter(|&e| e != id).collect();
            }
        }
        Some(edge)
    }

    /// The (node cell of `from`, next cell along the edge) it starts with.
    pub fn start_of(&self, edge: &GlobalEdge) -> (CellIndex, CellIndex) {
        edge.start.cells(&self.nodes[&edge.from])
    }

    /// The edge of `node` that leaves its cell `cell` towards `next`, if any.
    pub fn edge_at_half(&self, node: u32, cell: CellIndex, next: CellIndex) -> Option<u32> {
        let owner = self.nodes.get(&node)?;
        let half = Half::of(owner, cell, next)?;
        owner.edges.iter().copied().find(|e| {
            self.edges.get(e).is_some_and(|e| {
                (e.from == node && e.start == half) || (e.to == node && e.end == half)
            })
        })
    }

    /// Whether an edge already leaves node cell `cell` towards `next`.
    pub fn has_half_edge(&self, node: u32, cell: CellIndex, next: CellIndex) -> bool {
        self.edge_at_half(node, cell, next).is_some()
    }

    /// Bytes of the graph as stored: nodes, edges and the window index.
    pub fn bytes(&self) -> usize {
        self.bytes_by_part().iter().sum()
    }

    /// [`bytes`](Self::bytes) by part: nodes, edges, the window index.
    pub fn bytes_by_part(&self) -> [usize; 3] {
        // What is allocated: vectors by capacity, hash maps by bucket count (each bucket a key,
        // a value and a control byte); a B-tree entry by its key and value (its nodes' own
        // slack, up to half of each node, is not counted).
        use std::mem::size_of;
        let nodes: usize = self
            .nodes
            .values()
            .map(|n| {
                4 + size_of::<GlobalNode>()
                    + n.cells.len() * size_of::<CellIndex>()
                    + n.edges.len() * 4
            })
            .sum();
        let edges: usize = self
            .edges
            .values()
            .map(|e| 4 + size_of::<GlobalEdge>() + e.windows.len() * size_of::<EdgeBox>())
            .sum();
        let index: usize = self.index.capacity()
            * (size_of::<WindowKey>() + size_of::<WindowIndex>() + 1)
            + self
                .index
                .values()
                .map(|w| w.node_cells.capacity() * size_of::<(u16, u32)>() + 4 * w.edges.capacity())
                .sum::<usize>();
        [nodes, edges, index]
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
            edges: Box::new([]),
        }
    }

    /// An edge's per-window boxes as cell rectangles.
    fn boxes_of(graph: &GlobalGraph, id: u32) -> Vec<CellRect> {
        let geometry = graph.geometry;
        graph.edges[&id]
            .windows
            .iter()
            .map(|b| b.rect(&geometry))
            .collect()
    }

    #[test]
    fn edges_find_their_halves_and_node_cells_their_nodes_across_a_seam() {
        let geometry = WindowGeometry::new(0.1, 100);
        let mut graph = GlobalGraph::new(geometry);
        // A junction of two cells on the seam x = 100 and an end far left, in another window.
        graph.insert_node(node(7, &[(99, 5), (100, 5)]));
        graph.insert_node(node(3, &[(-40, 5)]));
        let path: Vec<CellIndex> = (-40..=99).rev().map(|x| CellIndex::new(x, 5)).collect();
        let id = graph.insert_edge(7, 3, &path);
        let c = |x, y| CellIndex::new(x, y);
        assert_eq!(graph.node_at(c(100, 5)), Some(7));
        assert_eq!(graph.node_at(c(99, 5)), Some(7));
        assert_eq!(graph.node_at(c(98, 5)), None);
        assert_eq!(graph.start_of(&graph.edges[&id]), (c(99, 5), c(98, 5)));
        assert_eq!(graph.edge_at_half(7, c(99, 5), c(98, 5)), Some(id));
        assert_eq!(graph.edge_at_half(3, c(-40, 5), c(-39, 5)), Some(id));
        // The other cell of the junction, or the wrong direction, is another half.
        assert_eq!(graph.edge_at_half(7, c(100, 5), c(99, 5)), None);
        assert_eq!(graph.edge_at_half(7, c(99, 5), c(98, 4)), None);
        // Its cells' boxes, one per window: x in [-40, -1] and [0, 99], y = 5.
        let boxes = boxes_of(&graph, id);
        assert_eq!(
            boxes,
            [
                CellRect {
                    min: c(-40, 5),
                    max: c(-1, 5)
                },
                CellRect {
                    min: c(0, 5),
                    max: c(99, 5)
                },
            ]
        );
        let far = CellRect {
            min: c(-60, 0),
            max: c(-41, 9),
        };
        assert!(!graph.edges[&id].windows[0].meets(&geometry, far));
        graph.remove_edge(id);
        graph.remove_node(7);
        assert_eq!(graph.node_at(c(100, 5)), None);
        assert_eq!(graph.node_at(c(-40, 5)), Some(3));
    }

    #[test]
    fn the_largest_windows_pack_their_last_cells() {
        // 256-cell windows: cell (-1, -1) is the last of window (-1, -1), offset 65535, box 255.
        let geometry = WindowGeometry::new(0.1, 256);
        let mut graph = GlobalGraph::new(geometry);
        let c = |x, y| CellIndex::new(x, y);
        graph.insert_node(node(1, &[(-1, -1)]));
        graph.insert_node(node(2, &[(1, 1)]));
        let id = graph.insert_edge(1, 2, &[c(-1, -1), c(0, 0), c(1, 1)]);
        assert_eq!(graph.node_at(c(-1, -1)), Some(1));
        assert_eq!(graph.node_at(c(255, 255)), None);
        assert_eq!(graph.start_of(&graph.edges[&id]), (c(-1, -1), c(0, 0)));
        let boxes = boxes_of(&graph, id);
        assert_eq!(
            boxes,
            [
                CellRect {
                    min: c(-1, -1),
                    max: c(-1, -1)
                },
                CellRect {
                    min: c(0, 0),
                    max: c(1, 1)
                },
            ]
        );
    }
}
