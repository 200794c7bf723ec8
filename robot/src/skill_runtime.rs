//! The robot in a physics world running its skills: each skill is a state machine advanced once
//! per physics step, so a new skill can replace the current one at any step and the arm bends its
//! motion toward the new goal without stopping first.

use rapier3d::prelude::*;

use crate::error::{RobotError, SkillError};
use crate::ik::{self, IkOptions};
use crate::loader::LoadedRobot;
use crate::physics::{insert_robot_as, pose_to_rapier, ArmDynamics, MotorGains, SimRobot};
use crate::profile::{GraspProfile, GripperProfile, MAX_ARM_JOINTS};
use crate::skills::{ObjectView, Skill, SkillContext, SkillSettings, SkillStatus};
use crate::trajectory::{AxisLimits, JointMotion};
use crate::{Chain, Pose};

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
    sim: SimRobot,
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
        robot: &LoadedRobot,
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
    pub fn sim(&self) -> &SimRobot {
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

    /// Whether both pads touch `body` now.
    pub fn pads_touch(&self, world: &PhysicsWorld, body: RigidBodyHandle) -> bool {
        self.pads.iter().all(|pad| {
            pad.iter().any(|&c| {
                world.narrow_phase.contact_pairs_with(c).any(|pair| {
                    let other = if pair.collider1 == c {
                        pair.collider2
                    } else {
                        pair.collider1
                    };
                    pair.has_any_active_contact()
                        && world.colliders.get(other).and_then(|o| o.parent()) == Some(body)
                })
            })
        })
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

    /// Welds a held body to the gripper while the fingers are told to stay closed on it, and
    /// lets it go the moment they are told to open (or the grip is gone).
    fn update_weld(&mut self, world: &mut PhysicsWorld) {
        // "Closed": the pads are not told to open wider than they are (holding where they
        // closed counts), give or take the motors' give; only asked while something is held.
        let wanted = match (self.held, self.palm) {
            (Some(body), Some(palm))
                if self.settings.weld_grasp
                    && self.opening <= self.opening(world) + WELD_OPENING_GIVE_M =>
            {
                Some((body, palm))
            }
            _ => None,
        };
        match (wanted, self.weld) {
            (Some((body, palm)), None) => {
                let (Some(p), Some(b)) = (world.bodies.get(palm), world.bodies.get(body)) else {
                    return;
                };
                // Joined at the current relative pose, so nothing jumps.
                let relative = p.position().inv_mul(b.position());
                let mut joint = FixedJointBuilder::new()
                    .local_frame1(relative)
                    .local_frame2(Pose3::IDENTITY)
                    .contacts_enabled(false);
                if self.sim.dynamics() == ArmDynamics::Kinematic {
                    joint = joint.softness(SpringCoefficients::new(
                        KINEMATIC_WELD_FREQUENCY_HZ,
                        KINEMATIC_WELD_DAMPING_RATIO,
                    ));
                }
                self.weld = Some(world.insert_impulse_joint(palm, body, joint));
            }
            (None, Some(joint)) => {
                world.remove_impulse_joint(joint);
                self.weld = None;
                self.untouched = 0.0;
            }
            _ => {}
        }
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

    /// One step of the active skill: Ok(true) when it has just finished.
    fn advance(
        &mut self,
        world: &PhysicsWorld,
        context: &SkillContext,
        active: &mut Active,
    ) -> Result<bool, SkillError> {
        let s = self.settings.clone();
        let next = |active: &mut Active, phase: Phase| {
            active.phase = phase;
            active.phase_time = 0.0;
            active.still_steps = 0;
        };
        match (active.skill.clone(), active.phase) {
            (_, Phase::Finished) => Ok(false),
            (Skill::Home, Phase::GoHome) | (Skill::Withdraw, Phase::GoHome) => {
                self.opening = s.open_width_m;
                self.goal = s.home.clone();
                Ok(self.settled(world))
            }
            (Skill::MoveTo(pose), Phase::Moving) => {
                if active.aim.is_none() {
                    self.check_free(world, &pose)?;
                    self.goal = self.solve(&pose, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(pose);
                }
                Ok(self.settled(world))
            }
            (Skill::Pick(k), phase) => {
                let object = context.object.clone().ok_or(SkillError::ObjectMissing {
                    skill: "pick",
                    object: k,
                })?;
                self.pick(world, k, &object, active, phase, &s, next)
            }
            (Skill::Place { .. }, Phase::Transfer) => {
                if self.held.is_none() {
                    return Err(SkillError::HoldsNothing);
                }
                if active.aim.is_none() {
                    self.goal = self.solve(&context.drop, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(context.drop);
                }
                if self.settled(world) {
                    next(active, Phase::Release);
                }
                Ok(false)
            }
            (Skill::Place { .. }, Phase::Release) | (Skill::HoldWith(_), Phase::Release) => {
                self.opening = s.open_width_m;
                if self.opening(world) >= s.open_width_m - OPEN_AFTER_RELEASE_M {
                    self.held = None;
                    // Out over the walls whatever the height it let go at (a frame carried with
                    // the partner is set down low in the container): the next move goes across.
                    let tcp = self.tcp(world);
                    let lift = s.retreat_height_m
                        + (context.drop.translation.z - tcp.translation.z).max(0.0);
                    let up = raised(&tcp, lift);
                    self.goal = self.solve_near(&up, MOVE_UP_IK_ITERATIONS);
                    next(active, Phase::Retreat);
                }
                Ok(false)
            }
            (_, Phase::Retreat) => Ok(self.settled(world)),
            (Skill::HoldWith(k), Phase::AwaitPartner) => {
                let object = context.object.clone().ok_or(SkillError::ObjectMissing {
                    skill: "hold_with",
                    object: k,
                })?;
                if self.held != Some(object.body) {
                    return Err(SkillError::NotHeld { object: k });
                }
                if active.phase_time > s.partner_timeout_s {
                    return Err(SkillError::PartnerTimeout {
                        object: k,
                        timeout_s: s.partner_timeout_s,
                    });
                }
                if object.partner_holds {
                    self.opening = 0.0;
                    next(active, Phase::Follow);
                    active.aim = None;
                } else {
                    // Squeezing a frame that lies on the table for long lets the contact
                    // correction work its bar up between the pads: hold the pads where they
                    // closed instead of pressing on.
                    if active.last_opening.is_nan() {
                        active.last_opening = self.opening(world);
                    }
                    self.opening = active.last_opening;
                }
                Ok(false)
            }
            (Skill::HoldWith(k), Phase::Follow) => {
                let object = context.object.clone();
                let partner_holds = object.as_ref().is_some_and(|o| o.partner_holds);
                if !partner_holds {
                    next(active, Phase::Release);
                    return Ok(false);
                }
                if self.held.is_none() {
                    return Err(SkillError::LostGrip { object: k });
                }
                // The partner moves the frame; the gripper goes where its grasp now is (the
                // hand's pose plus a fixed offset would ignore the frame turning in the grip,
                // and the disagreement would be fought out through the pads).
                if let Some(object) = object {
                    // Keep the heading the carry started with: the partner does not turn the
                    // frame, and following a turn the arm itself caused would only feed it.
                    let heading = active.aim.get_or_insert(object.grasp).rotation;
                    let target = Pose::from_parts(object.grasp.translation, heading);
                    self.goal = self.solve_near(&target, FOLLOW_IK_ITERATIONS);
                }
                // Following lasts as long as the partner carries: no phase timeout.
                active.phase_time = 0.0;
                Ok(false)
            }
            (Skill::Withdraw, Phase::Backoff) => {
                self.opening = s.open_width_m;
                if active.aim.is_none() {
                    let up = raised(&self.tcp(world), s.retreat_height_m);
                    self.goal = self.solve_near(&up, MOVE_UP_IK_ITERATIONS);
                    active.aim = Some(up);
                }
                if self.settled(world) {
                    next(active, Phase::GoHome);
                }
                Ok(false)
            }
            (skill, phase) => Err(SkillError::NoPhase {
                skill: skill.name(),
                phase: phase.name(),
            }),
        }
    }

    /// The pick state machine: approach over the grasp, descend, close until both pads are on
    /// the object, then lift a small frame or hold a large one where it lies.
    #[allow(clippy::too_many_arguments)]
    fn pick(
        &mut self,
        world: &PhysicsWorld,
        k: usize,
        object: &ObjectView,
        active: &mut Active,
        phase: Phase,
        s: &SkillSettings,
        next: impl Fn(&mut Active, Phase),
    ) -> Result<bool, SkillError> {
        let moved = active.aim.is_none_or(|aim| {
            (aim.translation.vector - object.grasp.translation.vector).norm() > s.replan_distance_m
        });
        match phase {
            Phase::Rise => {
                // The aim stays unset, so the approach plans afresh from up here.
                if self.settled(world) {
                    next(active, Phase::Approach);
                }
                Ok(false)
            }
            Phase::Approach => {
                self.opening = s.open_width_m;
                if moved {
                    let above = raised(&object.grasp, s.approach_height_m);
                    let tcp = self.tcp(world);
                    let below = above.translation.z - tcp.translation.z;
                    if below > s.rise_below_m {
                        // Straight up first: the way across starts clear of every frame.
                        self.goal = self.solve_near(&raised(&tcp, below), MOVE_UP_IK_ITERATIONS);
                        next(active, Phase::Rise);
                        active.aim = None;
                        return Ok(false);
                    }
                    self.check_free(world, &above)?;
                    self.goal = self.solve(&above, &self.motion.q.clone(), IK_ITERATIONS)?;
                    // The grasp itself must be reachable too, or the approach is pointless.
                    self.solve(&object.grasp, &self.goal.clone(), IK_ITERATIONS)?;
                    active.aim = Some(object.grasp);
                }
                if self.settled(world)
                    && self.opening(world) >= s.open_width_m - OPEN_BEFORE_DESCENT_M
                {
                    next(active, Phase::Descend);
                    active.aim = None;
                }
                Ok(false)
            }
            Phase::Descend => {
                if active.aim.is_none() {
                    self.goal = self.solve(&object.grasp, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(object.grasp);
                } else if moved {
                    // The pads met the frame and push it: back up and come down on it afresh.
                    active.retries += 1;
                    if active.retries > s.descend_retries {
                        return Err(SkillError::MovedUnderGripper {
                            object: k,
                            retries: active.retries,
                        });
                    }
                    next(active, Phase::Approach);
                    active.aim = None;
                    return Ok(false);
                }
                if self.settled(world) {
                    next(active, Phase::Close);
                }
                Ok(false)
            }
            Phase::Close => {
                self.opening = 0.0;
                let opening = self.opening(world);
                if opening < s.closed_on_nothing_m {
                    return Err(SkillError::ClosedOnNothing { object: k });
                }
                if active.phase_time > s.close_timeout_s {
                    return Err(SkillError::NoGrasp {
                        object: k,
                        timeout_s: s.close_timeout_s,
                    });
                }
                // The pads sink slowly into a held bar (soft contacts), so "still" means
                // closing far slower than the free closing speed, not stopped.
                let rate = (opening - active.last_opening).abs() / self.dt;
                active.last_opening = opening;
                let still = rate < STILL_CLOSING_SHARE * self.opening_rate;
                if self.pads_touch(world, object.body) && still {
                    active.still_steps += 1;
                } else {
                    active.still_steps = 0;
                }
                if active.still_steps as f64 * self.dt >= s.grasp_settle_s {
                    self.held = Some(object.body);
                    if object.needs_partner {
                        // A large frame stays where it lies until the partner holds it too.
                        return Ok(true);
                    }
                    let aim = active.aim.unwrap_or(object.grasp);
                    self.goal = self.solve_near(&raised(&aim, s.lift_height_m), IK_ITERATIONS);
                    next(active, Phase::Lift);
                }
                Ok(false)
            }
            Phase::Lift => {
                if self.held != Some(object.body) {
                    return Err(SkillError::Dropped { object: k });
                }
                Ok(self.settled(world))
            }
            other => Err(SkillError::NoPhase {
                skill: "pick",
                phase: other.name(),
            }),
        }
    }

    /// Whether the commanded motion has reached its goal and the simulated joints have followed.
    fn settled(&self, world: &PhysicsWorld) -> bool {
        if !self.motion.has_arrived(&self.goal, COMMAND_ARRIVED_RAD) {
            return false;
        }
        let mut buffer = [0.0; MAX_ARM_JOINTS];
        let n = self.sim.read_arm_positions(world, &mut buffer);
        buffer[..n]
            .iter()
            .zip(&self.goal)
            .all(|(a, b)| (a - b).abs() <= self.settings.settle_tolerance_rad)
    }

    /// Joint angles that put the tool at `target` (world frame), or why not.
    fn solve(
        &self,
        target: &Pose,
        seed: &[f64],
        iterations: usize,
    ) -> Result<Vec<f64>, SkillError> {
        let local = self.base.inverse() * target;
        let options = IkOptions {
            max_iterations: iterations,
            rest_posture: Some(self.settings.home.clone()),
            ..IkOptions::default()
        };
        let p = target.translation.vector;
        let attempt = |seed: &[f64]| match ik::solve(&self.chain, &local, seed, &options) {
            Ok(solution) => Ok(solution.q),
            Err(crate::IkError::NotConverged { best })
                if best.position_error <= self.settings.reach_tolerance_m
                    && best.orientation_error <= REACH_ORIENTATION_TOLERANCE_RAD =>
            {
                Ok(best.q)
            }
            Err(e) => Err(e),
        };
        // From an arm bent far from home the solver can settle in a local minimum tens of
        // centimetres off a pose that is well within reach; a second start from the home
        // posture (the planner then moves the arm over in joint space) finds it.
        let home = &self.settings.home[..];
        attempt(seed)
            .or_else(|first| {
                if seed == home {
                    Err(first)
                } else {
                    attempt(home).map_err(|_| first)
                }
            })
            .map_err(|source| SkillError::OutOfReach {
                position: [p.x, p.y, p.z],
                source: Box::new(source),
            })
    }

    /// The best joint angles toward `target` from the current goal; used while moving with an
    /// object, where stopping on a failed solve would be worse than getting close.
    fn solve_near(&self, target: &Pose, iterations: usize) -> Vec<f64> {
        let local = self.base.inverse() * target;
        let options = IkOptions {
            max_iterations: iterations,
            rest_posture: Some(self.settings.home.clone()),
            ..IkOptions::default()
        };
        match ik::solve(&self.chain, &local, &self.goal, &options) {
            Ok(solution) => solution.q,
            Err(crate::IkError::NotConverged { best }) => best.q,
            Err(_) => self.goal.clone(),
        }
    }

    /// Fails if the gripper at tool pose `tcp` would overlap a fixed part of the scene (table,
    /// container, pedestal): such a request is refused before the arm moves.
    fn check_free(&self, world: &PhysicsWorld, tcp: &Pose) -> Result<(), SkillError> {
        // The gripper's body and the open pads as one box (the profile's grasp box).
        let half = Vector::new(
            self.grasp.box_half_x_m as f32,
            0.5 * self.gripper.max_opening_m as f32,
            self.grasp.box_half_z_m as f32,
        );
        let shape = Cuboid::new(half);
        let centre = tcp * nalgebra::Translation3::new(0.0, 0.0, self.grasp.box_centre_z_m);
        let own = &self.bodies;
        let predicate =
            |_: ColliderHandle, c: &Collider| c.parent().is_none_or(|p| !own.contains(&p));
        let filter = QueryFilter::only_fixed().predicate(&predicate);
        let hit = world
            .intersect_shape(pose_to_rapier(&centre), &shape, filter)
            .next()
            .map(|(handle, _)| handle);
        match hit {
            Some(handle) => {
                let p = tcp.translation.vector;
                Err(SkillError::IntoFixedPart {
                    position: [p.x, p.y, p.z],
                    collider: handle.into_raw_parts(),
                })
            }
            None => Ok(()),
        }
    }
}

/// `pose` moved up by `height` along the world z axis.
fn raised(pose: &Pose, height: f64) -> Pose {
    nalgebra::Translation3::new(0.0, 0.0, height) * pose
}
