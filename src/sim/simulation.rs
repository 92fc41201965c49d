//! The simulation loop: fixed physics steps, odometry and scans at their rates, collisions.

use std::collections::VecDeque;

use rand_chacha::ChaCha8Rng;

use super::robot::{integrate_arc, WheelSpeeds};
use super::{stream, DriveScript, Laser, Odometry, PhysicsScene, Robot};
use crate::frame::{LaserScan, SensorFrame};
use crate::geom::Pose2;
use crate::world::{Movable, World};

/// Everything a simulation needs besides the world, validated.
#[derive(Clone, Debug)]
pub struct SimConfig {
    pub robot: Robot,
    pub laser: Laser,
    pub odometry: Odometry,
    pub drive: DriveScript,
    /// The robot's true pose at time 0 (odometry starts there too).
    pub start: Pose2,
    /// Robot time to simulate, seconds.
    pub duration_s: f64,
    /// Physics time step, seconds.
    pub dt_s: f64,
    pub seed: u64,
}

/// A collision: the robot stopped because its next step would have touched `with`.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    pub time_s: f64,
    /// The robot's true pose, where it stopped.
    pub pose: Pose2,
    /// The name of what it touched ("wall #3", "O", ...).
    pub with: String,
}

/// What a simulation yields, in time order.
#[derive(Clone, Debug, PartialEq)]
pub enum SimEvent {
    /// An odometry update: the pose by odometry and the true body velocity.
    Odometry {
        time_s: f64,
        odom: Pose2,
        tv_m_s: f64,
        rv_rad_s: f64,
        accel_m_s2: f64,
    },
    /// A scan, with the robot's body velocity at that time.
    Scan {
        frame: SensorFrame,
        tv_m_s: f64,
        rv_rad_s: f64,
    },
    Collision(Collision),
}

/// Counts over a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimStats {
    pub physics_steps: u64,
    pub scans: u64,
    pub odometry_updates: u64,
    pub collisions: u64,
    /// Distance the robot truly travelled, metres.
    pub distance_m: f64,
    /// Robot time simulated so far, seconds.
    pub sim_time_s: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(
        "the robot's start pose ({x:.3}, {y:.3}) puts its body inside {with}, expected free space"
    )]
    StartInCollision { x: f64, y: f64, with: String },
}

/// A collision episode ends once the robot is this far from where it began (metres), so a
/// robot pressing on a wall is one collision, not one per step.
const CONTACT_RELEASE_M: f64 = 0.1;

/// A deterministic, headless simulation: an iterator of [`SimEvent`]s.
pub struct Simulation {
    cfg: SimConfig,
    movables: Vec<Movable>,
    scene: PhysicsScene,
    tick: u64,
    truth: Pose2,
    wheels: WheelSpeeds,
    odom: Pose2,
    /// The true pose at the last odometry update.
    odom_anchor: Pose2,
    last_odom_tv: f64,
    next_scan: u64,
    next_odom: u64,
    contact_at: Option<Pose2>,
    laser_rng: ChaCha8Rng,
    odometry_rng: ChaCha8Rng,
    bias_m: f64,
    pending: VecDeque<SimEvent>,
    stats: SimStats,
    ranges: Vec<f64>,
}

