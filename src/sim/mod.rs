//! The simulator, the only place that imports rapier2d: robot, laser, odometry, drive scripts.
