//! The multibody fidelity: the URDF as one rapier multibody.

use std::path::Path;

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfJointHandle, UrdfMultibodyOptions, UrdfRobot};

use super::gripper::Mechanism;
use super::{
    add_mesh_colliders, link_colliders, loader_options, take_joints, Articulation, JointHandle,
    MotorGains, SimJoint, PRISMATIC_COORDINATE, REVOLUTE_COORDINATE,
};
use crate::error::RobotError;
use crate::loader::Description;
use crate::model::JointKind;

/// The multibody fidelity.
pub(super) fn insert(
    robot: &Description,
    mechanism: Mechanism,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<Articulation, RobotError> {
    let model = &robot.model;
    let blueprint = link_colliders();
    let options = loader_options(base, blueprint.clone());
    // Meshes are the robot's own convex colliders, added below; no mesh directory is read.
    let urdf = robot.urdf_without_meshes()?;
    let mut urdf_robot = UrdfRobot::from_robot(&urdf, options, Path::new("."));
    add_mesh_colliders(robot, &mut urdf_robot, &blueprint);
    let gripper_joints = mechanism.joints();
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
    let links = link_sources
        .iter()
        .zip(&handles.links)
        .map(|(&i, h)| (urdf.links[i].name.clone(), h.body))
        .collect();
    let inserted = set_motors(
        robot,
        world,
        &mechanism,
        &joint_sources,
        &handles.joints,
        gains,
    )?;
    let robot = Articulation {
        arm: take_joints(model, &robot.profile.arm.joints, &inserted)?,
        fingers: take_joints(model, &gripper_joints, &inserted)?,
        links,
        mechanism,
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

/// The finger motors' stiffness and damping: the gains' for a finger pair; for a linkage the
/// driver's, k (d opening / d driver)^2 / 2 through the lever at mid-range, since the finger
/// gains act on each pad's travel, half the opening.
pub(super) fn gripper_gains(mechanism: &Mechanism, gains: MotorGains) -> (f32, f32) {
    match mechanism {
        Mechanism::Pair(_) => (gains.finger_stiffness, gains.finger_damping),
        Mechanism::Linkage(linkage) => {
            let (lo, hi) = linkage.range();
            let lever = linkage.opening_rate(0.5 * (lo + hi)) as f32;
            let scale = 0.5 * lever * lever;
            (gains.finger_stiffness * scale, gains.finger_damping * scale)
        }
    }
}

/// Puts a force-based position motor, capped at the URDF effort, on every moving multibody
/// joint of `handles` (from the URDF joints `sources`) but a linkage's followers, and returns
/// them: arm joints with the arm gains, gripper joints with [`gripper_gains`].
pub(super) fn set_motors(
    robot: &Description,
    world: &mut PhysicsWorld,
    mechanism: &Mechanism,
    sources: &[usize],
    handles: &[UrdfJointHandle<Option<MultibodyJointHandle>>],
    gains: MotorGains,
) -> Result<Vec<SimJoint>, RobotError> {
    let model = &robot.model;
    let urdf = model.urdf();
    let gripper_joints = mechanism.joints();
    let (finger_stiffness, finger_damping) = gripper_gains(mechanism, gains);
    let mut inserted: Vec<SimJoint> = Vec::new();
    for (&source, handle) in sources.iter().zip(handles) {
        let joint = model.require_joint(&urdf.joints[source].name)?;
        let axis = match joint.kind {
            JointKind::Revolute => JointAxis::AngX,
            JointKind::Prismatic => JointAxis::LinX,
            JointKind::Fixed => continue,
        };
        let (stiffness, damping) = if gripper_joints.contains(&joint.name) {
            (finger_stiffness, finger_damping)
        } else {
            (gains.arm_stiffness, gains.arm_damping)
        };
        let Some(handle) = handle.joint else {
            // rapier refuses a joint only if it would close a loop, which a validated tree cannot.
            continue;
        };
        let effort = joint.limits.map_or(f32::MAX, |l| l.effort as f32);
        // A linkage's followers have no motor: their couplings move them.
        let follower = matches!(mechanism, Mechanism::Linkage(l)
            if l.followers.iter().any(|f| f.name == joint.name));
        if let Some((multibody, link)) = world.multibody_joints.get_mut(handle) {
            if let Some(link) = multibody.link_mut(link).filter(|_| !follower) {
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
    Ok(inserted)
}

/// Makes every follower follow the driver (rapier3d-urdf ignores `<mimic>`): the finger pair's
/// second finger one for one (without it one finger pushes a gripped object against the
/// other), a linkage's followers as their mimics say.
pub(super) fn couple_fingers(world: &mut PhysicsWorld, robot: &Articulation) {
    let couplings: Vec<(usize, f64, f64)> = match &robot.mechanism {
        Mechanism::Pair(_) => vec![(1, 1.0, 0.0)],
        Mechanism::Linkage(linkage) => linkage
            .followers
            .iter()
            .filter_map(|f| {
                let i = robot.fingers.iter().position(|j| j.name == f.name)?;
                Some((i, f.multiplier, f.offset))
            })
            .collect(),
    };
    let ids: Vec<Option<usize>> = robot
        .fingers
        .iter()
        .map(|f| {
            f.multibody()
                .and_then(|h| world.multibody_joints.get(h))
                .map(|(_, link)| link)
        })
        .collect();
    let coordinate = |joint: &SimJoint| match joint.axis {
        JointAxis::AngX => REVOLUTE_COORDINATE,
        _ => PRISMATIC_COORDINATE,
    };
    let Some(first) = robot.fingers[0].multibody() else {
        return;
    };
    let Some((multibody, _)) = world.multibody_joints.get_mut(first) else {
        return;
    };
    let Some(driver) = ids[0] else {
        return;
    };
    for (i, coeff, offset) in couplings {
        let Some(follower) = ids.get(i).copied().flatten() else {
            continue;
        };
        multibody.add_dof_coupling(MultibodyDofCoupling {
            link1: driver,
            dof1: 0,
            axis1: coordinate(&robot.fingers[0]),
            link2: follower,
            dof2: 0,
            axis2: coordinate(&robot.fingers[i]),
            coeff: coeff as f32,
            offset: offset as f32,
        });
    }
}
