//! The topological graph: nodes at ends, junctions and isolated cells, edges along skeleton
//! chains, all in world metres with the raster cells they came from.

use serde::{Deserialize, Serialize};

pub use crate::geom::Cell;
use crate::geom::RasterFrame;

/// A node's index in [`Graph::nodes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct NodeId(pub u32);

/// An edge's index in [`Graph::edges`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct EdgeId(pub u32);

/// What a node stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// A skeleton cell with one branch: the end of a dead end. Degree 1.
    End,
    /// A meet point: a cluster of adjacent skeleton cells with three or more branches. Degree ≥ 3.
    Junction,
    /// A skeleton cell with no neighbour. Degree 0.
    Isolated,
    /// A node placed on a ring that has no junction (at its first cell in row-major order), so
    /// that the ring is a cycle of the graph: one self-loop, degree 2.
    Ring,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub id: NodeId,
    pub kind: NodeKind,
    /// The node's place: the centre of its cells (for a junction cluster, their mean).
    pub position_m: [f64; 2],
    /// Clearance at the node's cell nearest to `position_m` (m; infinite without obstacles).
    pub clearance_m: f64,
    /// The skeleton cells the node stands for, row-major; the first is its anchor.
    pub cells: Vec<Cell>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    pub id: EdgeId,
    pub from: NodeId,
    pub to: NodeId,
    /// The skeleton cells strictly between the two nodes, in order from `from` to `to`. Empty
    /// where two nodes touch.
    pub cells: Vec<Cell>,
    /// Length of the path from `from`'s position through the cell centres to `to`'s position (m).
    pub length_m: f64,
    /// The path simplified by Douglas-Peucker (see [`super::POLYLINE_TOLERANCE_CELLS`]), in world
    /// metres; it starts at `from`'s position and ends at `to`'s.
    pub polyline_m: Vec<[f64; 2]>,
    /// Minimum and mean clearance over the edge's cells and its two nodes (m).
    pub min_clearance_m: f64,
    pub mean_clearance_m: f64,
}

impl Edge {
    /// An edge whose clearance is summarised from `clearance_samples` (metres, taken along it,
    /// its two nodes included): every graph of the bench, thinned or exact, measures edges so.
    pub fn measured(
        id: EdgeId,
        (from, to): (NodeId, NodeId),
        cells: Vec<Cell>,
        length_m: f64,
        polyline_m: Vec<[f64; 2]>,
        clearance_samples: &[f64],
    ) -> Self {
        Self {
            id,
            from,
            to,
            cells,
            length_m,
            polyline_m,
            min_clearance_m: (clearance_samples.iter().copied()).fold(f64::INFINITY, f64::min),
            mean_clearance_m: clearance_samples.iter().sum::<f64>()
                / clearance_samples.len() as f64,
        }
    }
}

/// A topological graph on a raster. Self-loops and parallel edges are allowed: they are what the
/// skeleton has.
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    pub frame: RasterFrame,
    pub nodes: Vec<Node>,
    pub edges: Vec<Edge>,
}

impl Graph {
    pub fn node(&self, id: NodeId) -> Option<&Node> {
        self.nodes.get(id.0 as usize)
    }

    pub fn edge(&self, id: EdgeId) -> Option<&Edge> {
        self.edges.get(id.0 as usize)
    }

    /// Degree of every node, indexed by id; a self-loop counts twice.
    pub fn degrees(&self) -> Vec<usize> {
        let mut degrees = vec![0; self.nodes.len()];
        for edge in &self.edges {
            for end in [edge.from, edge.to] {
                if let Some(d) = degrees.get_mut(end.0 as usize) {
                    *d += 1;
                }
            }
        }
        degrees
    }

    /// Number of connected components (an isolated node is one).
    pub fn component_count(&self) -> usize {
        component_count(self.nodes.len(), self.edges.iter().map(|e| (e.from, e.to)))
    }

    /// The number of independent cycles, E − V + C: for a skeleton graph, its number of holes.
    pub fn cycle_rank(&self) -> usize {
        (self.edges.len() + self.component_count()).saturating_sub(self.nodes.len())
    }

    pub fn count_kind(&self, kind: NodeKind) -> usize {
        self.nodes.iter().filter(|n| n.kind == kind).count()
    }
}

/// Connected components of a multigraph of `node_count` nodes given as edge end pairs (ids out of
/// range are ignored). Shared by [`Graph`] and readers of graph files.
pub fn component_count(node_count: usize, edges: impl Iterator<Item = (NodeId, NodeId)>) -> usize {
    let mut parent: Vec<usize> = (0..node_count).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut components = node_count;
    for (a, b) in edges {
        let (a, b) = (a.0 as usize, b.0 as usize);
        if a >= node_count || b >= node_count {
            continue;
        }
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            parent[ra] = rb;
            components -= 1;
        }
    }
    components
}
