//! The robot in a rapier3d world, in one of two fidelities ([`ArmDynamics`]), its joints and
//! links named by its profile:
//!
//! - **multibody** (the default, `multibody.rs`): the URDF inserted as one multibody with a
//!   fixed base, position motors on every joint whose force is capped at the URDF effort, and
//!   each gripper joint that follows another coupled to it;
//! - **kinematic** (`kinematic.rs`): the arm's links (and the gripper's body, the palm) are kinematic bodies placed
//!   every step by forward kinematics of the commanded joint positions, as a stiff
//!   position-controlled arm follows its trajectory, while the two fingers stay dynamic bodies
//!   jointed to the palm by prismatic impulse joints with the same force-capped motors, so the
//!   pads still close on a bar with the grip force and contacts decide what they hold.

mod gripper;
mod kinematic;
mod kinematic_linkage;
mod multibody;

use rapier3d::prelude::*;
use rapier3d_urdf::UrdfLoaderOptions;
use serde::{Deserialize, Serialize};

use crate::error::RobotError;
use crate::loader::Description;
use crate::model::UrdfModel;
pub use kinematic::KINEMATIC_FINGER_MASS_FACTOR;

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

/// The coordinate of a revolute multibody joint's angle in its coordinates (AngX).
pub(super) const REVOLUTE_COORDINATE: usize = 3;

/// The coordinate of a prismatic multibody joint's position in its coordinates (LinX).
pub(super) const PRISMATIC_COORDINATE: usize = 0;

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
    /// forward kinematics of the commanded positions (the index is its place in the arm, from 0).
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
pub struct Articulation {
    /// Arm joints in the profile's order, base to flange.
    pub arm: Vec<SimJoint>,
    /// Gripper joints: the driver, then those following it.
    pub fingers: Vec<SimJoint>,
    /// Link bodies by URDF link name (empty frames such as the flange and TCP are merged away).
    pub links: Vec<(String, RigidBodyHandle)>,
    /// How the gripper is driven.
    mechanism: gripper::Mechanism,
    /// The kinematic fidelity's state; `None` for the multibody.
    kinematic: Option<kinematic::KinematicArm>,
}

/// Inserts the robot into `world` with its base at `base` (a pose in the world), base fixed,
/// self-contacts off, bodies that never sleep (a sleeping multibody ignores new motor targets),
/// motors on every moving joint and each following finger coupled to its leader.
pub fn insert_robot(
    robot: &Description,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
) -> Result<Articulation, RobotError> {
    insert_robot_as(robot, world, base, gains, ArmDynamics::Multibody)
}

/// Inserts the model into `world` with its base at `base` in the fidelity `dynamics`: the
/// multibody of [`insert_robot`], or kinematic links with dynamic fingers on a kinematic palm.
pub fn insert_robot_as(
    robot: &Description,
    world: &mut PhysicsWorld,
    base: Pose,
    gains: MotorGains,
    dynamics: ArmDynamics,
) -> Result<Articulation, RobotError> {
    let mechanism = gripper::mechanism(robot)?;
    match (dynamics, &mechanism) {
        (ArmDynamics::Multibody, _) => multibody::insert(robot, mechanism, world, base, gains),
        (ArmDynamics::Kinematic, gripper::Mechanism::Pair(pair)) => {
            kinematic::insert(robot, pair, world, base, gains)
        }
        (ArmDynamics::Kinematic, gripper::Mechanism::Linkage(linkage)) => {
            let linkage = linkage.clone();
            kinematic_linkage::insert_linkage(robot, linkage, world, base, gains)
        }
    }
}

/// The links' colliders: massless (the URDF's inertials give the mass), with the links' friction.
pub(super) fn link_colliders() -> ColliderBuilder {
    ColliderBuilder::default()
        .density(0.0)
        .friction(LINK_FRICTION)
}

