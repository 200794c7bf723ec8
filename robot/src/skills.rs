//! The robot's skills as data: what can be asked of it, what the world must tell it each step,
//! how a skill is doing, and the settings of every skill (heights, widths, speeds, timeouts).

use rapier3d::prelude::RigidBodyHandle;
use serde::{Deserialize, Serialize};

use crate::Pose;

/// What the robot can be asked to do. A new skill may be given at any physics step; it starts
/// from wherever the arm is and however fast it moves.
#[derive(Debug, Clone, PartialEq)]
pub enum Skill {
    /// Open the gripper and go to the home posture.
    Home,
    /// Bring the tool centre to a pose (world frame).
    MoveTo(Pose),
    /// Grasp object k by its grasp pose; a small frame is lifted, a large one is held where it
    /// lies until a partner holds it too.
    Pick(usize),
    /// Carry what the gripper holds over a container (the scene's index; the scene supplies its
    /// drop pose) and let it go.
    Place {
        /// The container.
        container: usize,
    },
    /// Carry object k together with the partner, following the partner's hand, and let go when
    /// the partner does.
    HoldWith(usize),
    /// Abandon the current action: open, back off upward, go home.
    Withdraw,
}

impl Skill {
    /// The object the skill concerns, if any.
    pub fn object(&self) -> Option<usize> {
        match self {
            Skill::Pick(k) | Skill::HoldWith(k) => Some(*k),
            _ => None,
        }
    }

    /// A short name for reports.
    pub fn name(&self) -> &'static str {
        match self {
            Skill::Home => "home",
            Skill::MoveTo(_) => "move_to",
            Skill::Pick(_) => "pick",
            Skill::Place { .. } => "place",
            Skill::HoldWith(_) => "hold_with",
            Skill::Withdraw => "withdraw",
        }
    }
}

/// The object a skill concerns, as the world sees it this step.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectView {
    /// Where the tool centre must be to grasp it (world frame), tool pointing down.
    pub grasp: Pose,
    /// Its body, to tell a grasp of it from touching something else.
    pub body: RigidBodyHandle,
    /// Whether one partner alone may not lift it (a large frame).
    pub needs_partner: bool,
    /// Whether the partner holds it now.
    pub partner_holds: bool,
}

/// What the robot is told about the world each step (poses in the world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct SkillContext {
    /// The current skill's object, if it has one and it is still there.
    pub object: Option<ObjectView>,
    /// Tool pose over the container at which a held frame is let go.
    pub drop: Pose,
    /// The partner's hand pose, when it is in the scene.
    pub partner: Option<Pose>,
}

/// How the current skill is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum SkillStatus {
    /// No skill given yet (or the last one was cleared).
    Idle,
    /// Under way, in the named phase.
    Running(&'static str),
    /// Finished as asked.
    Done,
    /// Could not be done; the reason names the pose, object or limit.
    Failed(String),
}

/// The settings of every skill; defaults suit the packaging scene at 240 Hz.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SkillSettings {
    /// Fraction (0..1] of the joint velocity and acceleration limits used by every motion.
    pub speed: f64,
    /// Fraction of the limits used while carrying with the partner (the human sets the pace;
    /// below 1 because the motors overshoot a commanded speed by a few per cent).
    pub follow_speed: f64,
    /// Home posture, rad, one angle per arm joint: tool down, clear of the table (empty: the
    /// robot profile's `arm.home`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub home: Vec<f64>,
    /// Height of the pre-grasp pose above the grasp pose, m.
    pub approach_height_m: f64,
    /// Height a small frame is lifted after the grasp, m (high enough to carry it over a hand
    /// hovering above the table).
    pub lift_height_m: f64,
    /// Height the tool backs off after letting go or withdrawing, m.
    pub retreat_height_m: f64,
    /// Opening before a grasp, m between the pads.
    pub open_width_m: f64,
    /// Grip force, N (at most the gripper profile's max_force_n).
    pub grip_force_n: f64,
    /// Opening below which a closing gripper has missed (it holds nothing), m.
    pub closed_on_nothing_m: f64,
    /// Seconds both pads must stay on the object, barely moving, before a grasp counts.
    pub grasp_settle_s: f64,
    /// Seconds both pads must be off a held object before the grip counts as lost.
    pub grip_lost_s: f64,
    /// Hold a grasped object with a fixed joint to the gripper while the fingers stay closed:
    /// friction alone holds only at 240 Hz x 8 (docs/method.md, Robot 3.6), and at the scene's
    /// cheaper step frames slide out of the pads. The pads must still close on the object for a
    /// grasp to count.
    pub weld_grasp: bool,
    /// Seconds a closing gripper may take.
    pub close_timeout_s: f64,
    /// Seconds to wait for the partner before a joint carry fails.
    pub partner_timeout_s: f64,
    /// Distance the object may move before the approach is re-planned, m.
    pub replan_distance_m: f64,
    /// A pick that starts with the tool more than this below its approach pose first rises
    /// straight up to it, m: a move across at table height sweeps the frames lying there.
    pub rise_below_m: f64,
    /// Times a pick goes back up to its approach pose because the object moved under the
    /// descending gripper, before it fails (chasing a pushed frame at table height drags it).
    pub descend_retries: u32,
    /// Position error of an IK solution above which a pose counts as unreachable, m.
    pub reach_tolerance_m: f64,
    /// How close (rad) the simulated joints must be to a goal before the next phase starts.
    pub settle_tolerance_rad: f64,
    /// Seconds a phase may take before the skill fails (a blocked arm).
    pub phase_timeout_s: f64,
}

