//! The primitive robot (`iiwa14-rg2-primitive`, the default) as compiled into the binary, so
//! that it loads whatever the working directory, and the names in its URDF. The code that runs a
//! robot reads every name from the robot's profile; these constants serve tests and tools that
//! look at this one model.

/// The primitive robot's profile text.
pub const IIWA14_RG2_PROFILE: &str =
    include_str!("../robots/iiwa14-rg2-primitive/iiwa14-rg2-primitive.toml");

/// The profile's path relative to the workspace root, used to name it in messages.
pub const IIWA14_RG2_PROFILE_PATH: &str =
    "robot/robots/iiwa14-rg2-primitive/iiwa14-rg2-primitive.toml";

/// The URDF text of the iiwa 14 R820 with the RG2, compiled into the binary so nothing depends on
/// the working directory.
pub const IIWA14_RG2_URDF: &str = include_str!("../robots/iiwa14-rg2-primitive/iiwa14_rg2.urdf");

/// The URDF's path relative to the workspace root, used to name it in messages.
pub const IIWA14_RG2_URDF_PATH: &str = "robot/robots/iiwa14-rg2-primitive/iiwa14_rg2.urdf";

/// The URDF's absolute path at build time, for tools that want a file (Foxglove, rapier's mesh directory).
pub const IIWA14_RG2_URDF_FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/robots/iiwa14-rg2-primitive/iiwa14_rg2.urdf"
);

/// The robot base link: the arm's mounting face, z up.
pub const BASE_LINK: &str = "iiwa_link_0";

/// The flange link (media flange face, 1.306 m above the base at q = 0).
pub const FLANGE_LINK: &str = "iiwa_link_ee";

/// The RG2 body link, fixed to the flange.
pub const GRIPPER_LINK: &str = "rg2_base";

/// The tool-centre-point link, midway between the finger pads.
pub const TCP_LINK: &str = "tcp";

/// The arm's joints A1..A7, base to flange.
pub const ARM_JOINTS: &[&str] = &[
    "iiwa_joint_1",
    "iiwa_joint_2",
    "iiwa_joint_3",
    "iiwa_joint_4",
    "iiwa_joint_5",
    "iiwa_joint_6",
    "iiwa_joint_7",
];

/// The arm's links, base (link 0) to the flange's link.
pub const ARM_LINKS: &[&str] = &[
    "iiwa_link_0",
    "iiwa_link_1",
    "iiwa_link_2",
    "iiwa_link_3",
    "iiwa_link_4",
    "iiwa_link_5",
    "iiwa_link_6",
    "iiwa_link_7",
];

/// The RG2's finger joints (left opens along +y of the gripper, right along -y and mimics left).
pub const FINGER_JOINTS: [&str; 2] = ["rg2_finger_left_joint", "rg2_finger_right_joint"];

/// The RG2's finger links.
pub const FINGER_LINKS: [&str; 2] = ["rg2_finger_left", "rg2_finger_right"];

/// The RG2's largest opening between the pads, metres (each finger travels half of it).
pub const GRIPPER_MAX_OPENING: f64 = 0.110;

/// The RG2's largest grip force, newtons.
pub const GRIPPER_MAX_FORCE: f64 = 40.0;
