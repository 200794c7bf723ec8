//! Errors of reading a robot description, of solving kinematics and of running a skill.

use std::path::PathBuf;

/// What can go wrong reading a URDF into a [`crate::UrdfModel`] or using its chains.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// Skill or motion settings are unusable.
    #[error("robot settings: {}", problems.join("; "))]
    Settings {
        /// Every problem found, each naming its setting.
        problems: Vec<String>,
    },
    /// The URDF file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file asked for.
        file: PathBuf,
        /// Why reading failed.
        source: std::io::Error,
    },
    /// The text is not XML or not a URDF urdf-rs understands.
    #[error("{file}: not a valid URDF: {source}")]
    Parse {
        /// The file (or source name) the text came from.
        file: String,
        /// What urdf-rs found wrong.
        source: crate::urdf_rs::UrdfError,
    },
    /// An element parsed but its content is unusable (a missing limit, NaN, a dangling link, ...).
    #[error("{file}: {element}: {problem}")]
    Invalid {
        /// The file (or source name).
        file: String,
        /// The element, e.g. "joint `iiwa_joint_3` <limit>".
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A link name asked for is not in the model.
    #[error("{file}: no link named `{link}`")]
    UnknownLink {
        /// The file (or source name).
        file: String,
        /// The name asked for.
        link: String,
    },
    /// A joint name asked for is not in the model.
    #[error("{file}: no joint named `{joint}`")]
    UnknownJoint {
        /// The file (or source name).
        file: String,
        /// The name asked for.
        joint: String,
    },
    /// The tip of a requested chain does not hang below its base.
    #[error("{file}: link `{tip}` is not below link `{base}`, so there is no chain between them")]
    NotAChain {
        /// The file (or source name).
        file: String,
        /// The requested base link.
        base: String,
        /// The requested tip link.
        tip: String,
    },
    /// A joint-position vector of the wrong length was given to a chain.
    #[error("chain `{base}` -> `{tip}` has {expected} joints, got {got} positions")]
    JointCount {
        /// The chain's base link.
        base: String,
        /// The chain's tip link.
        tip: String,
        /// The chain's number of moving joints.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A joint position given to a chain is NaN or infinite.
    #[error("joint `{joint}`: position {value} is not finite")]
    NotFinite {
        /// The joint.
        joint: String,
        /// The value given.
        value: f64,
    },
}

/// Why inverse kinematics gave no solution.
#[derive(Debug, thiserror::Error)]
pub enum IkError {
    /// The inputs were unusable (wrong seed length, NaN, ...).
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The target pose contains NaN or infinite numbers.
    #[error("IK target pose is not finite")]
    TargetNotFinite,
    /// The iterations ended without meeting the tolerances; the closest configuration is kept.
    #[error(
        "IK did not converge in {} iterations: position error {:.4} m, orientation error {:.4} rad",
        best.iterations, best.position_error, best.orientation_error
    )]
    NotConverged {
        /// The closest configuration found (within the joint limits).
        best: crate::IkSolution,
    },
}

/// Why a skill failed; the robot reports it as [`crate::SkillStatus::Failed`] with this text.
#[derive(Debug, thiserror::Error)]
pub enum SkillError {
    /// The skill's object is not in the scene any more (packed, fallen, or never there).
    #[error("{skill}: object {object} is not there")]
    ObjectMissing {
        /// The skill's name.
        skill: &'static str,
        /// The object asked for.
        object: usize,
    },
    /// `place` was asked with nothing in the gripper.
    #[error("place: the gripper holds nothing")]
    HoldsNothing,
    /// `hold_with` was asked for an object the gripper does not hold.
    #[error("hold_with: the gripper does not hold object {object}")]
    NotHeld {
        /// The object.
        object: usize,
    },
    /// The partner did not take the object in time.
    #[error("hold_with: the partner did not take object {object} within {timeout_s} s")]
    PartnerTimeout {
        /// The object.
        object: usize,
        /// The time allowed, s.
        timeout_s: f64,
    },
    /// The grip on the object carried with the partner was lost.
    #[error("hold_with: lost the grip on object {object}")]
    LostGrip {
        /// The object.
        object: usize,
    },
    /// The object kept moving under the descending gripper.
    #[error("pick: object {object} moved under the gripper {retries} times")]
    MovedUnderGripper {
        /// The object.
        object: usize,
        /// Times the pick went back up.
        retries: u32,
    },
    /// The fingers closed without an object between them.
    #[error("pick: the gripper closed on nothing at object {object}")]
    ClosedOnNothing {
        /// The object.
        object: usize,
    },
    /// The pads did not settle on the object in time.
    #[error("pick: no grasp of object {object} within {timeout_s} s")]
    NoGrasp {
        /// The object.
        object: usize,
        /// The time allowed, s.
        timeout_s: f64,
    },
    /// The object slipped out while it was lifted.
    #[error("pick: dropped object {object} while lifting")]
    Dropped {
        /// The object.
        object: usize,
    },
    /// A phase took longer than the phase timeout (a blocked arm).
    #[error("{skill}: phase {phase} took over {timeout_s} s")]
    PhaseTimeout {
        /// The skill's name.
        skill: &'static str,
        /// The phase's name.
        phase: &'static str,
        /// The time allowed, s.
        timeout_s: f64,
    },
    /// The skill reached a phase it has no step for (a bug in the state machine).
    #[error("{skill}: no phase {phase} (internal state error)")]
    NoPhase {
        /// The skill's name.
        skill: &'static str,
        /// The phase's name.
        phase: &'static str,
    },
    /// No joint angles put the tool at the pose.
    #[error("pose ({:.3}, {:.3}, {:.3}) m is out of reach: {source}", position[0], position[1], position[2])]
    OutOfReach {
        /// The tool position asked for (world frame), m.
        position: [f64; 3],
        /// Why inverse kinematics found no solution (boxed: it holds the closest configuration).
        source: Box<IkError>,
    },
    /// The gripper at the pose would overlap a fixed part of the scene.
    #[error("pose ({:.3}, {:.3}, {:.3}) m puts the gripper into a fixed part of the scene (collider {collider:?})", position[0], position[1], position[2])]
    IntoFixedPart {
        /// The tool position asked for (world frame), m.
        position: [f64; 3],
        /// The collider the gripper would overlap, as rapier's (index, generation).
        collider: (u32, u32),
    },
}
