//! thinmap: a test bench for thinning-based topological robot maps.
//!
//! The pipeline, as data flowing through it:
//!
//! ```text
//! worlds/*.ron ─► world (geometry, the truth) ─────────────────────────► checks
//!                    │
//!                    ▼
//! sim (rapier2d: Pioneer 2 DX, LMS200, odometry) ─► SensorFrame stream ─► grid ─► thinning ─► topology
//! CARMEN logs (real robots) ──────────────────────►
//! ```
//!
//! A [`frame::SensorFrame`] is one timestamped scan with its poses; the mapping stack consumes frames
//! and never knows whether they came from the simulator or a log. `grid`, `thinning` and `topology`
//! need no physics: they are tested from ASCII grids and plain scans.

mod bits;
mod fast_hash;
pub mod features;
pub mod frame;
pub mod gen;
pub mod geom;
pub mod grid;
pub mod hybrid;
pub mod io;
pub mod localization;
pub mod mapping;
pub mod navigation;
pub mod out_of_range;
pub mod record;
pub mod render;
pub mod replay;
pub mod ron_file;
pub mod rooms;
pub mod scenario;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod thinning;
pub mod topology;
pub mod truth;
pub mod world;
