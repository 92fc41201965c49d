//! Routes on a finished map's graph, and the optima they are measured against.
//!
//! [`NavSpace`] is the map as the robot sees it (drivable cells, clearance, straight lines);
//! [`RouteGraph`] is a topological graph sampled in it, on which [`RouteGraph::plan`] finds a
//! [`Route`]; [`GridSearch`] runs grid A* and Lazy Theta* on the same cells. Nothing here writes
//! back to the map.

mod grid_search;
mod maps;
mod plan;
mod route_graph;
mod space;

pub use grid_search::{GridPath, GridSearch, GridSearchKind};
pub use maps::{grow_point_obstacles, NavGraph, NavMap};
pub use plan::{Route, RouteError};
pub use route_graph::{EdgeLine, RouteGraph, ATTACH_LIMIT_M};
pub use space::{NavSpace, PIONEER_RADIUS_M};

use std::cmp::Ordering;

/// A search queue's entry, least estimate first; ties by index, so that a search never depends
/// on the heap's order.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Queued(f64, usize);

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
