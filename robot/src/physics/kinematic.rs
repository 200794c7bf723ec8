//! The kinematic fidelity: kinematic arm links placed by forward kinematics, dynamic fingers.

use std::path::Path;

use rapier3d::prelude::*;
use rapier3d_urdf::UrdfRobot;

use super::gripper::{FingerPair, Mechanism};
use super::{
    add_mesh_colliders, link_colliders, loader_options, pose_from_rapier, pose_to_rapier,
    take_joints, Articulation, JointHandle, MotorGains, SimJoint,
};
use crate::chain::Chain;
use crate::error::RobotError;
use crate::loader::Description;

/// The collision group of the robot's colliders in the kinematic fidelity: they meet everything
/// but each other (the multibody disables its self-contacts; separate bodies need a group).
const KINEMATIC_ROBOT_GROUP: Group = Group::GROUP_32;

/// How much heavier the fingers are in the kinematic fidelity than in the URDF. rapier's soft
/// contacts are as stiff as the effective mass of the pair is large: a pad of the multibody
/// presses with the arm's inertia behind it (its pads do not sink into a bar), a free 0.25 kg pad
/// on a kinematic palm sank 2 mm into the large frame's bar at 40 N and chattered there, so the
/// grasp never settled. The fingers' mass loads nothing else: the palm they hang on is kinematic.
pub const KINEMATIC_FINGER_MASS_FACTOR: f32 = 8.0;

/// Stiffness of the joint that keeps the kinematic fidelity's fingers centred on the palm,
/// N/m, and its damping, N s/m: the gripper's linkage, stiff and not force-limited (the grip force
/// is the other joint's).
const KINEMATIC_CENTRING_STIFFNESS: f32 = 1e5;

/// See [`KINEMATIC_CENTRING_STIFFNESS`].
const KINEMATIC_CENTRING_DAMPING: f32 = 1e3;

/// Multiplies the mass the URDF gives `handle`'s body by `factor` (its colliders have no
/// density: the URDF's inertial is the body's additional mass; the total is only computed at
/// the next step).
pub(super) fn scale_urdf_mass(world: &mut PhysicsWorld, handle: RigidBodyHandle, factor: f32) {
    let Some(body) = world.bodies.get_mut(handle) else {
        return;
    };
    let urdf_props = body
        .mass_properties()
        .additional_local_mprops
        .as_deref()
        .and_then(|p| match p {
            RigidBodyAdditionalMassProps::MassProps(props) => Some(*props),
            _ => None,
        });
    if let Some(mut props) = urdf_props {
        props.set_mass(props.mass() * factor, true);
        body.set_additional_mass_properties(props, true);
    }
}

/// The kinematic fidelity's robot colliders: they meet everything but each other, and also
/// report contacts with other kinematic bodies (the hand).
pub(super) fn kinematic_colliders() -> ColliderBuilder {
    link_colliders()
        .collision_groups(InteractionGroups::new(
            KINEMATIC_ROBOT_GROUP,
            Group::ALL.difference(KINEMATIC_ROBOT_GROUP),
            InteractionTestMode::And,
        ))
        .active_collision_types(
            ActiveCollisionTypes::default() | ActiveCollisionTypes::KINEMATIC_KINEMATIC,
        )
}

/// The kinematic fidelity: where the links go for given joint positions, and the commanded motion.
#[derive(Debug, Clone)]
pub(super) struct KinematicArm {
    /// The base link's pose in the world.
    pub(super) base: crate::Pose,
    /// Each kinematic body with the chain from the base link to its link.
    pub(super) links: Vec<(RigidBodyHandle, Chain)>,
    /// The palm (the body the fingers are jointed to).
    pub(super) palm: RigidBodyHandle,
    /// The finger bodies, driver's then follower's (the children of the finger joints); a
    /// linkage's pads.
    pub(super) finger_bodies: [RigidBodyHandle; 2],
    /// A linkage's palm, a dynamic multibody root: its chain from the base link, to place it
    /// at a posture. `None` for a finger pair, whose palm is kinematic.
    pub(super) palm_chain: Option<Chain>,
    /// The commanded joint positions (the arm's, in order): where the links are after the next step.
    pub(super) q: Vec<f64>,
    /// The commanded joint velocities, rad/s.
    pub(super) v: Vec<f64>,
}

