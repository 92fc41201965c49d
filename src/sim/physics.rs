//! The rapier2d scene: the world's solids as fixed colliders, movables and the robot as
//! kinematic bodies; ray casts for the laser and shape casts for the robot's motion.
//!
//! The physics runs in `f32`; poses stay `f64` outside this file.

use rapier2d::parry::query::NonlinearRigidMotion;
use rapier2d::prelude::*;

use super::Robot;
use crate::geom::Pose2;
use crate::world::{Part, Segment, Solid, SolidKind, World};

/// The physics side of a simulation.
pub struct PhysicsScene {
    world: PhysicsWorld,
    robot_body: RigidBodyHandle,
    robot_shape: Cuboid,
    /// Kinematic bodies of the world's movables, in the world's order.
    movers: Vec<RigidBodyHandle>,
    /// What each collider is, by its `user_data`, for collision reports.
    names: Vec<String>,
}

/// Slack of the free-step test around the swept body (metres), well above f32 rounding.
const SWEEP_MARGIN_M: f32 = 0.01;

fn vec2(p: [f64; 2]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32)
}

fn pose(p: &Pose2) -> Pose {
    Pose::new(Vector::new(p.x as f32, p.y as f32), p.theta as f32)
}

/// Disc colliders for the circle parts (the only parts not collided by their outline).
fn discs(parts: &[Part]) -> impl Iterator<Item = ColliderBuilder> + '_ {
    parts.iter().filter_map(|part| match part {
        Part::Circle { center_m, radius_m } => {
            Some(ColliderBuilder::ball(*radius_m as f32).translation(vec2(*center_m)))
        }
        Part::Convex(_) | Part::Concave(_) => None,
    })
}

/// Segments as one polyline collider: the laser and the robot (which never starts inside a
/// solid) only ever meet a solid's outline.
fn segments_collider(segments: &[Segment]) -> ColliderBuilder {
    let vertices = segments
        .iter()
        .flat_map(|s| [vec2(s.a), vec2(s.b)])
        .collect();
    let indices = (0..segments.len() as u32)
        .map(|i| [2 * i, 2 * i + 1])
        .collect();
    ColliderBuilder::polyline(vertices, Some(indices))
}

fn describe(solid: &Solid, index: usize) -> String {
    if !solid.name.is_empty() {
        return solid.name.clone();
    }
    let kind = match solid.kind {
        SolidKind::Wall => "wall",
        SolidKind::Box => "box",
        SolidKind::Polygon => "polygon",
        SolidKind::Circle => "circle",
        SolidKind::Cells => "occupied cells",
    };
    format!("{kind} #{index}")
}

impl PhysicsScene {
    /// Builds the scene with the robot at `start` and movables at time 0.
    pub fn new(world: &World, robot: &Robot, start: &Pose2, dt_s: f64) -> PhysicsScene {
        let mut physics = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = dt_s as f32;
        let mut names = Vec::new();
        let ground = physics.insert_body(RigidBodyBuilder::fixed());
        // Static solids collide by the visible outline of their union (the world's truth), one
        // polyline per solid: ray casts against segments are exact, where convex polygons would
        // go through GJK and its tolerance. Circles stay exact discs.
        let mut outlines: Vec<Vec<Segment>> = vec![Vec::new(); world.solids.len()];
        for (segment, &owner) in world
            .wall_segments()
            .iter()
            .zip(world.wall_segment_owners())
        {
            outlines[owner].push(*segment);
        }
        for (i, (solid, outline)) in world.solids.iter().zip(&outlines).enumerate() {
            names.push(describe(solid, i));
            let user_data = (names.len() - 1) as u128;
            if solid.kind == SolidKind::Circle {
                for disc in discs(&solid.parts) {
                    physics.insert_collider(disc.user_data(user_data), Some(ground));
                }
            } else if !outline.is_empty() {
                physics.insert_collider(
                    segments_collider(outline).user_data(user_data),
                    Some(ground),
                );
            }
        }
        let mut movers = Vec::new();
        for (i, movable) in world.movables.iter().enumerate() {
            names.push(if movable.name.is_empty() {
                format!("movable #{i}")
            } else {
                movable.name.clone()
            });
            let body = physics.insert_body(
                RigidBodyBuilder::kinematic_position_based().pose(pose(&movable.pose_at(0.0))),
            );
            let user_data = (names.len() - 1) as u128;
            let rest = &movable.rest;
            if rest.kind == SolidKind::Circle {
                for disc in discs(&rest.parts) {
                    physics.insert_collider(disc.user_data(user_data), Some(body));
                }
            } else {
                let c = segments_collider(&rest.boundary).user_data(user_data);
                physics.insert_collider(c, Some(body));
            }
            movers.push(body);
        }
        names.push("robot".to_owned());
        let robot_shape = Cuboid::new(Vector::new(
            robot.body_length_m as f32 / 2.0,
            robot.body_width_m as f32 / 2.0,
        ));
        let robot_body =
            physics.insert_body(RigidBodyBuilder::kinematic_position_based().pose(pose(start)));
        physics.insert_collider(
            ColliderBuilder::new(SharedShape::new(robot_shape))
                .user_data((names.len() - 1) as u128),
            Some(robot_body),
        );
        // One collision pass so the broad phase, which answers every query, holds every collider.
        physics.detect_collisions(&(), &());
        PhysicsScene {
            world: physics,
            robot_body,
            robot_shape,
            movers,
            names,
        }
    }

