//! The kinematic fidelity of a linkage gripper: the arm's links kinematic, as for a finger
//! pair, and the gripper (the palm and every link below it) a multibody of its own, its dynamic
//! root welded to the arm's last link by a fixed impulse joint. rapier couples DoFs of
//! multibodies only, so the followers keep their mimics exactly, as in the multibody; and the
//! gripper's bodies carry the arm's velocity, which a multibody rooted at a kinematic body
//! would not (its root velocity is taken as zero).

use std::path::Path;
use std::sync::Arc;

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfMultibodyOptions, UrdfRobot};

use super::gripper::Mechanism;
use super::kinematic::{
    kinematic_colliders, scale_urdf_mass, KinematicArm, KINEMATIC_FINGER_MASS_FACTOR,
};
use super::multibody::{couple_fingers, set_motors};
use super::{
    add_mesh_colliders, loader_options, take_joints, Articulation, JointHandle, MotorGains,
    SimJoint,
};
use crate::error::RobotError;
use crate::linkage::Linkage;
use crate::loader::Description;

/// Inserts `robot` with a linkage gripper in the kinematic fidelity (see the module).
pub(super) fn insert_linkage(
    robot: &Description,
    linkage: Arc<Linkage>,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<Articulation, RobotError> {
    let model = &robot.model;
    let profile = &robot.profile;
    let blueprint = kinematic_colliders();
    let options = loader_options(base, blueprint.clone());
    let urdf = robot.urdf_without_meshes()?;
    let mut urdf_robot = UrdfRobot::from_robot(&urdf, options, Path::new("."));
    add_mesh_colliders(robot, &mut urdf_robot, &blueprint);
    let mechanism = Mechanism::Linkage(linkage.clone());
    let gripper_joints = mechanism.joints();
    let link_names: Vec<String> = urdf_robot
        .links
        .iter()
        .map(|l| urdf.links[l.urdf_link_index].name.clone())
        .collect();
    let unknown_link = |name: &str| RobotError::UnknownLink {
        file: model.source().to_string(),
        link: name.to_string(),
    };
    let palm_id = link_names
        .iter()
        .position(|n| *n == profile.gripper.body_link)
        .ok_or_else(|| unknown_link(&profile.gripper.body_link))?;
    // The gripper: the palm and every link below it; the rest of the arm follows the commands.
    let mut gripper_ids = vec![palm_id];
    for _ in 0..urdf_robot.joints.len() {
        let before = gripper_ids.len();
        for joint in &urdf_robot.joints {
            if gripper_ids.contains(&joint.link1) && !gripper_ids.contains(&joint.link2) {
                gripper_ids.push(joint.link2);
            }
        }
        if gripper_ids.len() == before {
            break;
        }
    }
    for (id, link) in urdf_robot.links.iter_mut().enumerate() {
        if !gripper_ids.contains(&id) && !link.body.is_fixed() {
            link.body
                .set_body_type(RigidBodyType::KinematicPositionBased, false);
        }
    }
    let mount = urdf_robot
        .joints
        .iter()
        .find(|j| j.link2 == palm_id)
        .cloned()
        .ok_or_else(|| RobotError::Invalid {
            file: model.source().to_string(),
            element: format!("link `{}`", profile.gripper.body_link),
            problem: "the gripper's body hangs on no joint of the arm".into(),
        })?;
    urdf_robot
        .joints
        .retain(|j| gripper_ids.contains(&j.link1) && gripper_ids.contains(&j.link2));
    let joint_sources: Vec<usize> = urdf_robot
        .joints
        .iter()
        .map(|j| j.source_urdf_joint_index())
        .collect();
    let handles = urdf_robot.insert_using_multibody_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    let links: Vec<(String, RigidBodyHandle)> = link_names
        .iter()
        .cloned()
        .zip(handles.links.iter().map(|h| h.body))
        .collect();
    let palm = handles.links[palm_id].body;
    // As for a finger pair: heavier moving links keep rapier's contacts stiff on the bar, and
    // the RG2's gram-light knuckles steady.
    for &id in gripper_ids.iter().filter(|&&id| id != palm_id) {
        scale_urdf_mass(world, handles.links[id].body, KINEMATIC_FINGER_MASS_FACTOR);
    }
    world
        .impulse_joints
        .insert(handles.links[mount.link1].body, palm, mount.joint, true);
    let mut inserted = set_motors(
        robot,
        world,
        &mechanism,
        &joint_sources,
        &handles.joints,
        gains,
    )?;
    for (i, name) in profile.arm.joints.iter().enumerate() {
        let joint = model.require_joint(name)?;
        inserted.push(SimJoint {
            name: name.clone(),
            handle: JointHandle::Kinematic(i),
            axis: JointAxis::AngX,
            effort: joint.limits.map_or(f32::MAX, |l| l.effort as f32),
        });
    }
    let body = |name: &str| -> Result<RigidBodyHandle, RobotError> {
        links
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, h)| *h)
            .ok_or_else(|| unknown_link(name))
    };
    let finger_links = &profile.gripper.finger_links;
    let finger_bodies = [body(&finger_links[0])?, body(&finger_links[1])?];
    let mut chains = Vec::new();
    for (name, handle) in &links {
        if world.bodies[*handle].is_kinematic() {
            chains.push((*handle, model.chain(&profile.arm.base_link, name)?));
        }
    }
    let dof = profile.arm.joints.len();
    let sim = Articulation {
        arm: take_joints(model, &profile.arm.joints, &inserted)?,
        fingers: take_joints(model, &gripper_joints, &inserted)?,
        links,
        mechanism,
        kinematic: Some(KinematicArm {
            base: super::pose_from_rapier(&base),
            links: chains,
            palm,
            finger_bodies,
            palm_chain: Some(model.chain(&profile.arm.base_link, &profile.gripper.body_link)?),
            q: vec![0.0; dof],
            v: vec![0.0; dof],
        }),
    };
    // A dynamic root's multibody reports shifted DoF ids until its first forward kinematics.
    if let Some((multibody, _)) = sim.fingers[0]
        .multibody()
        .and_then(|h| world.multibody_joints.get_mut(h))
    {
        multibody.forward_kinematics(&world.bodies, true);
    }
    couple_fingers(world, &sim);
    Ok(sim)
}