impl KinematicArm {
    /// The pose of each kinematic body at `q` (world frame, rapier's types).
    pub(super) fn poses(&self, q: &[f64]) -> Vec<(RigidBodyHandle, Pose)> {
        self.links
            .iter()
            .map(|(handle, chain)| {
                // Every chain is the arm's first `dof` joints; the positions are finite.
                let local = chain
                    .forward(&q[..chain.dof()])
                    .unwrap_or_else(|_| crate::Pose::identity());
                (*handle, pose_to_rapier(&(self.base * local)))
            })
            .collect()
    }
}

/// The kinematic fidelity: the URDF's bodies and colliders as the multibody has them, the arm's
/// links and the palm made kinematic (the base link stays fixed), every joint dropped but the
/// fingers', which become prismatic impulse joints with force-based motors capped at the finger
/// effort (then at the grip force). The robot's colliders meet everything but each other, and
/// also report contacts with other kinematic bodies (the hand), which the multibody's dynamic
/// links did by themselves; two kinematic bodies exert no force on each other.
pub(super) fn insert(
    robot: &Description,
    fingers: &FingerPair,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<Articulation, RobotError> {
    let model = &robot.model;
    let finger_links = &fingers.links;
    let finger_names = &fingers.joints;
    let arm_joints = &robot.profile.arm.joints;
    let blueprint = kinematic_colliders();
    let options = loader_options(base, blueprint.clone());
    let urdf = robot.urdf_without_meshes()?;
    let mut urdf_robot = UrdfRobot::from_robot(&urdf, options, Path::new("."));
    add_mesh_colliders(robot, &mut urdf_robot, &blueprint);
    let unknown_link = |name: &str| RobotError::UnknownLink {
        file: model.source().to_string(),
        link: name.to_string(),
    };
    let link_names: Vec<String> = urdf_robot
        .links
        .iter()
        .map(|l| urdf.links[l.urdf_link_index].name.clone())
        .collect();
    let finger_ids = finger_links
        .clone()
        .map(|name| link_names.iter().position(|n| *n == name));
    let [Some(left), Some(right)] = finger_ids else {
        let missing = finger_links
            .iter()
            .zip(finger_ids)
            .find(|(_, id)| id.is_none())
            .map_or(&finger_links[0], |(name, _)| name);
        return Err(unknown_link(missing));
    };
    // Every link that moves with the arm (not the fixed base, not a finger) follows the commands.
    for (id, link) in urdf_robot.links.iter_mut().enumerate() {
        if id != left && id != right && !link.body.is_fixed() {
            link.body
                .set_body_type(RigidBodyType::KinematicPositionBased, false);
        }
    }
    // The fingers' joints only, with their motors; the arm's joints are the kinematics below.
    let finger_effort = |name: &str| -> Result<f32, RobotError> {
        let joint = model.require_joint(name)?;
        Ok(joint.limits.map_or(f32::MAX, |l| l.effort as f32))
    };
    let mut finger_joints: Vec<(String, f32)> = Vec::new();
    urdf_robot
        .joints
        .retain(|j| finger_names.contains(&urdf.joints[j.source_urdf_joint_index()].name));
    // The RG2's fingers are one mechanism (the right mimics the left). rapier couples DoFs of
    // multibodies only, so the coupling is built from two joints: the left finger slides on the
    // palm (its joint keeps the pair centred), and the right finger slides on the left one, its
    // coordinate the opening, with the grip motor. Two fingers each on the palm, each with its
    // own capped motor, left the pair free to slide together: a joint carry pulled the bar with
    // both pads to one side of the gripper until it hooked a pad.
    let order: Vec<Option<usize>> = finger_names
        .iter()
        .map(|name| {
            urdf_robot
                .joints
                .iter()
                .position(|j| urdf.joints[j.source_urdf_joint_index()].name == *name)
        })
        .collect();
    let [Some(centre_id), Some(grip_id)] = order[..] else {
        return Err(RobotError::UnknownJoint {
            file: model.source().to_string(),
            joint: finger_names.join(", "),
        });
    };
    let centre_frames = (
        urdf_robot.joints[centre_id].joint.local_frame1,
        urdf_robot.joints[centre_id].joint.local_frame2,
    );
    let left_body = urdf_robot.joints[centre_id].link2;
    for (id, joint) in urdf_robot.joints.iter_mut().enumerate() {
        let name = urdf.joints[joint.source_urdf_joint_index()].name.clone();
        let effort = finger_effort(&name)?;
        let data = &mut joint.joint;
        data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
        if id == grip_id {
            // Its palm frame seen from the left finger at its closed position.
            let (left1, left2) = centre_frames;
            data.local_frame1 = left2 * left1.inverse() * data.local_frame1;
            data.set_limits(JointAxis::LinX, [0.0, 2.0 * fingers.travel as f32]);
            data.set_motor_position(
                JointAxis::LinX,
                0.0,
                gains.finger_stiffness,
                gains.finger_damping,
            );
            data.set_motor_max_force(JointAxis::LinX, effort);
            joint.link1 = left_body;
        } else {
            data.set_motor_position(
                JointAxis::LinX,
                0.0,
                KINEMATIC_CENTRING_STIFFNESS,
                KINEMATIC_CENTRING_DAMPING,
            );
        }
        finger_joints.push((name, effort));
    }
    let handles = urdf_robot.insert_using_impulse_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.impulse_joints,
    );
    let links: Vec<(String, RigidBodyHandle)> = link_names
        .iter()
        .cloned()
        .zip(handles.links.iter().map(|h| h.body))
        .collect();
    let mut inserted: Vec<SimJoint> = arm_joints
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let joint = model.require_joint(name)?;
            Ok(SimJoint {
                name: name.to_string(),
                handle: JointHandle::Kinematic(i),
                axis: JointAxis::AngX,
                effort: joint.limits.map_or(f32::MAX, |l| l.effort as f32),
            })
        })
        .collect::<Result<_, RobotError>>()?;
    let mut palm = None;
    for ((name, effort), handle) in finger_joints.iter().zip(&handles.joints) {
        if *name == finger_names[0] {
            // The centring joint hangs the left finger on the palm.
            palm = Some(handle.link1);
        }
        inserted.push(SimJoint {
            name: name.clone(),
            handle: JointHandle::Impulse(handle.joint),
            axis: JointAxis::LinX,
            effort: *effort,
        });
    }
    let finger_sim = take_joints(model, finger_names, &inserted)?;
    let finger_bodies = [left, right].map(|id| handles.links[id].body);
    for &finger in &finger_bodies {
        scale_urdf_mass(world, finger, KINEMATIC_FINGER_MASS_FACTOR);
    }
    let palm = palm.ok_or_else(|| RobotError::UnknownJoint {
        file: model.source().to_string(),
        joint: finger_names[0].to_string(),
    })?;
    let mut chains = Vec::new();
    for (name, handle) in &links {
        if world.bodies[*handle].is_kinematic() {
            chains.push((*handle, model.chain(&robot.profile.arm.base_link, name)?));
        }
    }
    let base = pose_from_rapier(&base);
    Ok(Articulation {
        arm: take_joints(model, arm_joints, &inserted)?,
        fingers: finger_sim,
        links,
        mechanism: Mechanism::Pair(fingers.clone()),
        kinematic: Some(KinematicArm {
            base,
            links: chains,
            palm,
            finger_bodies,
            palm_chain: None,
            q: vec![0.0; arm_joints.len()],
            v: vec![0.0; arm_joints.len()],
        }),
    })
}

