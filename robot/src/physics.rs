//! The robot in a rapier3d world, in one of two fidelities ([`ArmDynamics`]):
//!
//! - **multibody** (the default): the URDF inserted as one multibody with a fixed base, position
//!   motors on every joint whose force is capped at the URDF effort, and the RG2 fingers coupled;
//! - **kinematic**: the arm's links (and the RG2's body, the palm) are kinematic bodies placed
//!   every step by forward kinematics of the commanded joint positions, as a stiff
//!   position-controlled arm follows its trajectory, while the two fingers stay dynamic bodies
//!   jointed to the palm by prismatic impulse joints with the same force-capped motors, so the
//!   pads still close on a bar with the grip force and contacts decide what they hold.

use std::path::Path;

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use serde::{Deserialize, Serialize};

use crate::chain::Chain;
use crate::description::{ARM_JOINTS, BASE_LINK, FINGER_JOINTS, FINGER_LINKS};
use crate::error::RobotError;
use crate::model::{JointKind, RobotModel};

/// How the arm is simulated: the fidelity of the robot in episodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ArmDynamics {
    /// One rapier multibody with effort-limited joint motors (the reference fidelity).
    #[default]
    Multibody,
    /// Kinematic links that follow the commanded joint trajectory exactly, with dynamic fingers
    /// on a kinematic palm (about 4x faster; see docs/physics.md).
    Kinematic,
}

impl ArmDynamics {
    /// Every fidelity, by its settings name.
    pub const ALL: [ArmDynamics; 2] = [ArmDynamics::Multibody, ArmDynamics::Kinematic];

    /// The name in settings files (`scene.robot.dynamics`) and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ArmDynamics::Multibody => "multibody",
            ArmDynamics::Kinematic => "kinematic",
        }
    }
}

impl std::fmt::Display for ArmDynamics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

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
/// N/m, and its damping, N s/m: the RG2's linkage, stiff and not force-limited (the grip force
/// is the other joint's).
const KINEMATIC_CENTRING_STIFFNESS: f32 = 1e5;

/// See [`KINEMATIC_CENTRING_STIFFNESS`].
const KINEMATIC_CENTRING_DAMPING: f32 = 1e3;

/// The coordinate of a revolute multibody joint's angle in its coordinates (AngX).
const REVOLUTE_COORDINATE: usize = 3;

/// The coordinate of a prismatic multibody joint's position in its coordinates (LinX).
const PRISMATIC_COORDINATE: usize = 0;

/// Each finger's travel from closed, m: half the RG2's largest opening (0.110 m).
const FINGER_TRAVEL_M: f64 = 0.055;

/// Friction of every robot collider (rapier's default is 0.5; the pads must hold a bar).
const LINK_FRICTION: f32 = 1.0;

/// Position-motor gains; the defaults are the measured choice for 240 Hz steps (force-based, arm
/// error under 0.001 rad with gravity on; docs/method.md, Robot 3.4).
#[derive(Debug, Clone, Copy)]
pub struct MotorGains {
    /// Arm joint stiffness, Nm/rad.
    pub arm_stiffness: f32,
    /// Arm joint damping, Nm s/rad.
    pub arm_damping: f32,
    /// Finger stiffness, N/m (the grip force is then capped by the finger effort).
    pub finger_stiffness: f32,
    /// Finger damping, N s/m.
    pub finger_damping: f32,
}

impl Default for MotorGains {
    fn default() -> Self {
        Self {
            arm_stiffness: 1e5,
            arm_damping: 1e3,
            finger_stiffness: 5e3,
            finger_damping: 100.0,
        }
    }
}

/// What drives one joint in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointHandle {
    /// A multibody joint (of the link the joint moves), in the multibody fidelity.
    Multibody(MultibodyJointHandle),
    /// A prismatic impulse joint between the kinematic palm and a finger (kinematic fidelity).
    Impulse(ImpulseJointHandle),
    /// An arm joint of the kinematic fidelity: no joint in the world, its links are placed by
    /// forward kinematics of the commanded positions (the index is the joint's, A1 = 0).
    Kinematic(usize),
}

