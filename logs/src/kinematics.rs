//! The robot as URDF frames: world -> base link, then each joint's parent -> child link with the
//! simulated joint position applied (frame ids are the URDF's link names); and the joint states.

use nalgebra::{Translation3, UnitQuaternion};
use rapier3d::prelude::PhysicsWorld;
use robot::{JointKind, Pose, UrdfModel};

use foxglove::messages::{FrameTransform, JointState, Quaternion, Timestamp, Vector3};

/// The name of the fixed frame everything is placed in.
pub const WORLD_FRAME: &str = "world";

/// One simulated joint with the value it has now.
#[derive(Debug, Clone, PartialEq)]
pub struct JointValue {
    /// URDF joint name.
    pub name: String,
    /// Position, rad or m.
    pub position: f64,
    /// Velocity, rad/s or m/s.
    pub velocity: f64,
}

/// The robot's joints as simulated now, arm then fingers, by URDF name.
pub fn joint_values(robot: &robot::Robot, world: &PhysicsWorld) -> Vec<JointValue> {
    let sim = robot.sim();
    let arm = sim.arm_positions(world);
    let fingers = sim.gripper_joint_positions(world);
    let positions = arm.iter().chain(fingers.iter());
    sim.arm
        .iter()
        .chain(sim.fingers.iter())
        .zip(positions)
        .map(|(joint, &position)| JointValue {
            name: joint.name.clone(),
            position,
            velocity: sim.joint_speed(world, joint),
        })
        .collect()
}

/// The transform of one joint's child link in its parent link at joint position `q`.
pub fn joint_transform(joint: &robot::Joint, q: f64) -> Pose {
    let motion = match joint.kind {
        JointKind::Revolute => Pose::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&joint.axis, q),
        ),
        JointKind::Prismatic => Pose::from_parts(
            Translation3::from(joint.axis.into_inner() * q),
            UnitQuaternion::identity(),
        ),
        JointKind::Fixed => Pose::identity(),
    };
    joint.origin * motion
}

/// A pose as a foxglove frame transform.
pub fn frame_transform(parent: &str, child: &str, pose: &Pose, stamp: Timestamp) -> FrameTransform {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    FrameTransform {
        timestamp: Some(stamp),
        parent_frame_id: parent.to_string(),
        child_frame_id: child.to_string(),
        translation: Some(Vector3 {
            x: t.x,
            y: t.y,
            z: t.z,
        }),
        rotation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    }
}

/// Every frame of the robot: world -> base link, then one per URDF joint (joints that are not
/// simulated, such as fixed ones, at position 0).
pub fn robot_transforms(
    model: &UrdfModel,
    base: &Pose,
    joints: &[JointValue],
    stamp: Timestamp,
) -> Vec<FrameTransform> {
    let mut out = Vec::with_capacity(model.joints().len() + 1);
    out.push(frame_transform(
        WORLD_FRAME,
        &model.root_link().name,
        base,
        stamp,
    ));
    for joint in model.joints() {
        let q = joints
            .iter()
            .find(|j| j.name == joint.name)
            .map_or(0.0, |j| j.position);
        let pose = joint_transform(joint, q);
        out.push(frame_transform(&joint.parent, &joint.child, &pose, stamp));
    }
    out
}

/// The joint states message entries.
pub fn joint_states(joints: &[JointValue]) -> Vec<JointState> {
    joints
        .iter()
        .map(|j| JointState {
            name: j.name.clone(),
            position: Some(j.position),
            velocity: Some(j.velocity),
            acceleration: None,
            effort: None,
        })
        .collect()
}
