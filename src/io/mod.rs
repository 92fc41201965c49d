//! Files in and out: PGM images, map_server maps, graph JSON, and writing outputs safely.

mod atomic;
pub mod carmen;
pub mod graph_json;
pub mod map_server;
pub mod pgm;

pub use atomic::write_atomically;

/// The largest raster any reader accepts (cells), checked before allocating: 10^8 cells is a
/// 1 km × 1 km map at 10 cm, far beyond any building, and 100 MB as bytes.
pub const MAX_RASTER_CELLS: usize = 100_000_000;
