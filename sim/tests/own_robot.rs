//! A robot of one's own (docs/robots.md): a six-joint arm with a two-jaw gripper that is not the
//! RG2 (other names, opening, force, finger speed and tool length), written as a primitive URDF
//! and a profile, picks a small frame and places it in the container in both fidelities. Nothing
//! in the scene, the skills or the physics may assume seven joints or the RG2.

use std::path::PathBuf;

use human_model::Script;
use robot::physics::ArmDynamics;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::packing::Packing;
use sim::{FrameState, SceneSettings};

mod common;
use common::until_done;

/// Tool length from the flange to the tool centre between the jaws, m (the RG2's is 0.200).
const TOOL_M: f64 = 0.16;

/// Each jaw's travel, m: a 90 mm opening (the RG2's is 110 mm).
const JAW_TRAVEL_M: f64 = 0.045;

/// A link with a cylinder of radius `r` and length `l` standing on its frame, of mass `m`.
fn cylinder_link(name: &str, r: f64, l: f64, m: f64) -> String {
    let (ixx, izz) = (m * (3.0 * r * r + l * l) / 12.0, 0.5 * m * r * r);
    let z = 0.5 * l;
    format!(
        r#"  <link name="{name}">
    <inertial><origin xyz="0 0 {z}"/><mass value="{m}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{ixx}" iyz="0" izz="{izz}"/></inertial>
    <collision><origin xyz="0 0 {z}"/><geometry><cylinder radius="{r}" length="{l}"/></geometry></collision>
  </link>
"#
    )
}

/// A link with one box of `size` centred at `at`, of mass `m`.
fn box_link(name: &str, size: [f64; 3], at: [f64; 3], m: f64) -> String {
    let [x, y, z] = size;
    let i = |a: f64, b: f64| m * (a * a + b * b) / 12.0;
    format!(
        r#"  <link name="{name}">
    <inertial><origin xyz="{} {} {}"/><mass value="{m}"/>
      <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>
    <collision><origin xyz="{} {} {}"/><geometry><box size="{x} {y} {z}"/></geometry></collision>
  </link>
"#,
        at[0],
        at[1],
        at[2],
        i(y, z),
        i(x, z),
        i(x, y),
        at[0],
        at[1],
        at[2]
    )
}

/// A joint `name` from `parent` to `child`, `z` above the parent's frame.
fn joint(name: &str, kind: &str, parent: &str, child: &str, z: f64, extra: &str) -> String {
    format!(
        r#"  <joint name="{name}" type="{kind}">
    <parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 {z}"/>{extra}
  </joint>
"#
    )
}

/// A revolute joint's axis and limits.
fn revolute(axis: &str, limit: f64, effort: f64) -> String {
    format!(
        r#"<axis xyz="{axis}"/><limit lower="-{limit}" upper="{limit}" velocity="1.5" effort="{effort}"/>"#
    )
}

