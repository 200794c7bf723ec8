//! Errors of reading a robot description and of solving kinematics.

use std::path::PathBuf;

/// What can go wrong reading a URDF into a [`crate::RobotModel`] or using its chains.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// Skill or motion settings are unusable.
    #[error("robot settings: {0}")]
    Settings(String),
    /// The URDF file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file asked for.
        file: PathBuf,
        /// Why reading failed.
        source: std::io::Error,
    },
    /// The text is not XML or not a URDF urdf-rs understands.
    #[error("{file}: not a valid URDF: {message}")]
    Parse {
        /// The file (or source name) the text came from.
        file: String,
        /// urdf-rs's message.
        message: String,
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