/// One moving joint as inserted: its URDF name, handle, DoF axis and effort cap.
#[derive(Debug, Clone)]
pub struct SimJoint {
    /// The URDF joint name.
    pub name: String,
    /// What drives the joint.
    pub handle: JointHandle,
    /// The rapier axis of the joint's one degree of freedom (AngX for revolute, LinX for prismatic).
    pub axis: JointAxis,
    /// The motor force cap, the URDF effort (Nm or N).
    pub effort: f32,
}

/// The robot's handles in a world, by URDF name (rapier's handle order is not the URDF order).
#[derive(Debug, Clone)]
pub struct SimRobot {
    /// Arm joints A1..A7 in order.
    pub arm: Vec<SimJoint>,
    /// Finger joints, left then right.
    pub fingers: Vec<SimJoint>,
    /// Link bodies by URDF link name (empty frames such as the flange and TCP are merged away).
    pub links: Vec<(String, RigidBodyHandle)>,
    /// The kinematic fidelity's state; `None` for the multibody.
    kinematic: Option<KinematicArm>,
}

/// The kinematic fidelity: where the links go for given joint positions, and the commanded motion.
#[derive(Debug, Clone)]
struct KinematicArm {
    /// The base (link 0) pose in the world.
    base: crate::Pose,
    /// Each kinematic body with the chain from the base link to its link.
    links: Vec<(RigidBodyHandle, Chain)>,
    /// The palm (the body the fingers are jointed to).
    palm: RigidBodyHandle,
    /// The finger bodies, left then right (the children of the finger joints).
    finger_bodies: [RigidBodyHandle; 2],
    /// The commanded joint positions, rad (A1..A7): where the links are after the next step.
    q: Vec<f64>,
    /// The commanded joint velocities, rad/s.
    v: Vec<f64>,
}

