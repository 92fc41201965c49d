//! Files in and out: PGM images, map_server maps, CARMEN logs and ROS 2 bags, graph JSON and nav2's GeoJSON, and writing outputs safely.

mod atomic;
pub mod carmen;
pub mod carmen_read;
pub mod graph_geojson;
pub mod graph_json;
pub mod grey;
pub mod map_server;
pub mod pgm;
pub mod rosbag;

pub use atomic::write_atomically;