impl Simulation {
    pub fn new(world: &World, cfg: SimConfig) -> Result<Simulation, SimError> {
        let scene = PhysicsScene::new(world, &cfg.robot, &cfg.start, cfg.dt_s);
        let centre = [cfg.start.x, cfg.start.y];
        let overlap = scene.robot_overlap(&cfg.start).map(str::to_owned);
        if let Some(with) =
            overlap.or_else(|| world.is_inside_solid(centre).then(|| "a solid".to_owned()))
        {
            return Err(SimError::StartInCollision {
                x: cfg.start.x,
                y: cfg.start.y,
                with,
            });
        }
        let bias_m = cfg
            .laser
            .noise
            .draw_bias(&mut stream(cfg.seed, "laser_bias"));
        let bias_m = if cfg.laser.noise.enabled { bias_m } else { 0.0 };
        Ok(Simulation {
            movables: world.movables.clone(),
            scene,
            tick: 0,
            truth: cfg.start,
            wheels: WheelSpeeds::default(),
            odom: cfg.start,
            odom_anchor: cfg.start,
            last_odom_tv: 0.0,
            next_scan: 0,
            next_odom: 0,
            contact_at: None,
            laser_rng: stream(cfg.seed, "laser"),
            odometry_rng: stream(cfg.seed, "odometry"),
            bias_m,
            pending: VecDeque::new(),
            stats: SimStats::default(),
            ranges: Vec::with_capacity(cfg.laser.beams),
            cfg,
        })
    }

    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }

    pub fn stats(&self) -> &SimStats {
        &self.stats
    }

    /// The laser's systematic bias for this run, metres.
    pub fn laser_bias_m(&self) -> f64 {
        self.bias_m
    }

    pub fn time_s(&self) -> f64 {
        self.tick as f64 * self.cfg.dt_s
    }

    pub fn true_pose(&self) -> Pose2 {
        self.truth
    }

    /// Only the scans, as the mapping stack consumes them.
    pub fn frames(self) -> impl Iterator<Item = SensorFrame> {
        self.filter_map(|e| match e {
            SimEvent::Scan { frame, .. } => Some(frame),
            _ => None,
        })
    }

    /// A scan from the true pose now, without advancing time (also what the scan events hold).
    pub fn scan_now(&mut self) -> LaserScan {
        let laser = &self.cfg.laser;
        let world_from_laser = self.truth.compose(&laser.robot_from_laser);
        let noise = &laser.noise;
        let rng = &mut self.laser_rng;
        let angles: Vec<f64> = (0..laser.beams)
            .map(|i| world_from_laser.theta + laser.beam_angle_rad(i) + noise.angle_error_rad(rng))
            .collect();
        self.ranges.clear();
        self.scene.cast_rays(
            world_from_laser.translation(),
            angles.into_iter(),
            laser.max_range_m,
            &mut self.ranges,
        );
        noise.apply(
            &mut self.ranges,
            laser.max_range_m,
            self.bias_m,
            &mut self.laser_rng,
        );
        LaserScan {
            start_angle_rad: laser.start_angle_rad,
            angle_step_rad: laser.angle_step_rad,
            max_range_m: laser.max_range_m,
            ranges_m: self.ranges.clone(),
            robot_from_laser: laser.robot_from_laser,
        }
    }

    /// Queues the odometry update and the scan due at the current tick.
    fn emit_due(&mut self) {
        let t = self.time_s();
        let (tv, rv) = self.cfg.robot.body_velocity(self.wheels);
        let due = |k: u64, rate: f64| t + 1e-9 >= k as f64 / rate;
        if due(self.next_odom, self.cfg.odometry.rate_hz) {
            self.odom = self.cfg.odometry.advance(
                self.odom,
                self.odom_anchor,
                self.truth,
                &mut self.odometry_rng,
            );
            self.odom_anchor = self.truth;
            let accel = (tv - self.last_odom_tv) * self.cfg.odometry.rate_hz;
            self.last_odom_tv = tv;
            self.next_odom += 1;
            self.stats.odometry_updates += 1;
            self.pending.push_back(SimEvent::Odometry {
                time_s: t,
                odom: self.odom,
                tv_m_s: tv,
                rv_rad_s: rv,
                accel_m_s2: accel,
            });
        }
        if due(self.next_scan, self.cfg.laser.rate_hz) {
            let scan = self.scan_now();
            // Between odometry updates the odometry pose follows the true motion since the last one.
            let odom = self
                .odom
                .compose(&self.odom_anchor.inverse().compose(&self.truth));
            self.next_scan += 1;
            self.stats.scans += 1;
            let frame = SensorFrame {
                time_s: t,
                time_decimals: 6,
                scan_odom: None,
                scan,
                odom,
                truth: Some(self.truth),
                corrected: None,
            };
            self.pending.push_back(SimEvent::Scan {
                frame,
                tv_m_s: tv,
                rv_rad_s: rv,
            });
        }
    }

    /// Advances one physics step.
    pub fn step(&mut self) {
        let dt = self.cfg.dt_s;
        let t = self.time_s();
        let (v_cmd, omega_cmd) = self.cfg.drive.command(t, &self.truth);
        let command = self.cfg.robot.wheels_for(v_cmd, omega_cmd);
        self.wheels = self.cfg.robot.accelerate(self.wheels, command, dt);
        let (v, omega) = self.cfg.robot.body_velocity(self.wheels);
        let mut blocked = None;
        if v != 0.0 || omega != 0.0 {
            let target = integrate_arc(self.truth, v, omega, dt);
            match self.scene.sweep_robot(&self.truth, &target) {
                Some(with) => blocked = Some(with.to_owned()),
                None => {
                    self.stats.distance_m +=
                        (target.x - self.truth.x).hypot(target.y - self.truth.y);
                    self.truth = target;
                }
            }
        }
        if blocked.is_none() && self.scene.has_movers() {
            blocked = self.scene.robot_overlap(&self.truth).map(str::to_owned);
        }
        if let Some(with) = blocked {
            // Blocked wheels do not turn: the odometry sees the stop, as a real robot's would.
            self.wheels = WheelSpeeds::default();
            if self.contact_at.is_none() {
                self.contact_at = Some(self.truth);
                self.stats.collisions += 1;
                self.pending.push_back(SimEvent::Collision(Collision {
                    time_s: t,
                    pose: self.truth,
                    with,
                }));
            }
        } else if let Some(at) = self.contact_at {
            if (at.x - self.truth.x).hypot(at.y - self.truth.y) > CONTACT_RELEASE_M {
                self.contact_at = None;
            }
        }
        self.tick += 1;
        self.stats.physics_steps += 1;
        let next_t = self.time_s();
        self.stats.sim_time_s = next_t;
        self.scene
            .step(&self.truth, self.movables.iter().map(|m| m.pose_at(next_t)));
    }
}

impl Iterator for Simulation {
    type Item = SimEvent;

    fn next(&mut self) -> Option<SimEvent> {
        loop {
            if let Some(e) = self.pending.pop_front() {
                return Some(e);
            }
            if self.time_s() > self.cfg.duration_s + 1e-9 {
                return None;
            }
            self.emit_due();
            self.step();
        }
    }
}