/// Gives each link the robot's colliders for its meshes (taken out of the URDF the loader
/// read), built like the loader's from `blueprint`.
pub(super) fn add_mesh_colliders(
    robot: &Description,
    urdf_robot: &mut rapier3d_urdf::UrdfRobot,
    blueprint: &ColliderBuilder,
) {
    for link in &mut urdf_robot.links {
        let name = &robot.urdf.links[link.urdf_link_index].name;
        for mesh in robot.mesh_colliders().iter().filter(|m| &m.link == name) {
            // Massless as the blueprint's, but given as such: rapier would otherwise integrate
            // the mass of every convex part at each mass update (half an episode's time).
            let mut builder = blueprint
                .clone()
                .position(pose_to_rapier(&mesh.origin))
                .mass_properties(MassProperties::default());
            builder.shape = mesh.shape.clone();
            link.colliders.push(rapier3d_urdf::UrdfCollider {
                collider: builder.build(),
                visual: None,
            });
        }
    }
}

/// How the URDF is loaded in either fidelity: fixed root at `base`, bodies that never sleep (a
/// sleeping body ignores new targets), colliders from `colliders`.
pub(super) fn loader_options(base: Pose, colliders: ColliderBuilder) -> UrdfLoaderOptions {
    UrdfLoaderOptions {
        make_roots_fixed: true,
        shift: base,
        collider_blueprint: colliders,
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
        ..Default::default()
    }
}

