//! Where things are in a bag: the transform tree (a laser's mounting on the robot) and the
//! robot's pose over time (from odometry or from `/tf`), looked up at a scan's stamp.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Quaternion as NaQuaternion, Translation3, UnitQuaternion, Vector3};

use super::messages::Pose3;
use crate::geom::{wrap_angle, Pose2};

/// The fixed frames of a bag: each child's parent and the transform `parent_from_child`, from
/// `/tf_static`, and the first value of every `/tf` link that is not the robot's motion.
#[derive(Clone, Debug, Default)]
pub struct TfTree {
    links: BTreeMap<String, (String, Isometry3<f64>)>,
}

/// How a laser sits on the robot, in the plane.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Mount {
    /// `robot_from_laser`: the laser's position and the heading of its x axis.
    #[serde(skip)]
    pub robot_from_laser: Pose2,
    /// The laser's z axis points down: its beams turn clockwise seen from above.
    pub upside_down: bool,
}

fn isometry(pose: &Pose3) -> Option<Isometry3<f64>> {
    let (t, q) = (pose.translation, pose.rotation);
    let q = NaQuaternion::new(q.w, q.x, q.y, q.z);
    // A zero (or NaN) quaternion is no rotation at all: refused, not normalized into NaN.
    if !pose.is_finite() || q.norm() < 1e-9 {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::from_quaternion(q),
    ))
}

impl TfTree {
    /// Adds `parent_from_child`; a link already known keeps its first value (a static tree does
    /// not move). Returns false for a transform that is not finite or not a rotation.
    pub fn add(&mut self, parent: &str, child: &str, transform: &Pose3) -> bool {
        let Some(iso) = isometry(transform) else {
            return false;
        };
        if parent != child {
            (self.links)
                .entry(child.to_owned())
                .or_insert_with(|| (parent.to_owned(), iso));
        }
        true
    }

    /// `root_from_frame` and the root's name, following parents (a cycle stops the walk).
    fn root_from(&self, frame: &str) -> (String, Isometry3<f64>) {
        let (mut name, mut root_from) = (frame.to_owned(), Isometry3::identity());
        for _ in 0..=self.links.len() {
            match self.links.get(&name) {
                Some((parent, parent_from)) => {
                    root_from = parent_from * root_from;
                    name = parent.clone();
                }
                None => break,
            }
        }
        (name, root_from)
    }

    /// The laser frame's mounting on `base`, if the tree joins them.
    pub fn mount(&self, base: &str, laser: &str) -> Option<Mount> {
        let (base_root, root_from_base) = self.root_from(base);
        let (laser_root, root_from_laser) = self.root_from(laser);
        if base_root != laser_root {
            return None;
        }
        let base_from_laser = root_from_base.inverse() * root_from_laser;
        let x_axis = base_from_laser.rotation * Vector3::x();
        let z_axis = base_from_laser.rotation * Vector3::z();
        let t = base_from_laser.translation.vector;
        Some(Mount {
            robot_from_laser: Pose2::new(t.x, t.y, x_axis.y.atan2(x_axis.x)),
            upside_down: z_axis.z < 0.0,
        })
    }
}

/// The robot's planar pose at the stamps a source gave it, in time order.
#[derive(Clone, Debug, Default)]
pub struct PoseTrack {
    poses: Vec<(i64, Pose2)>,
}

impl PoseTrack {
    pub fn push(&mut self, stamp_ns: i64, pose: Pose2) {
        if pose.is_finite() {
            self.poses.push((stamp_ns, pose));
        }
    }

    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// Orders the poses by stamp (stable: of equal stamps the first recorded is used).
    pub fn finish(&mut self) {
        self.poses.sort_by_key(|(t, _)| *t);
    }

    /// The pose at `stamp_ns`: a pose of that stamp as given, else interpolated between the two
    /// around it (linearly, the heading along the shorter turn); none outside the track.
    pub fn at(&self, stamp_ns: i64) -> Option<Pose2> {
        let i = self.poses.partition_point(|(t, _)| *t < stamp_ns);
        let (t1, p1) = *self.poses.get(i)?;
        if t1 == stamp_ns {
            return Some(p1);
        }
        let (t0, p0) = *self.poses.get(i.checked_sub(1)?)?;
        let f = (stamp_ns - t0) as f64 / (t1 - t0) as f64;
        Some(Pose2::new(
            p0.x + f * (p1.x - p0.x),
            p0.y + f * (p1.y - p0.y),
            wrap_angle(p0.theta + f * wrap_angle(p1.theta - p0.theta)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::rosbag::messages::{Quaternion, Vector3 as V3};

    fn pose3(x: f64, yaw: f64, roll: f64) -> Pose3 {
        let q = UnitQuaternion::from_euler_angles(roll, 0.0, yaw);
        Pose3 {
            translation: V3 { x, y: 0.0, z: 0.3 },
            rotation: Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        }
    }

    #[test]
    fn mount_composes_the_chain_and_sees_an_upside_down_laser() {
        let mut tree = TfTree::default();
        assert!(tree.add("base_footprint", "base_link", &pose3(0.1, 0.0, 0.0)));
        assert!(tree.add("base_link", "laser", &pose3(0.2, 0.5, 0.0)));
        assert!(tree.add(
            "base_link",
            "flipped",
            &pose3(0.2, 0.0, std::f64::consts::PI)
        ));
        let m = tree.mount("base_footprint", "laser").unwrap();
        assert!((m.robot_from_laser.x - 0.3).abs() < 1e-12);
        assert!((m.robot_from_laser.theta - 0.5).abs() < 1e-12);
        assert!(!m.upside_down);
        assert!(tree.mount("base_footprint", "flipped").unwrap().upside_down);
        // The inverse direction: the base seen from the laser's parent.
        let up = tree.mount("laser", "base_link").unwrap();
        assert!((up.robot_from_laser.theta + 0.5).abs() < 1e-12);
        assert_eq!(tree.mount("base_link", "elsewhere"), None);
        let zero = Pose3 {
            translation: V3::default(),
            rotation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 0.0,
            },
        };
        assert!(!tree.add("base_link", "broken", &zero));
    }

    #[test]
    fn track_interpolates_inside_and_refuses_outside() {
        let mut track = PoseTrack::default();
        track.push(2_000, Pose2::new(2.0, 0.0, 3.0));
        track.push(1_000, Pose2::new(0.0, 0.0, -3.0));
        track.finish();
        assert_eq!(track.at(1_000), Some(Pose2::new(0.0, 0.0, -3.0)));
        let mid = track.at(1_500).unwrap();
        assert!((mid.x - 1.0).abs() < 1e-12);
        // Halfway from −3 to 3 rad the short way is through ±π, not through 0.
        assert!((mid.theta.abs() - std::f64::consts::PI).abs() < 1e-9);
        assert_eq!(track.at(999), None);
        assert_eq!(track.at(2_001), None);
    }
}
