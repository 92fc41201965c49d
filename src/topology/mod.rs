//! The skeleton as a topological graph: nodes, edges, clearance.
//!
//! [`graph_of_free_space`] is the whole stage: free space → Zhang-Suen skeleton → [`Graph`],
//! with clearance from the obstacle cells.

mod adjacency;
mod assemble;
mod clearance;
mod extract;
mod graph;
mod simplify;

pub use assemble::POLYLINE_TOLERANCE_CELLS;
pub(crate) use assemble::{chain_edge, listed_backwards};
pub use clearance::{ClearanceMap, ColumnClearance};
pub use extract::extract_graph;
pub(crate) use extract::links_beyond_spanning_tree;
pub use graph::{component_count, Cell, Edge, EdgeId, Graph, Node, NodeId, NodeKind};
pub use simplify::douglas_peucker;

use crate::geom::RasterFrame;
use crate::thinning::BitGrid;

/// A map's skeleton and its graph.
#[derive(Clone, Debug)]
pub struct SkeletonGraph {
    pub skeleton: BitGrid,
    pub clearance: ClearanceMap,
    pub graph: Graph,
}

/// Thins `free` (this is the one place the graph stage calls thinning) and extracts the graph,
/// clearance measured to the `obstacles` cells. Both grids cover `frame`.
pub fn graph_of_free_space(
    free: &BitGrid,
    obstacles: &BitGrid,
    frame: &RasterFrame,
) -> SkeletonGraph {
    let skeleton = crate::thinning::thin(free);
    let clearance = ClearanceMap::from_obstacles(obstacles, frame.resolution_m);
    let graph = extract_graph(&skeleton, frame, &clearance);
    SkeletonGraph {
        skeleton,
        clearance,
        graph,
    }
}
