//! Movable objects: a shape at rest and a scripted motion, a pure function of time.

use super::Solid;
use crate::geom::Pose2;

/// A scripted motion, validated (durations positive, paths of at least two distinct points).
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    Slide {
        offset_m: [f64; 2],
        start_s: f64,
        duration_s: f64,
    },
    Swing {
        hinge_m: [f64; 2],
        angle_rad: f64,
        start_s: f64,
        duration_s: f64,
    },
    /// A closed loop: `path_m[0]` is where the shape stands at time 0.
    Loop {
        path_m: Vec<[f64; 2]>,
        speed_m_s: f64,
    },
}

/// A kinematic object of the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Movable {
    pub name: String,
    /// The shape as it stands at time 0.
    pub rest: Solid,
    pub motion: Motion,
}

impl Movable {
    /// `world_from_rest` at time `time_s`: where the shape at rest is moved to.
    pub fn pose_at(&self, time_s: f64) -> Pose2 {
        self.motion.pose_at(time_s)
    }

    /// The object's solid at time `time_s`.
    pub fn solid_at(&self, time_s: f64) -> Solid {
        self.rest.transformed(&self.pose_at(time_s))
    }
}

impl Motion {
    /// When a one-off motion (slide, swing) moves, seconds; `None` for a loop, which never ends.
    pub fn active_interval_s(&self) -> Option<(f64, f64)> {
        match self {
            Motion::Slide {
                start_s,
                duration_s,
                ..
            }
            | Motion::Swing {
                start_s,
                duration_s,
                ..
            } => Some((*start_s, start_s + duration_s)),
            Motion::Loop { .. } => None,
        }
    }

    pub fn pose_at(&self, time_s: f64) -> Pose2 {
        match self {
            Motion::Slide {
                offset_m,
                start_s,
                duration_s,
            } => {
                let f = progress(time_s, *start_s, *duration_s);
                Pose2::new(offset_m[0] * f, offset_m[1] * f, 0.0)
            }
            Motion::Swing {
                hinge_m,
                angle_rad,
                start_s,
                duration_s,
            } => {
                let theta = angle_rad * progress(time_s, *start_s, *duration_s);
                // Rotation about the hinge: h − R·h + R·p.
                let (s, c) = theta.sin_cos();
                let [hx, hy] = *hinge_m;
                Pose2::new(hx - (c * hx - s * hy), hy - (s * hx + c * hy), theta)
            }
            Motion::Loop { path_m, speed_m_s } => {
                let at = point_on_loop(path_m, speed_m_s * time_s.max(0.0));
                Pose2::new(at[0] - path_m[0][0], at[1] - path_m[0][1], 0.0)
            }
        }
    }
}

fn progress(time_s: f64, start_s: f64, duration_s: f64) -> f64 {
    ((time_s - start_s) / duration_s).clamp(0.0, 1.0)
}

/// Loop length in metres (the closing leg included).
pub(super) fn loop_length_m(path_m: &[[f64; 2]]) -> f64 {
    (0..path_m.len())
        .map(|i| {
            let (a, b) = (path_m[i], path_m[(i + 1) % path_m.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

fn point_on_loop(path_m: &[[f64; 2]], distance_m: f64) -> [f64; 2] {
    let total = loop_length_m(path_m);
    let mut rest = distance_m.rem_euclid(total);
    for i in 0..path_m.len() {
        let (a, b) = (path_m[i], path_m[(i + 1) % path_m.len()]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if rest <= len && len > 0.0 {
            let f = rest / len;
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        }
        rest -= len;
    }
    path_m[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn slide_moves_linearly_then_stays() {
        let m = Motion::Slide {
            offset_m: [2.0, 0.0],
            start_s: 1.0,
            duration_s: 2.0,
        };
        assert_eq!(m.pose_at(0.0), Pose2::new(0.0, 0.0, 0.0));
        assert_eq!(m.pose_at(2.0), Pose2::new(1.0, 0.0, 0.0));
        assert_eq!(m.pose_at(10.0), Pose2::new(2.0, 0.0, 0.0));
    }

    #[test]
    fn swing_keeps_the_hinge_fixed() {
        let m = Motion::Swing {
            hinge_m: [3.0, 1.0],
            angle_rad: FRAC_PI_2,
            start_s: 0.0,
            duration_s: 1.0,
        };
        let p = m.pose_at(5.0);
        let h = p.transform_point([3.0, 1.0]);
        assert!((h[0] - 3.0).abs() < 1e-12 && (h[1] - 1.0).abs() < 1e-12);
        let q = p.transform_point([4.0, 1.0]);
        assert!((q[0] - 3.0).abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn loop_returns_to_its_start() {
        let m = Motion::Loop {
            path_m: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            speed_m_s: 0.5,
        };
        let p = m.pose_at(8.0);
        assert!(p.x.abs() < 1e-12 && p.y.abs() < 1e-12);
        let p = m.pose_at(5.0);
        assert!((p.x - 0.5).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
    }
}