/// A prismatic impulse joint's coordinate (m) and rate (m/s): where `body2` is along the joint
/// axis from `body1`, from the bodies' poses and velocities (kinematic fidelity).
pub(super) fn slide_state(
    world: &PhysicsWorld,
    joint: &SimJoint,
    body1: RigidBodyHandle,
    body2: RigidBodyHandle,
) -> Option<(f64, f64)> {
    let JointHandle::Impulse(handle) = joint.handle else {
        return None;
    };
    let data = &world.impulse_joints.get(handle)?.data;
    let (one, two) = (world.bodies.get(body1)?, world.bodies.get(body2)?);
    let frame1 = *one.position() * data.local_frame1;
    let frame2 = *two.position() * data.local_frame2;
    let along = frame1.inv_mul(&frame2).translation.x;
    let axis = frame1.rotation * Vector::X;
    let point = frame2.translation;
    let rate = (two.velocity_at_point(point) - one.velocity_at_point(point)).dot(axis);
    Some((along as f64, rate as f64))
}

impl KinematicArm {
    /// Each finger's position (m out from closed) and speed (m/s), left then right: the left
    /// from its joint on the palm, the right as the opening (its joint on the left finger)
    /// less the left.
    pub(super) fn finger_states(
        &self,
        world: &PhysicsWorld,
        fingers: &[SimJoint],
    ) -> [(f64, f64); 2] {
        let [left, right] = self.finger_bodies;
        let nan = (f64::NAN, 0.0);
        let centre = slide_state(world, &fingers[0], self.palm, left).unwrap_or(nan);
        let opening = slide_state(world, &fingers[1], left, right).unwrap_or(nan);
        [centre, (opening.0 - centre.0, opening.1 - centre.1)]
    }
}