impl KinematicArm {
    /// The pose of each kinematic body at `q` (world frame, rapier's types).
    fn poses(&self, q: &[f64]) -> Vec<(RigidBodyHandle, Pose)> {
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

/// Inserts the model into `world` with its base at `base` (a pose in the world), base fixed,
/// self-contacts off, bodies that never sleep (a sleeping multibody ignores new motor targets),
/// motors on every moving joint and the right finger coupled to the left.
pub fn insert_robot(
    model: &RobotModel,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<SimRobot, RobotError> {
    insert_robot_as(model, world, base, gains, ArmDynamics::Multibody)
}

/// Inserts the model into `world` with its base at `base` in the fidelity `dynamics`: the
/// multibody of [`insert_robot`], or kinematic links with dynamic fingers on a kinematic palm.
pub fn insert_robot_as(
    model: &RobotModel,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
    dynamics: ArmDynamics,
) -> Result<SimRobot, RobotError> {
    match dynamics {
        ArmDynamics::Multibody => insert_multibody(model, world, base, gains),
        ArmDynamics::Kinematic => insert_kinematic(model, world, base, gains),
    }
}

/// The links' colliders: massless (the URDF's inertials give the mass), with the links' friction.
fn link_colliders() -> ColliderBuilder {
    ColliderBuilder::default()
        .density(0.0)
        .friction(LINK_FRICTION)
}

/// How the URDF is loaded in either fidelity: fixed root at `base`, bodies that never sleep (a
/// sleeping body ignores new targets), colliders from `colliders`.
fn loader_options(base: Pose, colliders: ColliderBuilder) -> UrdfLoaderOptions {
    UrdfLoaderOptions {
        make_roots_fixed: true,
        shift: base,
        collider_blueprint: colliders,
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
        ..Default::default()
    }
}

/// The multibody fidelity.
fn insert_multibody(
    model: &RobotModel,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<SimRobot, RobotError> {
    let options = loader_options(base, link_colliders());
    // The description has no meshes, so the mesh directory is never read.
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
        let (axis, stiffness, damping) = match joint.kind {
            JointKind::Revolute => (JointAxis::AngX, gains.arm_stiffness, gains.arm_damping),
            JointKind::Prismatic => (
                JointAxis::LinX,
                gains.finger_stiffness,
                gains.finger_damping,
            ),
            JointKind::Fixed => continue,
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
        arm: take_joints(model, ARM_JOINTS, &inserted)?,
        fingers: take_joints(model, &FINGER_JOINTS, &inserted)?,
        links,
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

/// The joints named `names`, in that order, from those inserted.
fn take_joints(
    model: &RobotModel,
    names: &[&str],
    inserted: &[SimJoint],
) -> Result<Vec<SimJoint>, RobotError> {
    names
        .iter()
        .map(|name| {
            inserted
                .iter()
                .find(|j| j.name == *name)
                .cloned()
                .ok_or_else(|| RobotError::UnknownJoint {
                    file: model.source().to_string(),
                    joint: name.to_string(),
                })
        })
        .collect()
}

/// The kinematic fidelity: the URDF's bodies and colliders as the multibody has them, the arm's
/// links and the palm made kinematic (the base link stays fixed), every joint dropped but the
/// fingers', which become prismatic impulse joints with force-based motors capped at the finger
/// effort (then at the grip force). The robot's colliders meet everything but each other, and
/// also report contacts with other kinematic bodies (the hand), which the multibody's dynamic
/// links did by themselves; two kinematic bodies exert no force on each other.
fn insert_kinematic(
    model: &RobotModel,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<SimRobot, RobotError> {
    let options = loader_options(
        base,
        link_colliders()
            .collision_groups(InteractionGroups::new(
                KINEMATIC_ROBOT_GROUP,
                Group::ALL.difference(KINEMATIC_ROBOT_GROUP),
                InteractionTestMode::And,
            ))
            .active_collision_types(
                ActiveCollisionTypes::default() | ActiveCollisionTypes::KINEMATIC_KINEMATIC,
            ),
    );
    let mut urdf_robot = UrdfRobot::from_robot(model.urdf(), options, Path::new("."));
    let urdf = model.urdf();
    let unknown_link = |name: &str| RobotError::UnknownLink {
        file: model.source().to_string(),
        link: name.to_string(),
    };
    let link_names: Vec<String> = urdf_robot
        .links
        .iter()
        .map(|l| urdf.links[l.urdf_link_index].name.clone())
        .collect();
    let finger_ids = FINGER_LINKS.map(|name| link_names.iter().position(|n| n == name));
    let [Some(left), Some(right)] = finger_ids else {
        let missing = FINGER_LINKS
            .iter()
            .zip(finger_ids)
            .find(|(_, id)| id.is_none())
            .map_or(FINGER_LINKS[0], |(name, _)| *name);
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
    urdf_robot.joints.retain(|j| {
        FINGER_JOINTS.contains(&urdf.joints[j.source_urdf_joint_index()].name.as_str())
    });
    // The RG2's fingers are one mechanism (the right mimics the left). rapier couples DoFs of
    // multibodies only, so the coupling is built from two joints: the left finger slides on the
    // palm (its joint keeps the pair centred), and the right finger slides on the left one, its
    // coordinate the opening, with the grip motor. Two fingers each on the palm, each with its
    // own capped motor, left the pair free to slide together: a joint carry pulled the bar with
    // both pads to one side of the gripper until it hooked a pad.
    let order: Vec<Option<usize>> = FINGER_JOINTS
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
            joint: FINGER_JOINTS.join(", "),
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
            data.set_limits(JointAxis::LinX, [0.0, 2.0 * FINGER_TRAVEL_M as f32]);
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
    let mut inserted: Vec<SimJoint> = ARM_JOINTS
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
        if *name == FINGER_JOINTS[0] {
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
    let fingers = take_joints(model, &FINGER_JOINTS, &inserted)?;
    let finger_bodies = [left, right].map(|id| handles.links[id].body);
    for &finger in &finger_bodies {
        // The URDF's inertial is the body's additional mass (its colliders have no density);
        // the total is only computed at the next step.
        let Some(body) = world.bodies.get_mut(finger) else {
            continue;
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
            props.set_mass(props.mass() * KINEMATIC_FINGER_MASS_FACTOR, true);
            body.set_additional_mass_properties(props, true);
        }
    }
    let palm = palm.ok_or_else(|| RobotError::UnknownJoint {
        file: model.source().to_string(),
        joint: FINGER_JOINTS[0].to_string(),
    })?;
    let mut chains = Vec::new();
    for (name, handle) in &links {
        if world.bodies[*handle].is_kinematic() {
            chains.push((*handle, model.chain(BASE_LINK, name)?));
        }
    }
    let base = pose_from_rapier(&base);
    Ok(SimRobot {
        arm: take_joints(model, ARM_JOINTS, &inserted)?,
        fingers,
        links,
        kinematic: Some(KinematicArm {
            base,
            links: chains,
            palm,
            finger_bodies,
            q: vec![0.0; ARM_JOINTS.len()],
            v: vec![0.0; ARM_JOINTS.len()],
        }),
    })
}

/// Makes the right finger follow the left (rapier3d-urdf ignores `<mimic>`); without it one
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

impl SimJoint {
    /// The multibody joint, in the multibody fidelity.
    pub fn multibody(&self) -> Option<MultibodyJointHandle> {
        match self.handle {
            JointHandle::Multibody(h) => Some(h),
            _ => None,
        }
    }
}

impl SimRobot {
    /// The fidelity the robot was inserted in.
    pub fn dynamics(&self) -> ArmDynamics {
        match self.kinematic {
            None => ArmDynamics::Multibody,
            Some(_) => ArmDynamics::Kinematic,
        }
    }

    /// Sets the arm's motor targets (rad, A1..A7). Targets are used as given: keep successive
    /// targets within the joint velocity limits (see [`crate::motion`]), rapier does not. In the
    /// kinematic fidelity the links are at `q` after the next step.
    pub fn set_arm_targets(&mut self, world: &mut PhysicsWorld, q: &[f64]) {
        if self.kinematic.is_some() {
            self.set_arm_motion(world, q, &vec![0.0; q.len()]);
            return;
        }
        for (joint, &target) in self.arm.iter().zip(q) {
            set_target(world, joint, target as f32);
        }
    }

    /// Sets the gripper opening target (m between the pads, 0..0.110), half on each finger.
    pub fn set_opening_target(&self, world: &mut PhysicsWorld, opening: f64) {
        if let Some(k) = &self.kinematic {
            // The grip joint closes to the opening; the centring joint keeps the left finger
            // at half the opening there is.
            let [left, right] = k.finger_states(world, &self.fingers);
            let half = (0.5 * (left.0 + right.0)).clamp(0.0, FINGER_TRAVEL_M);
            let full = opening.clamp(0.0, 2.0 * FINGER_TRAVEL_M);
            set_target(world, &self.fingers[0], half as f32);
            set_target(world, &self.fingers[1], full as f32);
            return;
        }
        let each = (0.5 * opening).clamp(0.0, FINGER_TRAVEL_M) as f32;
        for joint in &self.fingers {
            set_target(world, joint, each);
        }
    }

    /// The arm's joint positions (rad, A1..A7) as simulated (in the kinematic fidelity, the
    /// commanded positions the links were placed at).
    pub fn arm_positions(&self, world: &PhysicsWorld) -> Vec<f64> {
        let mut q = vec![0.0; self.arm.len()];
        self.read_arm_positions(world, &mut q);
        q
    }

    /// [`SimRobot::arm_positions`] written into `out` without allocating (every control step
    /// reads them); returns how many joints were written (the arm's, at most `out.len()`).
    pub fn read_arm_positions(&self, world: &PhysicsWorld, out: &mut [f64]) -> usize {
        match &self.kinematic {
            Some(k) => {
                for (slot, &q) in out.iter_mut().zip(&k.q) {
                    *slot = q;
                }
            }
            None => {
                for (slot, joint) in out.iter_mut().zip(&self.arm) {
                    *slot = position(world, joint);
                }
            }
        }
        self.arm.len().min(out.len())
    }

    /// The finger positions (m, left and right) as simulated; their sum is the opening.
    pub fn finger_positions(&self, world: &PhysicsWorld) -> [f64; 2] {
        if let Some(k) = &self.kinematic {
            let [left, right] = k.finger_states(world, &self.fingers);
            return [left.0, right.0];
        }
        [
            position(world, &self.fingers[0]),
            position(world, &self.fingers[1]),
        ]
    }

    /// The body of the named link.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.links.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }

    /// One joint's simulated speed (rad/s or m/s; the commanded speed of a kinematic arm joint).
    pub fn joint_speed(&self, world: &PhysicsWorld, joint: &SimJoint) -> f64 {
        match (joint.handle, &self.kinematic) {
            (JointHandle::Multibody(handle), _) => world
                .multibody_joints
                .get(handle)
                .and_then(|(multibody, id)| {
                    let link = multibody.link(id)?;
                    multibody
                        .joint_velocity(link)
                        .iter()
                        .next()
                        .map(|v| *v as f64)
                })
                .unwrap_or(0.0),
            (JointHandle::Kinematic(i), Some(k)) => k.v.get(i).copied().unwrap_or(0.0),
            (JointHandle::Impulse(_), Some(k)) => {
                let [left, right] = k.finger_states(world, &self.fingers);
                if joint.name == self.fingers[0].name {
                    left.1
                } else {
                    right.1
                }
            }
            _ => 0.0,
        }
    }
}

/// A prismatic impulse joint's coordinate (m) and rate (m/s): where `body2` is along the joint
/// axis from `body1`, from the bodies' poses and velocities (kinematic fidelity).
fn slide_state(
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
    fn finger_states(&self, world: &PhysicsWorld, fingers: &[SimJoint]) -> [(f64, f64); 2] {
        let [left, right] = self.finger_bodies;
        let nan = (f64::NAN, 0.0);
        let centre = slide_state(world, &fingers[0], self.palm, left).unwrap_or(nan);
        let opening = slide_state(world, &fingers[1], left, right).unwrap_or(nan);
        [centre, (opening.0 - centre.0, opening.1 - centre.1)]
    }
}

/// Sets one joint's motor target, keeping its gains and force cap.
fn set_target(world: &mut PhysicsWorld, joint: &SimJoint, target: f32) {
    match joint.handle {
        JointHandle::Multibody(handle) => {
            if let Some((multibody, link)) = world.multibody_joints.get_mut(handle) {
                if let Some(link) = multibody.link_mut(link) {
                    let data = &mut link.joint.data;
                    let motor = data.motor(joint.axis).copied();
                    if let Some(motor) = motor {
                        data.set_motor_position(joint.axis, target, motor.stiffness, motor.damping);
                    }
                }
            }
        }
        JointHandle::Impulse(handle) => {
            if let Some(impulse) = world.impulse_joints.get_mut(handle, true) {
                let data = &mut impulse.data;
                if let Some(motor) = data.motor(joint.axis).copied() {
                    data.set_motor_position(joint.axis, target, motor.stiffness, motor.damping);
                }
            }
        }
        JointHandle::Kinematic(_) => {}
    }
}

/// One joint's simulated position (the coordinate of its one DoF) in the multibody.
fn position(world: &PhysicsWorld, joint: &SimJoint) -> f64 {
    let index = match joint.axis {
        JointAxis::AngX => REVOLUTE_COORDINATE,
        _ => PRISMATIC_COORDINATE,
    };
    joint
        .multibody()
        .and_then(|h| world.multibody_joints.get(h))
        .and_then(|(multibody, link)| multibody.link(link))
        .map_or(f64::NAN, |link| link.joint().coords()[index] as f64)
}

impl SimRobot {
    /// Puts the arm at `q` (rad) and the gripper at `opening` (m) at once, motors targeting
    /// them: the start of an episode (docs/method.md, Robot 3.4: settle the multibody, then
    /// displace it).
    pub fn set_posture(&mut self, world: &mut PhysicsWorld, q: &[f64], opening: f64) {
        if self.kinematic.is_some() {
            self.set_kinematic_posture(world, q, opening);
            return;
        }
        let Some(root) = self.arm[0].multibody() else {
            return;
        };
        let Some((multibody, _)) = world.multibody_joints.get_mut(root) else {
            return;
        };
        multibody.forward_kinematics(&world.bodies, true);
        let mut displacement = vec![0.0; multibody.ndofs()];
        let each = (0.5 * opening).clamp(0.0, FINGER_TRAVEL_M);
        let goals = self
            .arm
            .iter()
            .zip(q.iter().copied())
            .chain(self.fingers.iter().map(|f| (f, each)));
        for (joint, goal) in goals {
            let Some(link) = joint
                .multibody()
                .and_then(|h| world.multibody_joints.get(h))
                .and_then(|(m, id)| m.link(id))
            else {
                continue;
            };
            let index = match joint.axis {
                JointAxis::AngX => REVOLUTE_COORDINATE,
                _ => PRISMATIC_COORDINATE,
            };
            let now = link.joint().coords()[index] as f64;
            let dof = link.assembly_id();
            if let Some(slot) = displacement.get_mut(dof) {
                *slot = (goal - now) as f32;
            }
        }
        if let Some((multibody, _)) = world.multibody_joints.get_mut(root) {
            multibody.apply_displacements(&displacement);
            multibody.forward_kinematics(&world.bodies, true);
            multibody.update_rigid_bodies(&mut world.bodies, true);
        }
        let targets: Vec<f64> = q.to_vec();
        self.set_arm_motion(world, &targets, &vec![0.0; targets.len()]);
        self.set_opening_target(world, opening);
    }

    /// The kinematic fidelity's posture: every link moved to `q` at rest, each finger put
    /// `opening / 2` out along its joint from the palm, at rest.
    fn set_kinematic_posture(&mut self, world: &mut PhysicsWorld, q: &[f64], opening: f64) {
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
        let each = (0.5 * opening).clamp(0.0, FINGER_TRAVEL_M) as f32;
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

    /// Sets the arm's motor targets: positions (rad) and the velocities they move at (rad/s),
    /// so the motors track a moving target without lagging behind it. In the kinematic fidelity
    /// the links are placed at `q` by the next step (their velocities follow from the move).
    pub fn set_arm_motion(&mut self, world: &mut PhysicsWorld, q: &[f64], v: &[f64]) {
        if let Some(k) = self.kinematic.as_mut() {
            for (slot, &value) in k.q.iter_mut().zip(q) {
                *slot = value;
            }
            for (slot, &value) in k.v.iter_mut().zip(v) {
                *slot = value;
            }
            for (handle, pose) in k.poses(&k.q) {
                if let Some(body) = world.bodies.get_mut(handle) {
                    body.set_next_kinematic_position(pose);
                }
            }
            return;
        }
        for ((joint, &target), &speed) in self.arm.iter().zip(q).zip(v) {
            let Some(handle) = joint.multibody() else {
                continue;
            };
            if let Some((multibody, link)) = world.multibody_joints.get_mut(handle) {
                if let Some(link) = multibody.link_mut(link) {
                    let data = &mut link.joint.data;
                    if let Some(motor) = data.motor(joint.axis).copied() {
                        data.set_motor(
                            joint.axis,
                            target as f32,
                            speed as f32,
                            motor.stiffness,
                            motor.damping,
                        );
                    }
                }
            }
        }
    }

    /// Caps the finger motors' force: the grip force once the pads are on an object.
    pub fn set_grip_force(&self, world: &mut PhysicsWorld, force: f64) {
        // In the kinematic fidelity the grip is the second finger joint's alone.
        let skip = usize::from(self.kinematic.is_some());
        for joint in self.fingers.iter().skip(skip) {
            let cap = force.min(joint.effort as f64) as f32;
            match joint.handle {
                JointHandle::Multibody(handle) => {
                    if let Some((multibody, link)) = world.multibody_joints.get_mut(handle) {
                        if let Some(link) = multibody.link_mut(link) {
                            link.joint.data.set_motor_max_force(joint.axis, cap);
                        }
                    }
                }
                JointHandle::Impulse(handle) => {
                    if let Some(impulse) = world.impulse_joints.get_mut(handle, false) {
                        impulse.data.set_motor_max_force(joint.axis, cap);
                    }
                }
                JointHandle::Kinematic(_) => {}
            }
        }
    }

    /// The finger speeds (m/s, left and right) as simulated.
    pub fn finger_speeds(&self, world: &PhysicsWorld) -> [f64; 2] {
        [
            self.joint_speed(world, &self.fingers[0]),
            self.joint_speed(world, &self.fingers[1]),
        ]
    }

    /// The poses the kinematic fidelity gives its kinematic bodies at joint positions `q`
    /// (world frame): every arm link and the palm. Empty for the multibody.
    pub fn kinematic_link_poses(&self, q: &[f64]) -> Vec<(RigidBodyHandle, crate::Pose)> {
        self.kinematic.as_ref().map_or_else(Vec::new, |k| {
            k.poses(q)
                .into_iter()
                .map(|(h, p)| (h, pose_from_rapier(&p)))
                .collect()
        })
    }
}

/// A rapier (f32, glam) pose as the f64 nalgebra pose of the kinematics.
pub fn pose_from_rapier(pose: &Pose) -> crate::Pose {
    let t = pose.translation;
    let q = pose.rotation;
    crate::Pose::from_parts(
        nalgebra::Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

/// The f64 nalgebra pose of the kinematics as a rapier (f32, glam) pose.
pub fn pose_to_rapier(pose: &crate::Pose) -> Pose {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
    )
}
