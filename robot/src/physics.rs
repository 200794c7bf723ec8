//! The robot in a rapier3d world: the URDF inserted as one multibody with a fixed base, position
//! motors on every joint whose force is capped at the URDF effort, and the RG2 fingers coupled.

use std::path::Path;

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

use crate::description::{ARM_JOINTS, FINGER_JOINTS};
use crate::error::RobotError;
use crate::model::{JointKind, RobotModel};

/// Each finger's travel from closed, m: half the RG2's largest opening (0.110 m).
const FINGER_TRAVEL_M: f64 = 0.055;

/// Friction of every robot collider (rapier's default is 0.5; the pads must hold a bar).
const LINK_FRICTION: f32 = 1.0;

/// Position-motor gains; the defaults are robot.md's measured choice for 240 Hz steps
/// (force-based, arm error under 0.001 rad with gravity on).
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

/// One moving joint as inserted: its URDF name, multibody handle, DoF axis and effort cap.
#[derive(Debug, Clone)]
pub struct SimJoint {
    /// The URDF joint name.
    pub name: String,
    /// The multibody joint handle (of the link the joint moves).
    pub handle: MultibodyJointHandle,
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
    let options = UrdfLoaderOptions {
        make_roots_fixed: true,
        shift: base,
        collider_blueprint: ColliderBuilder::default()
            .density(0.0)
            .friction(LINK_FRICTION),
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
        ..Default::default()
    };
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
            handle,
            axis,
            effort,
        });
    }
    let take = |names: &[&str], inserted: &[SimJoint]| -> Result<Vec<SimJoint>, RobotError> {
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
    };
    let robot = SimRobot {
        arm: take(&ARM_JOINTS, &inserted)?,
        fingers: take(&FINGER_JOINTS, &inserted)?,
        links,
    };
    // Until the first forward kinematics a fixed-root multibody still reports a free root and
    // shifted DoF ids (robot.md pitfall P2), so settle it before coupling DoFs.
    if let Some((multibody, _)) = world.multibody_joints.get_mut(robot.arm[0].handle) {
        multibody.forward_kinematics(&world.bodies, true);
    }
    couple_fingers(world, &robot);
    Ok(robot)
}

