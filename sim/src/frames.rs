//! The window frames: rectangular rings of four bars lying flat on the table, long along x, one
//! rigid body each, placed at their layout positions; and where each can be grasped.

use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use robot::physics::pose_from_rapier;
use scenarios::{FrameKind, Layout};

use crate::settings::{FrameSettings, SceneSettings};

/// Height of the tool centre above a bar's bottom when grasping it, m: the RG2's 4 cm pads then
/// clear the table by 12 mm and hold the 3 cm bar over most of their height.
const GRASP_ABOVE_BOTTOM_M: f64 = 0.032;

/// One frame in the world.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Small or large.
    pub kind: FrameKind,
    /// The layout position it started at, cm.
    pub p_cm: f64,
    /// Its body.
    pub body: RigidBodyHandle,
    /// Its four bar colliders.
    pub colliders: Vec<ColliderHandle>,
    /// Its dimensions.
    pub spec: FrameSettings,
}

/// Creates the layout's frames on the table, in layout order.
pub fn insert_frames(
    world: &mut PhysicsWorld,
    layout: &Layout,
    settings: &SceneSettings,
) -> Vec<Frame> {
    layout
        .objects
        .iter()
        .map(|object| {
            let spec = settings.frame(object.kind).clone();
            let centre = Vector::new(
                (settings.section.near_edge_x + 0.5 * spec.length) as f32,
                settings.section.y(object.p) as f32,
                (settings.table.top_z + 0.5 * spec.height) as f32,
            );
            let body = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(centre)
                    // A gripped frame must not fall asleep in the hand; frames at rest may.
                    .can_sleep(true),
            );
            let (l, w, b, h) = (spec.length, spec.width, spec.bar, spec.height);
            let bars = [
                // Near (robot side) and far (human side) bars, across the task axis.
                ([-0.5 * (l - b), 0.0], [0.5 * b, 0.5 * w]),
                ([0.5 * (l - b), 0.0], [0.5 * b, 0.5 * w]),
                // The two long sides between them.
                ([0.0, -0.5 * (w - b)], [0.5 * (l - 2.0 * b), 0.5 * b]),
                ([0.0, 0.5 * (w - b)], [0.5 * (l - 2.0 * b), 0.5 * b]),
            ];
            let volume: f64 = bars
                .iter()
                .map(|(_, half)| 8.0 * half[0] * half[1] * 0.5 * h)
                .sum();
            let density = spec.mass / volume;
            let colliders = bars
                .iter()
                .map(|(at, half)| {
                    let collider =
                        ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, (0.5 * h) as f32)
                            .translation(Vector::new(at[0] as f32, at[1] as f32, 0.0))
                            .density(density as f32)
                            .friction(spec.friction as f32);
                    world.insert_collider(collider, Some(body))
                })
                .collect();
            Frame {
                kind: object.kind,
                p_cm: object.p,
                body,
                colliders,
                spec,
            }
        })
        .collect()
}

impl Frame {
    /// The frame's pose in the world (f64).
    pub fn pose(&self, world: &PhysicsWorld) -> robot::Pose {
        pose_from_rapier(world.bodies[self.body].position())
    }

    /// The height of the frame's highest point, world frame, m.
    pub fn top(&self, world: &PhysicsWorld) -> f64 {
        self.colliders
            .iter()
            .filter_map(|&c| world.colliders.get(c))
            .map(|c| c.compute_aabb().maxs.z as f64)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Centre of the near bar's top middle, world frame.
    pub fn centre(&self, world: &PhysicsWorld) -> Point3<f64> {
        self.pose(world) * Point3::origin()
    }

    /// Tool-centre pose for grasping the near bar from above: tool z down, the fingers closing
    /// across the bar (along the frame's x), the pads' lower edges 12 mm above the bar's bottom.
    pub fn grasp_pose(&self, world: &PhysicsWorld) -> robot::Pose {
        let s = &self.spec;
        let bar = Point3::new(-0.5 * (s.length - s.bar), 0.0, 0.0);
        let pose = self.pose(world);
        // Only the frame's heading matters for the grasp; a tilted frame must not tip the tool.
        let x_axis = pose.rotation * Vector3::x();
        let heading = x_axis.y.atan2(x_axis.x);
        // Tool y (the finger axis) along the frame's x; tool z pointing down.
        let tool = UnitQuaternion::from_axis_angle(
            &Vector3::z_axis(),
            heading + std::f64::consts::FRAC_PI_2,
        ) * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
        // The height is measured up from the bar's centre in the world, so that a frame lying
        // upside down is grasped at its top too, not 3 cm into the table.
        let mut at = pose * bar;
        at.z += -0.5 * s.height + GRASP_ABOVE_BOTTOM_M;
        robot::Pose::from_parts(Translation3::from(at.coords), tool)
    }

    /// Where the hand's centre holds the far bar: above it, the capsule along x.
    pub fn hand_point(&self, world: &PhysicsWorld, hand_radius: f64, gap: f64) -> Point3<f64> {
        let s = &self.spec;
        let local = Point3::new(
            0.5 * (s.length - s.bar),
            0.0,
            0.5 * s.height + hand_radius + gap,
        );
        let pose = self.pose(world);
        let mut p = pose * local;
        // Hold from above whatever the frame's tilt.
        p.z = (pose * Point3::new(local.x, 0.0, 0.5 * s.height)).z + hand_radius + gap;
        p
    }
}
