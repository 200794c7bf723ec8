//! The robot in a physics world running its skills: each skill is a state machine advanced once
//! per physics step, so a new skill can replace the current one at any step and the arm bends its
//! motion toward the new goal without stopping first.
//!
//! - here: the robot, its commands and its step (motors set from the commanded motion);
//! - `advance.rs`: one step of each skill's phases; `pick.rs`: the pick's own;
//! - `grip.rs`: whether the pads touch a body, and the weld of a grasp;
//! - `reach.rs`: joint goals by IK, and the clearance check of a gripper pose.

use rapier3d::prelude::*;

use crate::error::{RobotError, SkillError};
use crate::ik::{self, IkOptions};
use crate::loader::Description;
use crate::physics::{insert_robot_as, pose_to_rapier, ArmDynamics, Articulation, MotorGains};
use crate::profile::{GraspProfile, GripperProfile, MAX_ARM_JOINTS};
use crate::skills::{ObjectView, Skill, SkillContext, SkillSettings, SkillStatus};
use crate::trajectory::{AxisLimits, JointMotion};
use crate::{Chain, Pose};

mod advance;
mod grip;
mod pick;
mod reach;

/// How much wider than the pads' present opening the fingers may be told to open and still
/// count as closed on a welded grasp, m (the finger motors give about this much under the grip).
const WELD_OPENING_GIVE_M: f64 = 0.001;

/// The natural frequency of a welded grasp in the kinematic fidelity, Hz, and its damping ratio.
/// The multibody arm gives way when the partner pulls the frame it holds (its motors are
/// effort-limited), and then follows the frame; a kinematic palm cannot give way, so a rigid weld
/// would pin the frame between the palm and the hand's joint and the carry would never start.
/// This spring stands in for the arm's compliance: about 3,000 N/m on the 3 kg large frame, so
/// the frame leads the gripper by the few centimetres the following arm lags behind the hand.
const KINEMATIC_WELD_FREQUENCY_HZ: f32 = 5.0;

/// The damping ratio of that spring (critically damped: the frame does not swing on it).
const KINEMATIC_WELD_DAMPING_RATIO: f32 = 1.0;

/// IK iterations for a goal the skill plans and must reach (a pose, the grasp, the drop, the
/// lift): enough to converge from across the workspace.
const IK_ITERATIONS: usize = 300;

/// IK iterations for a short move straight up (rise, retreat, back off): the start is close.
const MOVE_UP_IK_ITERATIONS: usize = 100;

/// IK iterations per physics step while following the partner: the goal moves a little each
/// step, and the last solution is a close start.
const FOLLOW_IK_ITERATIONS: usize = 30;

/// How far short of the open width the pads may be and still count as open for the descent, m.
const OPEN_BEFORE_DESCENT_M: f64 = 0.005;

/// How far short of the open width the pads may be and count as having let go, m.
const OPEN_AFTER_RELEASE_M: f64 = 0.01;

/// Pads closing slower than this share of their free closing speed count as still on the
/// object (soft contacts let them sink slowly into a held bar).
const STILL_CLOSING_SHARE: f64 = 0.1;

/// How close the commanded motion must be to its goal to have arrived, rad (well below the
/// settle tolerance: the commanded motion snaps onto its goal when it gets there).
const COMMAND_ARRIVED_RAD: f64 = 1e-6;

/// Orientation error up to which an IK result that missed its tolerances still counts as
/// reaching the pose, rad (its position error must be within `reach_tolerance_m`).
const REACH_ORIENTATION_TOLERANCE_RAD: f64 = 0.02;

/// The phases the skills move through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Moving,
    Rise,
    Approach,
    Descend,
    Close,
    Lift,
    Transfer,
    Release,
    Retreat,
    AwaitPartner,
    Follow,
    Backoff,
    GoHome,
    Finished,
}

impl Phase {
    fn name(self) -> &'static str {
        match self {
            Phase::Moving => "moving",
            Phase::Rise => "rise",
            Phase::Approach => "approach",
            Phase::Descend => "descend",
            Phase::Close => "close",
            Phase::Lift => "lift",
            Phase::Transfer => "transfer",
            Phase::Release => "release",
            Phase::Retreat => "retreat",
            Phase::AwaitPartner => "await_partner",
            Phase::Follow => "follow",
            Phase::Backoff => "backoff",
            Phase::GoHome => "go_home",
            Phase::Finished => "finished",
        }
    }
}

/// The skill under way and its progress.
#[derive(Debug, Clone)]
struct Active {
    skill: Skill,
    phase: Phase,
    /// Seconds in the current phase.
    phase_time: f64,
    /// The grasp pose the current plan aims at (re-planned when the object moves).
    aim: Option<Pose>,
    /// Consecutive steps the fingers have been still on the object.
    still_steps: u32,
    /// The opening at the previous step, m (how fast the pads still close).
    last_opening: f64,
    /// Times the pick went back up because its object moved under the descending gripper.
    retries: u32,
}