impl Articulation {
    /// The kinematic fidelity's posture: every link moved to `q` at rest, each finger put
    /// `opening / 2` out along its joint from the palm, at rest.
    pub(super) fn set_kinematic_posture(
        &mut self,
        world: &mut PhysicsWorld,
        q: &[f64],
        opening: f64,
    ) {
        let Some(k) = self.kinematic.as_mut() else {
            return;
        };
        for (slot, &value) in k.q.iter_mut().zip(q) {
            *slot = value;
        }
        k.v.iter_mut().for_each(|v| *v = 0.0);
        for (handle, pose) in k.poses(&k.q) {
            if let Some(body) = world.bodies.get_mut(handle) {
                body.set_position(pose, true);
                body.set_next_kinematic_position(pose);
            }
        }
        let travel = self.travel();
        let Some(k) = self.kinematic.as_mut() else {
            return;
        };
        let each = (0.5 * opening).clamp(0.0, travel) as f32;
        // The left finger `each` out from the palm, the right `2 each` out from the left.
        let mut parent = *world.bodies[k.palm].position();
        for ((joint, &finger), slide) in self
            .fingers
            .iter()
            .zip(&k.finger_bodies)
            .zip([each, 2.0 * each])
        {
            let JointHandle::Impulse(handle) = joint.handle else {
                continue;
            };
            let Some(impulse) = world.impulse_joints.get(handle) else {
                continue;
            };
            let data = &impulse.data;
            let shift = Pose::from_translation(Vector::X * slide);
            let pose = parent * data.local_frame1 * shift * data.local_frame2.inverse();
            if let Some(body) = world.bodies.get_mut(finger) {
                body.set_position(pose, true);
                body.set_linvel(Vector::ZERO, true);
                body.set_angvel(Vector::ZERO, true);
            }
            parent = pose;
        }
        self.set_opening_target(world, opening);
    }
}