/// The six-joint arm (the iiwa's reach without its upper-arm roll) and the two-jaw gripper.
fn urdf() -> String {
    let mut xml = String::from("<robot name=\"six_joint_arm\">\n");
    xml += &cylinder_link("mount", 0.1, 0.15, 4.0);
    let arm = [
        (
            "pan",
            "turret",
            0.1475,
            "0 0 1",
            2.9,
            300.0,
            (0.08, 0.2, 4.0),
        ),
        (
            "lift",
            "upper_arm",
            0.2125,
            "0 1 0",
            2.0,
            300.0,
            (0.07, 0.42, 5.0),
        ),
        (
            "elbow",
            "forearm",
            0.42,
            "0 -1 0",
            2.0,
            170.0,
            (0.06, 0.2, 3.0),
        ),
        (
            "roll",
            "wrist",
            0.2075,
            "0 0 1",
            2.9,
            110.0,
            (0.06, 0.19, 2.7),
        ),
        (
            "pitch",
            "hand",
            0.1925,
            "0 1 0",
            2.0,
            40.0,
            (0.05, 0.09, 1.5),
        ),
        (
            "yaw",
            "flange_plate",
            0.091,
            "0 0 1",
            3.0,
            40.0,
            (0.04, 0.035, 0.3),
        ),
    ];
    let mut parent = "mount";
    for (name, child, z, axis, limit, effort, (r, l, m)) in arm {
        xml += &joint(
            name,
            "revolute",
            parent,
            child,
            z,
            &revolute(axis, limit, effort),
        );
        xml += &cylinder_link(child, r, l, m);
        parent = child;
    }
    xml += &joint("flange_joint", "fixed", parent, "flange", 0.035, "");
    xml += "  <link name=\"flange\"/>\n";
    xml += &joint("jaw_mount", "fixed", "flange", "jaw_body", 0.0, "");
    xml += &box_link("jaw_body", [0.09, 0.06, 0.1], [0.0, 0.0, 0.05], 0.8);
    let jaw = |axis: &str, mimic: &str| {
        format!(
            r#"<axis xyz="{axis}"/><limit lower="0" upper="{JAW_TRAVEL_M}" velocity="0.1" effort="60"/>{mimic}"#
        )
    };
    xml += &joint(
        "jaw_a_joint",
        "prismatic",
        "jaw_body",
        "jaw_a",
        TOOL_M,
        &jaw("0 1 0", ""),
    );
    xml += &box_link("jaw_a", [0.02, 0.012, 0.04], [0.0, 0.006, 0.0], 0.2);
    xml += &joint(
        "jaw_b_joint",
        "prismatic",
        "jaw_body",
        "jaw_b",
        TOOL_M,
        &jaw("0 -1 0", r#"<mimic joint="jaw_a_joint"/>"#),
    );
    xml += &box_link("jaw_b", [0.02, 0.012, 0.04], [0.0, -0.006, 0.0], 0.2);
    xml += &joint("tool_joint", "fixed", "jaw_body", "tool", TOOL_M, "");
    xml += "  <link name=\"tool\"/>\n</robot>\n";
    xml
}

/// Its profile.
const PROFILE: &str = r#"
name = "six-joint-test-arm"
description = "A six-joint arm with a two-jaw gripper, primitive shapes (sim/tests/own_robot.rs)"
urdf = "six_joint_arm.urdf"

[arm]
base_link = "mount"
flange_link = "flange"
tcp_link = "tool"
joints = ["pan", "lift", "elbow", "roll", "pitch", "yaw"]
home = [0.0, 0.2, -1.6, 0.0, 1.3416, 0.0]
accelerations = [8.0, 8.0, 10.0, 12.0, 15.0, 15.0]

[gripper]
body_link = "jaw_body"
driver = "jaw_a_joint"
finger_links = ["jaw_a", "jaw_b"]
max_opening_m = 0.09
max_force_n = 60.0
finger_speed_m_s = 0.1

[grasp]
box_half_x_m = 0.045
box_half_z_m = 0.09
box_centre_z_m = -0.07
"#;

/// The robot's files in a fresh folder; returns the profile's path.
fn write_robot(tag: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("neatfield-own-robot-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("folder");
    std::fs::write(dir.join("six_joint_arm.urdf"), urdf()).expect("urdf");
    let profile = dir.join("six-joint-test-arm.toml");
    std::fs::write(&profile, PROFILE).expect("profile");
    profile
}

#[test]
fn a_six_joint_arm_with_another_gripper_picks_and_places_a_frame_in_both_fidelities() {
    let profile = write_robot("pick");
    let loaded = robot::load(&profile).expect("the profile and its URDF load");
    assert_eq!(loaded.profile.arm_dof(), 6);
    let layout = Layout::parse("s:30", &LayoutRules::default()).expect("layout");
    for dynamics in ArmDynamics::ALL {
        let mut settings = SceneSettings::default();
        settings.robot.model = profile.display().to_string();
        settings.robot.dynamics = dynamics;
        let mut scene = Packing::scene(&layout, Script::none(), settings).expect("scene");
        assert_eq!(scene.robot().sim().arm.len(), 6, "{dynamics}");
        assert_eq!(scene.robot().home().len(), 6, "{dynamics}");
        let opening = scene.robot().opening(scene.world());
        assert!(
            (opening - scene.settings().skills.open_width_m).abs() < 1e-3,
            "{dynamics}: starts open at {opening} m"
        );
        scene.command(Skill::Pick(0));
        until_done(&mut scene, 15.0, &format!("{dynamics} pick"));
        assert_eq!(
            scene.robot().held(),
            Some(scene.frames()[0].body),
            "{dynamics}"
        );
        scene.command(Skill::Place { container: 0 });
        until_done(&mut scene, 20.0, &format!("{dynamics} place"));
        scene.run_for(1.0);
        assert_eq!(
            scene.frame_states(),
            &[FrameState::InContainer],
            "{dynamics}"
        );
        assert_eq!(scene.container_of(0), Some(0), "{dynamics}");
    }
    let _ = std::fs::remove_dir_all(profile.parent().expect("folder"));
}

#[test]
fn a_skill_setting_beyond_this_grippers_figures_is_refused_naming_them() {
    let profile = write_robot("limits");
    let layout = Layout::parse("s:30", &LayoutRules::default()).expect("layout");
    let mut settings = SceneSettings::default();
    settings.robot.model = profile.display().to_string();
    // 0.1 m opens the RG2 but not this gripper (90 mm).
    settings.skills.open_width_m = 0.1;
    let message = match Packing::scene(&layout, Script::none(), settings) {
        Ok(_) => panic!("an opening beyond the gripper's was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        message.contains("open_width_m") && message.contains("0.09"),
        "{message}"
    );
    let _ = std::fs::remove_dir_all(profile.parent().expect("folder"));
}
