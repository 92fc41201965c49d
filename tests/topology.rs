//! Integration tests: topology (skeleton graphs, clearance, map_server maps, `thinmap graph`).

mod ascii;
mod clearance;
mod cli;
mod laws;
mod map_server;