    /// Distances along rays from `origin` at `angles_rad` (world frame), ignoring the robot's
    /// own body; `max_range_m` where nothing is hit within it.
    pub fn cast_rays(
        &self,
        origin: [f64; 2],
        angles_rad: impl Iterator<Item = f64>,
        max_range_m: f64,
        out: &mut Vec<f64>,
    ) {
        let query = self
            .world
            .query_pipeline_with_filter(QueryFilter::default().exclude_rigid_body(self.robot_body));
        let o = vec2(origin);
        for angle in angles_rad {
            let (s, c) = angle.sin_cos();
            let ray = Ray::new(o, Vector::new(c as f32, s as f32));
            let range = match query.cast_ray(&ray, max_range_m as f32, true) {
                Some((_, toi)) => (toi as f64).min(max_range_m),
                None => max_range_m,
            };
            out.push(range);
        }
    }

    /// Whether the robot, moving from `from` to `to` within one step (straight, turning
    /// uniformly), would touch a collider: the name of the first one hit.
    pub fn sweep_robot(&self, from: &Pose2, to: &Pose2) -> Option<&str> {
        let query = self
            .world
            .query_pipeline_with_filter(QueryFilter::default().exclude_rigid_body(self.robot_body));
        // Most steps are far from everything: a disc that holds the body over the whole step
        // touching nothing proves the step free, and is much cheaper than the exact cast.
        let reach = self.robot_shape.half_extents.length()
            + (to.x - from.x).hypot(to.y - from.y) as f32
            + SWEEP_MARGIN_M;
        let midway = Pose2::new((from.x + to.x) / 2.0, (from.y + to.y) / 2.0, 0.0);
        query
            .intersect_shape(pose(&midway), &Ball::new(reach))
            .next()?;
        let dtheta = crate::geom::wrap_angle(to.theta - from.theta);
        let motion = NonlinearRigidMotion::new(
            pose(from),
            Vector::ZERO,
            Vector::new((to.x - from.x) as f32, (to.y - from.y) as f32),
            dtheta as f32,
        );
        let (handle, _) =
            query.cast_shape_nonlinear(&motion, &self.robot_shape, 0.0, 1.0, false)?;
        self.name_of(handle)
    }

    /// The name of a collider the robot overlaps at `at`, if any.
    pub fn robot_overlap(&self, at: &Pose2) -> Option<&str> {
        let query = self
            .world
            .query_pipeline_with_filter(QueryFilter::default().exclude_rigid_body(self.robot_body));
        let (handle, _) = query.intersect_shape(pose(at), &self.robot_shape).next()?;
        self.name_of(handle)
    }

    fn name_of(&self, handle: ColliderHandle) -> Option<&str> {
        let index = self.world.colliders.get(handle)?.user_data as usize;
        self.names.get(index).map(String::as_str)
    }

    /// Moves the robot and the movables (to their poses at the step's end) and runs one
    /// physics step, which also refreshes the broad phase the queries use.
    pub fn step(&mut self, robot_at: &Pose2, movable_poses: impl Iterator<Item = Pose2>) {
        if let Some(body) = self.world.bodies.get_mut(self.robot_body) {
            body.set_next_kinematic_position(pose(robot_at));
        }
        for (handle, p) in self.movers.iter().zip(movable_poses) {
            if let Some(body) = self.world.bodies.get_mut(*handle) {
                body.set_next_kinematic_position(pose(&p));
            }
        }
        self.world.step();
    }

    /// Whether the world has movables (else steps only move the robot).
    pub fn has_movers(&self) -> bool {
        !self.movers.is_empty()
    }
}
