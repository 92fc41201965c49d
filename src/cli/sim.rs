use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use thinmap::io::carmen::{CarmenWriter, LaserParams, RobotLaser};
use thinmap::io::write_atomically;
use thinmap::scenario::Scenario;
use thinmap::sim::{SimEvent, SimStats};

#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    /// Where to write the CARMEN log.
    #[arg(long)]
    pub log: PathBuf,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Overrides the scenario's duration (seconds of robot time).
    #[arg(long)]
    pub duration: Option<f64>,
}

pub fn run(args: SimArgs) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(seed) = args.seed {
        scenario.config.seed = seed;
    }
    if let Some(duration_s) = args.duration {
        scenario.set_duration(duration_s)?;
    }
    let summary = simulate_to_log(&scenario, &args.log)?;
    summary.print(&args.log);
    Ok(ExitCode::SUCCESS)
}

/// What a simulated run did, for the terminal.
pub struct Summary {
    pub stats: SimStats,
    pub collisions: Vec<String>,
    pub wall_time_s: f64,
    pub log_bytes: usize,
}

impl Summary {
    pub fn print(&self, log: &Path) {
        let s = &self.stats;
        let factor = if self.wall_time_s > 0.0 {
            s.sim_time_s / self.wall_time_s
        } else {
            f64::INFINITY
        };
        println!(
            "simulated {:.1} s of robot time in {:.2} s ({:.0}× real time): {} scans, {} odometry updates, {:.1} m driven",
            s.sim_time_s, self.wall_time_s, factor, s.scans, s.odometry_updates, s.distance_m
        );
        println!(
            "wrote {} ({:.1} MB)",
            log.display(),
            self.log_bytes as f64 / 1e6
        );
        if self.collisions.is_empty() {
            println!("collisions: none");
        } else {
            println!("collisions: {}", self.collisions.len());
            for c in &self.collisions {
                println!("  {c}");
            }
        }
    }
}

/// Runs the scenario and writes its CARMEN log (atomically, once the run is complete).
pub fn simulate_to_log(scenario: &Scenario, log: &Path) -> anyhow::Result<Summary> {
    let started = Instant::now();
    let sim = scenario.simulation()?;
    let cfg = sim.config().clone();
    let mut w = CarmenWriter::new();
    w.comment(&format!(
        "thinmap sim {} seed {} duration {} s",
        scenario.path.display(),
        cfg.seed,
        cfg.duration_s
    ));
    w.comment(&format!(
        "laser bias {:.6} m (systematic, fixed for the run)",
        sim.laser_bias_m()
    ));
    w.comment(
        "message formats: PARAM ODOM TRUEPOS ROBOTLASER1; # COLLISION time x y theta with NAME",
    );
    w.laser_params(&LaserParams {
        robot_from_laser: cfg.laser.robot_from_laser,
        fov_rad: cfg.laser.fov_rad(),
        resolution_rad: cfg.laser.angle_step_rad,
        max_range_m: cfg.laser.max_range_m,
    });
    let accuracy_m = if cfg.laser.noise.enabled {
        cfg.laser.noise.range_sigma_m
    } else {
        0.0
    };
    let mut collisions = Vec::new();
    let mut sim = sim;
    for event in sim.by_ref() {
        match event {
            SimEvent::Odometry {
                time_s,
                odom,
                tv_m_s,
                rv_rad_s,
                accel_m_s2,
            } => w.odom(time_s, &odom, tv_m_s, rv_rad_s, accel_m_s2),
            SimEvent::Scan {
                frame,
                tv_m_s,
                rv_rad_s,
            } => {
                if let Some(truth) = frame.truth {
                    w.truepos(frame.time_s, &truth, &frame.odom);
                }
                w.robot_laser(&RobotLaser {
                    time_s: frame.time_s,
                    scan: &frame.scan,
                    accuracy_m,
                    odom: frame.odom,
                    tv_m_s,
                    rv_rad_s,
                });
            }
            SimEvent::Collision(c) => {
                let line = format!(
                    "COLLISION {:.6} {:.6} {:.6} {:.6} with {}",
                    c.time_s, c.pose.x, c.pose.y, c.pose.theta, c.with
                );
                w.comment(&line);
                collisions.push(format!(
                    "at {:.2} s, ({:.3}, {:.3}): stopped at {}",
                    c.time_s, c.pose.x, c.pose.y, c.with
                ));
            }
        }
    }
    let log_bytes = w.len();
    write_atomically(log, &w.into_bytes())
        .with_context(|| format!("{}: cannot write the log", log.display()))?;
    Ok(Summary {
        stats: sim.stats().clone(),
        collisions,
        wall_time_s: started.elapsed().as_secs_f64(),
        log_bytes,
    })
}
