//! Integration tests: topology (skeleton graphs, clearance, map_server maps, `thinmap graph`).
//!
//! The `#[path]`s keep the submodules under tests/topology/ whether this file is compiled as a
//! module of tests/tests.rs or, by Cargo's test auto-discovery, on its own.

#[path = "topology/ascii.rs"]
mod ascii;
#[path = "topology/clearance.rs"]
mod clearance;
#[path = "topology/cli.rs"]
mod cli;
#[path = "topology/graph_laws.rs"]
mod graph_laws;
#[path = "topology/laws.rs"]
mod laws;
#[path = "topology/map_server.rs"]
mod map_server;
