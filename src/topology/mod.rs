//! The skeleton as a topological graph: nodes, edges, clearance.