/// The joints named `names`, in that order, from those inserted.
pub(super) fn take_joints(
    model: &UrdfModel,
    names: &[String],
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

impl SimJoint {
    /// The multibody joint, in the multibody fidelity.
    pub fn multibody(&self) -> Option<MultibodyJointHandle> {
        match self.handle {
            JointHandle::Multibody(h) => Some(h),
            _ => None,
        }
    }
}

impl Articulation {
    /// The fidelity the robot was inserted in.
    pub fn dynamics(&self) -> ArmDynamics {
        match self.kinematic {
            None => ArmDynamics::Multibody,
            Some(_) => ArmDynamics::Kinematic,
        }
    }

    /// Sets the arm's motor targets (rad, the profile's arm joints in order). Targets are used as given: keep successive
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

    /// Sets the gripper opening target (m between the pads, up to the largest opening), half on each finger.
    pub fn set_opening_target(&self, world: &mut PhysicsWorld, opening: f64) {
        if let gripper::Mechanism::Linkage(linkage) = &self.mechanism {
            let driver = linkage.position_for(opening);
            set_target(world, &self.fingers[0], driver as f32);
            return;
        }
        if let Some(k) = &self.kinematic {
            // The grip joint closes to the opening; the centring joint keeps the left finger
            // at half the opening there is.
            let [left, right] = k.finger_states(world, &self.fingers);
            let half = (0.5 * (left.0 + right.0)).clamp(0.0, self.travel());
            let full = opening.clamp(0.0, 2.0 * self.travel());
            set_target(world, &self.fingers[0], half as f32);
            set_target(world, &self.fingers[1], full as f32);
            return;
        }
        let each = (0.5 * opening).clamp(0.0, self.travel()) as f32;
        for joint in &self.fingers {
            set_target(world, joint, each);
        }
    }

    /// Each finger's travel from closed, m: half the largest opening.
    fn travel(&self) -> f64 {
        match &self.mechanism {
            gripper::Mechanism::Pair(pair) => pair.travel,
            gripper::Mechanism::Linkage(linkage) => 0.5 * linkage.largest_opening(),
        }
    }

    /// The driver's position as simulated (rad or m; a linkage is a multibody's).
    fn driver_position(&self, world: &PhysicsWorld) -> f64 {
        position(world, &self.fingers[0])
    }

    /// Every gripper joint's position as simulated (rad or m), in the order of
    /// [`Articulation::fingers`]: what the joint states of a recording show.
    pub fn gripper_joint_positions(&self, world: &PhysicsWorld) -> Vec<f64> {
        match &self.mechanism {
            gripper::Mechanism::Pair(_) => self.finger_positions(world).to_vec(),
            gripper::Mechanism::Linkage(_) => {
                self.fingers.iter().map(|j| position(world, j)).collect()
            }
        }
    }

    /// The arm's joint positions (rad, the profile's arm joints in order) as simulated (in the kinematic fidelity, the
    /// commanded positions the links were placed at).
    pub fn arm_positions(&self, world: &PhysicsWorld) -> Vec<f64> {
        let mut q = vec![0.0; self.arm.len()];
        self.read_arm_positions(world, &mut q);
        q
    }

    /// [`Articulation::arm_positions`] written into `out` without allocating (every control step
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
        if let gripper::Mechanism::Linkage(linkage) = &self.mechanism {
            let half = 0.5 * linkage.opening_at(self.driver_position(world));
            return [half, half];
        }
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

/// Sets one joint's motor target, keeping its gains and force cap.
pub(super) fn set_target(world: &mut PhysicsWorld, joint: &SimJoint, target: f32) {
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
pub(super) fn position(world: &PhysicsWorld, joint: &SimJoint) -> f64 {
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

/// Moves the multibody of `root` so that each joint of `goals` is at its goal, at once, and
/// its bodies with it (forward kinematics from the root's body pose).
fn displace(world: &mut PhysicsWorld, root: MultibodyJointHandle, goals: &[(&SimJoint, f64)]) {
    let Some((multibody, _)) = world.multibody_joints.get_mut(root) else {
        return;
    };
    multibody.forward_kinematics(&world.bodies, true);
    let mut displacement = vec![0.0; multibody.ndofs()];
    for &(joint, goal) in goals {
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
}

impl Articulation {
    /// Puts the arm at `q` (rad) and the gripper at `opening` (m) at once, motors targeting
    /// them: the start of an episode (docs/method.md, Robot 3.4: settle the multibody, then
    /// displace it).
    pub fn set_posture(&mut self, world: &mut PhysicsWorld, q: &[f64], opening: f64) {
        let gripper_goals: Vec<f64> = match &self.mechanism {
            gripper::Mechanism::Pair(pair) => {
                vec![(0.5 * opening).clamp(0.0, pair.travel); self.fingers.len()]
            }
            gripper::Mechanism::Linkage(linkage) => linkage
                .joint_values(linkage.position_for(opening))
                .into_iter()
                .map(|(_, v)| v)
                .collect(),
        };
        if self.kinematic.is_some() {
            self.set_kinematic_posture(world, q, opening);
            // A linkage's palm roots the gripper's own multibody: put it where the arm holds
            // it, and the linkage at the opening.
            let palm = self.kinematic.as_ref().and_then(|k| {
                let chain = k.palm_chain.as_ref()?;
                let local = chain.forward(q).ok()?;
                Some((k.palm, pose_to_rapier(&(k.base * local))))
            });
            if let (Some((handle, pose)), Some(root)) = (palm, self.fingers[0].multibody()) {
                if let Some(body) = world.bodies.get_mut(handle) {
                    body.set_position(pose, true);
                    body.set_linvel(Vector::ZERO, true);
                    body.set_angvel(Vector::ZERO, true);
                }
                let goals: Vec<(&SimJoint, f64)> = self.fingers.iter().zip(gripper_goals).collect();
                displace(world, root, &goals);
                self.set_opening_target(world, opening);
            }
            return;
        }
        let Some(root) = self.arm[0].multibody() else {
            return;
        };
        let goals: Vec<(&SimJoint, f64)> = self
            .arm
            .iter()
            .zip(q.iter().copied())
            .chain(self.fingers.iter().zip(gripper_goals))
            .collect();
        displace(world, root, &goals);
        let targets: Vec<f64> = q.to_vec();
        self.set_arm_motion(world, &targets, &vec![0.0; targets.len()]);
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
        // A linkage's driver presses both pads: its torque is the force times the lever
        // (virtual work over the opening); the followers only follow.
        let (joints, lever) = match &self.mechanism {
            gripper::Mechanism::Linkage(linkage) => (
                &self.fingers[..1],
                linkage.opening_rate(self.driver_position(world)),
            ),
            // In the kinematic fidelity the grip is the second finger joint's alone.
            gripper::Mechanism::Pair(_) => {
                (&self.fingers[usize::from(self.kinematic.is_some())..], 1.0)
            }
        };
        for joint in joints {
            let cap = (force * lever).min(joint.effort as f64) as f32;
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
        if let gripper::Mechanism::Linkage(linkage) = &self.mechanism {
            let driver = self.driver_position(world);
            let rate = self.joint_speed(world, &self.fingers[0]);
            let half = 0.5 * linkage.opening_slope(driver) * rate;
            return [half, half];
        }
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