/// A robot (an arm with its gripper, as its profile describes it) in a world, with its skills.
#[derive(Debug, Clone)]
pub struct Robot {
    sim: Articulation,
    /// The gripper's figures and its clearance box, from the profile.
    gripper: GripperProfile,
    grasp: GraspProfile,
    chain: Chain,
    limits: Vec<AxisLimits>,
    base: Pose,
    settings: SkillSettings,
    motion: JointMotion,
    goal: Vec<f64>,
    opening: f64,
    /// The opening the finger motors are given: it follows `opening` at the fingers' speed, since
    /// rapier would snap the pads shut fast enough to tunnel into a thin bar.
    opening_command: f64,
    opening_rate: f64,
    active: Option<Active>,
    status: SkillStatus,
    held: Option<RigidBodyHandle>,
    /// Seconds the held body has been out of touch with a pad.
    untouched: f64,
    /// The fixed joint holding the grasped body to the gripper (`weld_grasp`).
    weld: Option<ImpulseJointHandle>,
    /// The body a grasp is welded to: the gripper's body link.
    palm: Option<RigidBodyHandle>,
    /// The colliders of each finger link.
    pads: Vec<Vec<ColliderHandle>>,
    bodies: Vec<RigidBodyHandle>,
    dt: f64,
}

impl Robot {
    /// Inserts the robot with its base at `base` (world frame), in its home posture with the
    /// gripper open, in the fidelity `dynamics`; `dt` is the physics step the skills are
    /// advanced at.
    pub fn new(
        robot: &Description,
        world: &mut PhysicsWorld,
        base: Pose,
        gains: MotorGains,
        settings: SkillSettings,
        dt: f64,
        dynamics: ArmDynamics,
    ) -> Result<Self, RobotError> {
        let profile = &robot.profile;
        let problems = settings.problems_for(&profile.gripper);
        if !problems.is_empty() {
            return Err(RobotError::Settings { problems });
        }
        let chain = robot.tool_chain()?;
        // The settings kept hold the home in effect, so every skill finds it there.
        let mut settings = settings;
        if settings.home.is_empty() {
            settings.home = profile.arm.home.clone();
        }
        let home = settings.home.clone();
        if home.len() != chain.dof() {
            return Err(RobotError::Settings {
                problems: vec![format!(
                    "skills.home has {} angles for an arm of {} joints",
                    home.len(),
                    chain.dof()
                )],
            });
        }
        let limits: Vec<AxisLimits> = chain
            .limits()
            .iter()
            .zip(profile.arm.accelerations.iter().copied())
            .map(|(l, a)| AxisLimits::new(l, a))
            .collect();
        let mut sim = insert_robot_as(robot, world, pose_to_rapier(&base), gains, dynamics)?;
        // The opening changes at a prismatic driver's URDF velocity, else (no limit, or a
        // revolute driver whose limit is in rad/s) at the profile's finger speed.
        let opening_rate = robot
            .model
            .joint(&profile.gripper.driver)
            .filter(|j| j.kind == crate::model::JointKind::Prismatic)
            .and_then(|j| j.limits)
            .map_or(profile.gripper.finger_speed_m_s, |l| l.velocity);
        sim.set_posture(world, &home, settings.open_width_m);
        let pads = profile
            .gripper
            .finger_links
            .iter()
            .map(|name| {
                sim.link(name)
                    .map(|h| world.bodies[h].colliders().to_vec())
                    .unwrap_or_default()
            })
            .collect();
        let bodies = sim.links.iter().map(|(_, h)| *h).collect();
        let palm = sim.link(&profile.gripper.body_link);
        let mut robot = Self {
            gripper: profile.gripper.clone(),
            grasp: profile.grasp.clone(),
            chain,
            limits,
            base,
            motion: JointMotion::at_rest(&home),
            goal: home.clone(),
            opening: settings.open_width_m,
            opening_command: settings.open_width_m,
            opening_rate,
            settings,
            active: None,
            status: SkillStatus::Idle,
            held: None,
            untouched: 0.0,
            weld: None,
            palm,
            pads,
            bodies,
            sim,
            dt,
        };
        robot.apply(world);
        Ok(robot)
    }

    /// Replaces whatever the robot is doing with `skill`, from this step on.
    pub fn command(&mut self, skill: Skill) {
        let phase = match skill {
            Skill::Home => Phase::GoHome,
            Skill::MoveTo(_) => Phase::Moving,
            Skill::Pick(_) => Phase::Approach,
            Skill::Place { .. } => Phase::Transfer,
            Skill::HoldWith(_) => Phase::AwaitPartner,
            Skill::Withdraw => Phase::Backoff,
        };
        self.active = Some(Active {
            skill,
            phase,
            phase_time: 0.0,
            aim: None,
            still_steps: 0,
            last_opening: f64::NAN,
            retries: 0,
        });
        self.status = SkillStatus::Running(phase.name());
    }

