//! The multibody fidelity: the URDF as one rapier multibody.

use std::path::Path;

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfMultibodyOptions, UrdfRobot};

use super::fingers::FingerPair;
use super::{
    link_colliders, loader_options, take_joints, JointHandle, MotorGains, SimJoint, SimRobot,
};
use crate::error::RobotError;
use crate::loader::LoadedRobot;
use crate::model::JointKind;

/// The multibody fidelity.
pub(super) fn insert(
    robot: &LoadedRobot,
    fingers: &FingerPair,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<SimRobot, RobotError> {
    let model = &robot.model;
    let options = loader_options(base, link_colliders());
    // Mesh filenames are resolved to absolute paths by the loader, so no mesh directory is read.
    let urdf_robot = UrdfRobot::from_robot(model.urdf(), options, Path::new("."));
    let joint_sources: Vec<usize> = urdf_robot
        .joints
        .iter()
        .map(|j| j.source_urdf_joint_index())
        .collect();
    let link_sources: Vec<usize> = urdf_robot.links.iter().map(|l| l.urdf_link_index).collect();
    let handles = urdf_robot.insert_using_multibody_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    let urdf = model.urdf();
    let links = link_sources
        .iter()
        .zip(&handles.links)
        .map(|(&i, h)| (urdf.links[i].name.clone(), h.body))
        .collect();
    let mut inserted: Vec<SimJoint> = Vec::new();
    for (&source, handle) in joint_sources.iter().zip(&handles.joints) {
        let joint = model.require_joint(&urdf.joints[source].name)?;
        let axis = match joint.kind {
            JointKind::Revolute => JointAxis::AngX,
            JointKind::Prismatic => JointAxis::LinX,
            JointKind::Fixed => continue,
        };
        let (stiffness, damping) = if fingers.joints.contains(&joint.name) {
            (gains.finger_stiffness, gains.finger_damping)
        } else {
            (gains.arm_stiffness, gains.arm_damping)
        };
        let Some(handle) = handle.joint else {
            // rapier refuses a joint only if it would close a loop, which a validated tree cannot.
            continue;
        };
        let effort = joint.limits.map_or(f32::MAX, |l| l.effort as f32);
        if let Some((multibody, link)) = world.multibody_joints.get_mut(handle) {
            if let Some(link) = multibody.link_mut(link) {
                let data = &mut link.joint.data;
                data.set_motor_model(axis, MotorModel::ForceBased);
                data.set_motor_position(axis, 0.0, stiffness, damping);
                data.set_motor_max_force(axis, effort);
            }
        }
        inserted.push(SimJoint {
            name: joint.name.clone(),
            handle: JointHandle::Multibody(handle),
            axis,
            effort,
        });
    }
    let robot = SimRobot {
        arm: take_joints(model, &robot.profile.arm.joints, &inserted)?,
        fingers: take_joints(model, &fingers.joints, &inserted)?,
        links,
        travel: fingers.travel,
        kinematic: None,
    };
    // Until the first forward kinematics a fixed-root multibody still reports a free root and
    // shifted DoF ids (docs/method.md, Robot 3.7, pitfall P2), so settle it before coupling DoFs.
    if let Some((multibody, _)) = robot
        .arm
        .first()
        .and_then(|j| j.multibody())
        .and_then(|h| world.multibody_joints.get_mut(h))
    {
        multibody.forward_kinematics(&world.bodies, true);
    }
    couple_fingers(world, &robot);
    Ok(robot)
}

/// Makes the second finger follow the first (rapier3d-urdf ignores `<mimic>`); without it one
/// finger pushes a gripped object against the other.
fn couple_fingers(world: &mut PhysicsWorld, robot: &SimRobot) {
    let ids: Vec<Option<usize>> = robot
        .fingers
        .iter()
        .map(|f| {
            f.multibody()
                .and_then(|h| world.multibody_joints.get(h))
                .map(|(_, link)| link)
        })
        .collect();
    let Some(first) = robot.fingers[0].multibody() else {
        return;
    };
    if let ([Some(left), Some(right)], Some((multibody, _))) =
        (ids.as_slice(), world.multibody_joints.get_mut(first))
    {
        multibody.add_dof_coupling(MultibodyDofCoupling {
            link1: *left,
            dof1: 0,
            axis1: 0,
            link2: *right,
            dof2: 0,
            axis2: 0,
            coeff: 1.0,
            offset: 0.0,
        });
    }
}
