//! Scenario files: which world, how the robot drives, sensor and mapping settings, checks.

pub mod check;