/// Makes the right finger follow the left (rapier3d-urdf ignores `<mimic>`); without it one
/// finger pushes a gripped object against the other.
fn couple_fingers(world: &mut PhysicsWorld, robot: &SimRobot) {
    let ids: Vec<Option<usize>> = robot
        .fingers
        .iter()
        .map(|f| world.multibody_joints.get(f.handle).map(|(_, link)| link))
        .collect();
    if let ([Some(left), Some(right)], Some((multibody, _))) = (
        ids.as_slice(),
        world.multibody_joints.get_mut(robot.fingers[0].handle),
    ) {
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

impl SimRobot {
    /// Sets the arm's motor targets (rad, A1..A7). Targets are used as given: keep successive
    /// targets within the joint velocity limits (see [`crate::motion`]), rapier does not.
    pub fn set_arm_targets(&self, world: &mut PhysicsWorld, q: &[f64; 7]) {
        for (joint, &target) in self.arm.iter().zip(q) {
            set_target(world, joint, target as f32);
        }
    }

    /// Sets the gripper opening target (m between the pads, 0..0.110), half on each finger.
    pub fn set_opening_target(&self, world: &mut PhysicsWorld, opening: f64) {
        let each = (0.5 * opening).clamp(0.0, FINGER_TRAVEL_M) as f32;
        for joint in &self.fingers {
            set_target(world, joint, each);
        }
    }

    /// The arm's joint positions (rad, A1..A7) as simulated.
    pub fn arm_positions(&self, world: &PhysicsWorld) -> [f64; 7] {
        let mut q = [0.0; 7];
        for (value, joint) in q.iter_mut().zip(&self.arm) {
            *value = position(world, joint);
        }
        q
    }

    /// The finger positions (m, left and right) as simulated; their sum is the opening.
    pub fn finger_positions(&self, world: &PhysicsWorld) -> [f64; 2] {
        [
            position(world, &self.fingers[0]),
            position(world, &self.fingers[1]),
        ]
    }

    /// The body of the named link.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.links.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }
}

/// Sets one joint's motor target, keeping its gains and force cap.
fn set_target(world: &mut PhysicsWorld, joint: &SimJoint, target: f32) {
    if let Some((multibody, link)) = world.multibody_joints.get_mut(joint.handle) {
        if let Some(link) = multibody.link_mut(link) {
            let data = &mut link.joint.data;
            let motor = data.motor(joint.axis).copied();
            if let Some(motor) = motor {
                data.set_motor_position(joint.axis, target, motor.stiffness, motor.damping);
            }
        }
    }
}

/// One joint's simulated position (the coordinate of its one DoF).
fn position(world: &PhysicsWorld, joint: &SimJoint) -> f64 {
    let index = match joint.axis {
        JointAxis::AngX => 3,
        _ => 0,
    };
    world
        .multibody_joints
        .get(joint.handle)
        .and_then(|(multibody, link)| multibody.link(link))
        .map_or(f64::NAN, |link| link.joint().coords()[index] as f64)
}

impl SimRobot {
    /// Puts the arm at `q` (rad) and the gripper at `opening` (m) at once, motors targeting
    /// them: the start of an episode (robot.md 3.4: settle the multibody, then displace it).
    pub fn set_posture(&self, world: &mut PhysicsWorld, q: &[f64], opening: f64) {
        let Some((multibody, _)) = world.multibody_joints.get_mut(self.arm[0].handle) else {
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
            let Some(link) = world
                .multibody_joints
                .get(joint.handle)
                .and_then(|(m, id)| m.link(id))
            else {
                continue;
            };
            let index = match joint.axis {
                JointAxis::AngX => 3,
                _ => 0,
            };
            let now = link.joint().coords()[index] as f64;
            let dof = link.assembly_id();
            if let Some(slot) = displacement.get_mut(dof) {
                *slot = (goal - now) as f32;
            }
        }
        if let Some((multibody, _)) = world.multibody_joints.get_mut(self.arm[0].handle) {
            multibody.apply_displacements(&displacement);
            multibody.forward_kinematics(&world.bodies, true);
            multibody.update_rigid_bodies(&mut world.bodies, true);
        }
        let targets: Vec<f64> = q.to_vec();
        self.set_arm_motion(world, &targets, &[0.0; 7]);
        self.set_opening_target(world, opening);
    }

    /// Sets the arm's motor targets: positions (rad) and the velocities they move at (rad/s),
    /// so the motors track a moving target without lagging behind it.
    pub fn set_arm_motion(&self, world: &mut PhysicsWorld, q: &[f64], v: &[f64]) {
        for ((joint, &target), &speed) in self.arm.iter().zip(q).zip(v) {
            if let Some((multibody, link)) = world.multibody_joints.get_mut(joint.handle) {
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
        for joint in &self.fingers {
            if let Some((multibody, link)) = world.multibody_joints.get_mut(joint.handle) {
                if let Some(link) = multibody.link_mut(link) {
                    link.joint
                        .data
                        .set_motor_max_force(joint.axis, force.min(joint.effort as f64) as f32);
                }
            }
        }
    }

    /// The finger speeds (m/s, left and right) as simulated.
    pub fn finger_speeds(&self, world: &PhysicsWorld) -> [f64; 2] {
        let speed = |joint: &SimJoint| {
            world
                .multibody_joints
                .get(joint.handle)
                .and_then(|(multibody, id)| {
                    multibody.link(id).map(|link| {
                        multibody
                            .joint_velocity(link)
                            .iter()
                            .next()
                            .copied()
                            .unwrap_or(0.0) as f64
                    })
                })
                .unwrap_or(0.0)
        };
        [speed(&self.fingers[0]), speed(&self.fingers[1])]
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
