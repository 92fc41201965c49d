//! World files: static geometry, named and movable objects, map_server maps; the ground truth.