    /// The skill given last, if any.
    pub fn skill(&self) -> Option<&Skill> {
        self.active.as_ref().map(|a| &a.skill)
    }

    /// How the current skill is doing.
    pub fn status(&self) -> &SkillStatus {
        &self.status
    }

    /// The body the gripper holds (both pads on it), as of the last step.
    pub fn held(&self) -> Option<RigidBodyHandle> {
        self.held
    }

    /// The inserted robot's handles.
    pub fn sim(&self) -> &Articulation {
        &self.sim
    }

    /// Every body of the robot.
    pub fn bodies(&self) -> &[RigidBodyHandle] {
        &self.bodies
    }

    /// The skill settings.
    pub fn settings(&self) -> &SkillSettings {
        &self.settings
    }

    /// The home posture (the skill settings', else the robot profile's).
    pub fn home(&self) -> &[f64] {
        &self.settings.home
    }

    /// The base pose in the world.
    pub fn base(&self) -> &Pose {
        &self.base
    }

    /// The commanded joint motion (targets and velocities).
    pub fn motion(&self) -> &JointMotion {
        &self.motion
    }

    /// The tool-centre pose in the world at the simulated joint angles.
    pub fn tcp(&self, world: &PhysicsWorld) -> Pose {
        let mut buffer = [0.0; MAX_ARM_JOINTS];
        let n = self.sim.read_arm_positions(world, &mut buffer);
        self.base
            * self
                .chain
                .forward(&buffer[..n])
                .unwrap_or_else(|_| Pose::identity())
    }

    /// The gripper opening as simulated, m.
    pub fn opening(&self, world: &PhysicsWorld) -> f64 {
        let [l, r] = self.sim.finger_positions(world);
        l + r
    }

    /// Advances the current skill by one physics step and sets the motors; call before the
    /// world steps. `context` tells the skill where its object, the container and the partner are.
    pub fn step(&mut self, world: &mut PhysicsWorld, context: &SkillContext) -> &SkillStatus {
        if let Some(held) = self.held.filter(|_| self.weld.is_none()) {
            // Contacts flicker for a step now and then; a grip is lost only when it stays lost.
            if self.pads_touch(world, held) {
                self.untouched = 0.0;
            } else {
                self.untouched += self.dt;
                if self.untouched >= self.settings.grip_lost_s {
                    self.held = None;
                    self.untouched = 0.0;
                }
            }
        }
        if let Some(mut active) = self.active.take() {
            active.phase_time += self.dt;
            let outcome = self.advance(world, context, &mut active);
            self.status = match outcome {
                Ok(true) => {
                    active.phase = Phase::Finished;
                    SkillStatus::Done
                }
                // A finished or failed skill keeps its outcome until the next command.
                Ok(false) if active.phase == Phase::Finished => self.status.clone(),
                Ok(false) => {
                    if active.phase_time > self.settings.phase_timeout_s {
                        self.stop_here();
                        let timeout = SkillError::PhaseTimeout {
                            skill: active.skill.name(),
                            phase: active.phase.name(),
                            timeout_s: self.settings.phase_timeout_s,
                        };
                        SkillStatus::Failed(timeout.to_string())
                    } else {
                        SkillStatus::Running(active.phase.name())
                    }
                }
                Err(reason) => {
                    self.stop_here();
                    active.phase = Phase::Finished;
                    SkillStatus::Failed(reason.to_string())
                }
            };
            // A failed or finished skill holds its last goal until the next command.
            if matches!(self.status, SkillStatus::Failed(_)) {
                active.phase = Phase::Finished;
            }
            self.active = Some(active);
        }
        // Carrying with the partner, the arm keeps up with the human at its full speed.
        let following = self
            .active
            .as_ref()
            .is_some_and(|a| a.phase == Phase::Follow);
        let speed = if following {
            self.settings.follow_speed
        } else {
            self.settings.speed
        };
        self.update_weld(world);
        self.motion.step(&self.goal, &self.limits, speed, self.dt);
        let most = self.opening_rate * self.dt;
        self.opening_command += (self.opening - self.opening_command).clamp(-most, most);
        self.apply(world);
        &self.status
    }

    /// Sets the motors to the commanded motion and opening.
    fn apply(&mut self, world: &mut PhysicsWorld) {
        self.sim
            .set_arm_motion(world, &self.motion.q, &self.motion.v);
        self.sim.set_opening_target(world, self.opening_command);
        self.sim.set_grip_force(
            world,
            self.settings.grip_force_n.min(self.gripper.max_force_n),
        );
    }

    /// Freezes the goal where the commanded motion is now.
    fn stop_here(&mut self) {
        self.goal = self.motion.q.clone();
    }
}