impl Default for SkillSettings {
    fn default() -> Self {
        Self {
            speed: 0.5,
            follow_speed: 0.9,
            home: Vec::new(),
            approach_height_m: 0.10,
            lift_height_m: 0.25,
            retreat_height_m: 0.10,
            open_width_m: 0.08,
            grip_force_n: 40.0,
            closed_on_nothing_m: 0.004,
            grasp_settle_s: 0.1,
            grip_lost_s: 0.05,
            weld_grasp: true,
            close_timeout_s: 1.5,
            partner_timeout_s: 10.0,
            replan_distance_m: 0.01,
            rise_below_m: 0.02,
            descend_retries: 2,
            reach_tolerance_m: 0.005,
            settle_tolerance_rad: 0.02,
            phase_timeout_s: 8.0,
        }
    }
}

impl SkillSettings {
    /// Every problem with the settings for a robot with `gripper` (empty when they are usable).
    pub fn problems_for(&self, gripper: &crate::profile::GripperProfile) -> Vec<String> {
        let mut problems = self.problems();
        if self.open_width_m > gripper.max_opening_m {
            problems.push(format!(
                "skills.open_width_m {} exceeds the gripper's largest opening, {} m",
                self.open_width_m, gripper.max_opening_m
            ));
        }
        if self.grip_force_n > gripper.max_force_n {
            problems.push(format!(
                "skills.grip_force_n {} exceeds the gripper's largest force, {} N",
                self.grip_force_n, gripper.max_force_n
            ));
        }
        problems
    }

    /// Every problem with the settings that needs no robot (empty when they are usable).
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        let mut positive = |name: &str, value: f64| {
            if !(value.is_finite() && value > 0.0) {
                problems.push(format!(
                    "skills.{name} must be a positive number, not {value}"
                ));
            }
        };
        positive("speed", self.speed);
        positive("follow_speed", self.follow_speed);
        positive("approach_height_m", self.approach_height_m);
        positive("lift_height_m", self.lift_height_m);
        positive("retreat_height_m", self.retreat_height_m);
        positive("open_width_m", self.open_width_m);
        positive("grip_force_n", self.grip_force_n);
        positive("close_timeout_s", self.close_timeout_s);
        positive("grasp_settle_s", self.grasp_settle_s);
        positive("grip_lost_s", self.grip_lost_s);
        positive("partner_timeout_s", self.partner_timeout_s);
        positive("replan_distance_m", self.replan_distance_m);
        positive("rise_below_m", self.rise_below_m);
        positive("reach_tolerance_m", self.reach_tolerance_m);
        positive("settle_tolerance_rad", self.settle_tolerance_rad);
        positive("phase_timeout_s", self.phase_timeout_s);
        for (name, value) in [("speed", self.speed), ("follow_speed", self.follow_speed)] {
            if value > 1.0 {
                problems.push(format!("skills.{name} must be at most 1, not {value}"));
            }
        }
        if self.home.iter().any(|q| !q.is_finite()) {
            problems.push("skills.home must be finite angles".to_string());
        }
        problems
    }
}
