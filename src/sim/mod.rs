//! The simulator, the only place that imports rapier2d: robot, laser, odometry, drive scripts.
//!
//! A [`Simulation`] steps a kinematic Pioneer 2 DX through a world at a fixed physics `dt`,
//! stopping it (and reporting a [`Collision`]) where a shape cast says it would touch a collider,
//! and yields [`SimEvent`]s: odometry samples, scans as [`crate::frame::SensorFrame`]s and
//! collisions. Nothing rapier-typed leaves this module.

mod drive;
mod laser;
mod noise;
mod odometry;
mod physics;
mod rng;
mod robot;
pub(crate) mod settings;
mod simulation;

pub use drive::{DriveScript, DriveSpec, EndBehaviour, VelocityStep, Waypoint};
pub use laser::{Laser, LaserSpec};
pub use noise::{LaserNoise, LaserNoiseSpec};
pub use odometry::{Odometry, OdometrySpec};
pub use physics::PhysicsScene;
pub use rng::stream;
pub use robot::{Robot, RobotSpec};
pub use settings::SettingsError;
pub use simulation::{Collision, SimConfig, SimError, SimEvent, SimStats, Simulation};
