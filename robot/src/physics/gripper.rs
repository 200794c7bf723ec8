//! The gripper as the physics simulates it, one of two mechanisms:
//! - a finger pair: two prismatic fingers, the second following the first one for one, each
//!   travelling half the largest opening (the RG2 of the primitive robot, or any parallel
//!   gripper a profile describes that way);
//! - a linkage ([`crate::linkage`]): one driver and followers by `<mimic>`, the opening a
//!   function of the driver (the published RG2).

use std::sync::Arc;

use crate::error::RobotError;
use crate::linkage::Linkage;
use crate::loader::Description;
use crate::model::JointKind;

/// How the gripper is driven.
#[derive(Debug, Clone)]
pub(super) enum Mechanism {
    /// Two prismatic fingers.
    Pair(FingerPair),
    /// A driver and its followers.
    Linkage(Arc<Linkage>),
}

impl Mechanism {
    /// The gripper's joints, the driver first.
    pub(super) fn joints(&self) -> Vec<String> {
        match self {
            Mechanism::Pair(pair) => pair.joints.to_vec(),
            Mechanism::Linkage(linkage) => std::iter::once(linkage.driver.clone())
                .chain(linkage.followers.iter().map(|f| f.name.clone()))
                .collect(),
        }
    }
}

/// The mechanism of `robot`'s gripper: a finger pair when it is two prismatic fingers one
/// following the other one for one, else a linkage.
pub(super) fn mechanism(robot: &Description) -> Result<Mechanism, RobotError> {
    let joints = robot.gripper_joints();
    let prismatic = |name: &str| {
        robot
            .model
            .joint(name)
            .is_some_and(|j| j.kind == JointKind::Prismatic)
    };
    let pair = matches!(joints.as_slice(), [d, f] if prismatic(&d.name) && prismatic(&f.name)
        && f.follows.as_ref().is_some_and(|(_, m, o)| *m == 1.0 && *o == 0.0));
    if pair {
        return finger_pair(robot).map(Mechanism::Pair);
    }
    robot.linkage().map(Mechanism::Linkage)
}

/// The two fingers: their joints (driver, follower) and links, and each one's travel.
#[derive(Debug, Clone)]
pub(super) struct FingerPair {
    /// The driver's joint, then the follower's.
    pub joints: [String; 2],
    /// The links they move, in the same order.
    pub links: [String; 2],
    /// Each finger's travel from closed, m: half the profile's largest opening.
    pub travel: f64,
}

/// The finger pair of `robot`, or why its gripper is not one.
fn finger_pair(robot: &Description) -> Result<FingerPair, RobotError> {
    let unsupported = |problem: String| RobotError::Invalid {
        file: robot.model.source().to_string(),
        element: format!("gripper `{}`", robot.profile.gripper.driver),
        problem,
    };
    let joints = robot.gripper_joints();
    let [driver, follower] = joints.as_slice() else {
        return Err(unsupported(format!(
            "drives {} joint(s); neatfield simulates a gripper of two prismatic fingers, one following the other",
            joints.len()
        )));
    };
    if let Some((_, multiplier, offset)) = &follower.follows {
        if *multiplier != 1.0 || *offset != 0.0 {
            return Err(unsupported(format!(
                "`{}` follows with multiplier {multiplier} and offset {offset}; a finger pair mirrors one for one",
                follower.name
            )));
        }
    }
    let mut links = Vec::new();
    for name in [&driver.name, &follower.name] {
        let joint = robot.model.require_joint(name)?;
        if joint.kind != JointKind::Prismatic {
            return Err(unsupported(format!(
                "`{name}` is {:?}; the fingers must be prismatic",
                joint.kind
            )));
        }
        links.push(joint.child.clone());
    }
    if links != robot.profile.gripper.finger_links {
        return Err(unsupported(format!(
            "its fingers move the links {links:?}, not the profile's gripper.finger_links {:?}",
            robot.profile.gripper.finger_links
        )));
    }
    let [left, right]: [String; 2] = links
        .try_into()
        .map_err(|_| unsupported("its fingers are not two links".to_string()))?;
    Ok(FingerPair {
        joints: [driver.name.clone(), follower.name.clone()],
        links: [left, right],
        travel: 0.5 * robot.profile.gripper.max_opening_m,
    })
}
