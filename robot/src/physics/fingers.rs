//! The gripper as the physics simulates it: two prismatic fingers, the second following the
//! first one for one, each travelling half the largest opening (the RG2 of the primitive
//! robot, or any parallel gripper a profile describes that way).

use crate::error::RobotError;
use crate::loader::LoadedRobot;
use crate::model::JointKind;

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
pub(super) fn finger_pair(robot: &LoadedRobot) -> Result<FingerPair, RobotError> {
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
