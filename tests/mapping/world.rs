//! Synthetic scans: a laser ray-cast against wall segments, and a robot driving waypoints.

use thinmap::frame::{LaserScan, SensorFrame};
use thinmap::geom::Pose2;
use thinmap::mapping::{Mapper, MappingConfig, MappingSettings, ScanStats};

/// Walls as segments, metres.
#[derive(Clone, Debug, Default)]
pub struct World {
    pub walls: Vec<[[f64; 2]; 2]>,
}

impl World {
    /// The four sides of the rectangle from `min` to `max`.
    pub fn rect(mut self, min: [f64; 2], max: [f64; 2]) -> Self {
        let corners = [min, [max[0], min[1]], max, [min[0], max[1]]];
        for i in 0..4 {
            self.walls.push([corners[i], corners[(i + 1) % 4]]);
        }
        self
    }

    pub fn wall(mut self, a: [f64; 2], b: [f64; 2]) -> Self {
        self.walls.push([a, b]);
        self
    }

    /// The same world moved by `offset`.
    pub fn shifted(&self, offset: [f64; 2]) -> Self {
        let moved = |p: [f64; 2]| [p[0] + offset[0], p[1] + offset[1]];
        Self {
            walls: self
                .walls
                .iter()
                .map(|w| [moved(w[0]), moved(w[1])])
                .collect(),
        }
    }

    /// An LMS200 in its 361-beam mode (0.5° over 180°, 8 m here), at the robot's centre.
    pub fn scan(&self, world_from_robot: Pose2) -> LaserScan {
        let max_range_m = 8.0;
        let start_angle_rad = -std::f64::consts::FRAC_PI_2;
        let angle_step_rad = std::f64::consts::PI / 360.0;
        let ranges_m = (0..361)
            .map(|i| {
                let angle = world_from_robot.theta + start_angle_rad + i as f64 * angle_step_rad;
                let (sin, cos) = angle.sin_cos();
                let range = self.cast([world_from_robot.x, world_from_robot.y], [cos, sin]);
                if range < max_range_m {
                    range
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        LaserScan {
            start_angle_rad,
            angle_step_rad,
            max_range_m,
            ranges_m,
            robot_from_laser: Pose2::IDENTITY,
        }
    }

    /// Distance along the ray from `origin` in unit direction `dir` to the nearest wall.
    fn cast(&self, origin: [f64; 2], dir: [f64; 2]) -> f64 {
        let mut best = f64::INFINITY;
        for [a, b] in &self.walls {
            let e = [b[0] - a[0], b[1] - a[1]];
            let denom = dir[0] * e[1] - dir[1] * e[0];
            if denom.abs() < 1e-12 {
                continue;
            }
            let w = [a[0] - origin[0], a[1] - origin[1]];
            let t = (w[0] * e[1] - w[1] * e[0]) / denom;
            let s = (w[0] * dir[1] - w[1] * dir[0]) / denom;
            if t > 1e-9 && (0.0..=1.0).contains(&s) {
                best = best.min(t);
            }
        }
        best
    }
}

/// Poses every `step_m` along the waypoints, heading along each leg.
pub fn drive(waypoints: &[[f64; 2]], step_m: f64) -> Vec<Pose2> {
    let mut poses = Vec::new();
    for leg in waypoints.windows(2) {
        let (a, b) = (leg[0], leg[1]);
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        let heading = (b[1] - a[1]).atan2(b[0] - a[0]);
        let steps = (length / step_m).ceil().max(1.0) as usize;
        for k in 0..steps {
            let t = k as f64 / steps as f64;
            poses.push(Pose2::new(
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]),
                heading,
            ));
        }
    }
    poses
}

pub fn frame(world: &World, pose: Pose2, time_s: f64) -> SensorFrame {
    SensorFrame {
        time_s,
        time_decimals: 6,
        scan_odom: None,
        scan: world.scan(pose),
        odom: pose,
        truth: Some(pose),
        corrected: None,
    }
}

/// Mapping settings with eviction on, forgetting as the paper does, or off.
pub fn config(evict: bool) -> MappingConfig {
    let mut settings = MappingSettings::default();
    settings.grid.evict_far_windows = evict;
    settings.grid.evicted_cells = thinmap::grid::EvictedCells::Forget;
    MappingConfig::try_from(settings).expect("valid settings")
}

/// Maps the drive, calling `after` after every scan.
pub fn map_drive(
    world: &World,
    poses: &[Pose2],
    config: MappingConfig,
    mut after: impl FnMut(&Mapper, &ScanStats),
) -> Mapper {
    let mut mapper = Mapper::new(config);
    for (i, &pose) in poses.iter().enumerate() {
        let stats = mapper.process(&frame(world, pose, i as f64 * 0.1), pose);
        after(&mapper, &stats);
    }
    mapper
}
