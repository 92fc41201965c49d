//! The occupancy grid: log-odds cells in hashed windows, ray traversal and scan insertion.
