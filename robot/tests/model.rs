//! The shipped URDF against the robot's facts in docs/method.md: limits, masses, parsing, errors.

use robot::description::{
    ARM_JOINTS, ARM_LINKS, FINGER_JOINTS, IIWA14_RG2_URDF, IIWA14_RG2_URDF_FILE,
};
use robot::{JointKind, RobotError, UrdfModel};

/// docs/method.md, Robot 1.1: (limit deg, velocity deg/s, velocity rad/s as tabled, effort Nm)
/// for A1..A7.
const LIMITS: [(f64, f64, f64, f64); 7] = [
    (170.0, 85.0, 1.4835, 320.0),
    (120.0, 85.0, 1.4835, 320.0),
    (170.0, 100.0, 1.7453, 176.0),
    (120.0, 75.0, 1.3090, 176.0),
    (170.0, 130.0, 2.2689, 110.0),
    (120.0, 135.0, 2.3562, 40.0),
    (175.0, 135.0, 2.3562, 40.0),
];

/// docs/method.md, Robot 1.2: link_0..link_7 masses (kg).
const MASSES: [f64; 8] = [
    7.050378, 5.289529, 5.688888, 3.461245, 4.122995, 1.563756, 2.457878, 0.265331,
];

#[test]
fn every_arm_joint_has_the_tabled_position_velocity_and_effort_limits() {
    let model = UrdfModel::iiwa14_rg2().expect("shipped URDF loads");
    for (name, &(limit_deg, vel_deg, vel_rad, effort)) in ARM_JOINTS.iter().zip(&LIMITS) {
        let joint = model
            .joint(name)
            .unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(joint.kind, JointKind::Revolute, "{name}");
        let l = joint
            .limits
            .unwrap_or_else(|| panic!("{name} has no limits"));
        assert!(
            (l.lower + limit_deg.to_radians()).abs() < 1e-12,
            "{name} lower {}",
            l.lower
        );
        assert!(
            (l.upper - limit_deg.to_radians()).abs() < 1e-12,
            "{name} upper {}",
            l.upper
        );
        assert!(
            (l.velocity - vel_deg.to_radians()).abs() < 1e-12,
            "{name} velocity {}",
            l.velocity
        );
        assert!(
            (l.velocity - vel_rad).abs() < 1e-4,
            "{name} velocity {} vs table {vel_rad}",
            l.velocity
        );
        assert_eq!(l.effort, effort, "{name} effort");
    }
}

#[test]
fn the_arm_chain_lists_a1_to_a7_with_their_limits() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let chain = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    assert_eq!(chain.joint_names(), ARM_JOINTS.to_vec());
    assert_eq!(chain.limits().len(), 7);
    assert_eq!(
        model
            .chain(
                robot::description::BASE_LINK,
                robot::description::FLANGE_LINK
            )
            .unwrap()
            .dof(),
        7
    );
}

#[test]
fn arm_mass_is_the_kuka_29_9_kg_and_each_link_matches_the_table() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    for (name, &mass) in ARM_LINKS.iter().zip(&MASSES) {
        let got = model
            .link(name)
            .and_then(|l| l.inertial.as_ref())
            .map(|i| i.mass);
        assert_eq!(got, Some(mass), "{name}");
    }
    let arm = model.mass_of(ARM_LINKS).unwrap();
    assert!((arm - 29.9).abs() < 1e-3, "arm mass {arm}");
    // The RG2 adds its body (0.65 kg) and two 0.25 kg pads.
    assert!(
        (model.total_mass() - arm - 1.15).abs() < 1e-9,
        "total {}",
        model.total_mass()
    );
}

#[test]
fn gripper_fingers_open_0_to_55_mm_each_at_40_n_and_the_right_mimics_the_left() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    for name in FINGER_JOINTS {
        let joint = model.joint(name).unwrap();
        assert_eq!(joint.kind, JointKind::Prismatic);
        let l = joint.limits.unwrap();
        assert_eq!(
            (l.lower, l.upper, l.velocity, l.effort),
            (0.0, 0.055, 0.127, 40.0),
            "{name}"
        );
    }
    let right = model.joint(FINGER_JOINTS[1]).unwrap();
    assert_eq!(
        right.mimic.as_ref().map(|m| m.joint.as_str()),
        Some(FINGER_JOINTS[0])
    );
    assert!(model.link("tcp").is_some_and(|l| l.inertial.is_none()));
}

#[test]
fn the_urdf_parses_with_rapier3d_urdf_and_its_urdf_rs() {
    let parsed = robot::urdf_rs::read_from_string(IIWA14_RG2_URDF).expect("urdf-rs parses");
    assert_eq!(parsed.name, "iiwa14_rg2");
    assert_eq!(parsed.links.len(), 13);
    assert_eq!(parsed.joints.len(), 12);
    // No meshes anywhere: the description must load without mesh files.
    for link in &parsed.links {
        for visual in &link.visual {
            assert!(
                !matches!(visual.geometry, robot::urdf_rs::Geometry::Mesh { .. }),
                "{}",
                link.name
            );
        }
        for collision in &link.collision {
            assert!(
                !matches!(collision.geometry, robot::urdf_rs::Geometry::Mesh { .. }),
                "{}",
                link.name
            );
        }
    }
    let (urdf_robot, _) = rapier3d_urdf::UrdfRobot::from_str(
        IIWA14_RG2_URDF,
        rapier3d_urdf::UrdfLoaderOptions::default(),
        std::path::Path::new("."),
    )
    .expect("rapier3d-urdf loads");
    // Squeezing removes the empty flange and TCP links: 11 bodies, 10 joints (7 arm, 2 fingers, the RG2 mount).
    assert_eq!(urdf_robot.links.len(), 11);
    assert_eq!(urdf_robot.joints.len(), 10);
}

#[test]
fn the_file_on_disk_is_the_embedded_one() {
    let from_file = UrdfModel::from_urdf_file(IIWA14_RG2_URDF_FILE).unwrap();
    assert_eq!(
        from_file.joints().len(),
        UrdfModel::iiwa14_rg2().unwrap().joints().len()
    );
    assert_eq!(
        std::fs::read_to_string(IIWA14_RG2_URDF_FILE).unwrap(),
        IIWA14_RG2_URDF
    );
}

/// The shipped URDF with one piece of text replaced (which must occur exactly once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(IIWA14_RG2_URDF.matches(from).count(), 1, "{from}");
    IIWA14_RG2_URDF.replace(from, to)
}

fn error_of(xml: &str) -> String {
    match UrdfModel::from_urdf_str(xml, "bad.urdf") {
        Ok(_) => panic!("accepted a bad URDF"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_urdfs_give_errors_naming_the_file_and_element() {
    let cases = [
        (
            IIWA14_RG2_URDF.replace("</robot>", ""),
            "bad.urdf: not a valid URDF",
        ),
        ("not xml at all".to_string(), "bad.urdf: not a valid URDF"),
        (
            edited(
                r#"<child link="iiwa_link_3"/>"#,
                r#"<child link="iiwa_link_9"/>"#,
            ),
            "joint `iiwa_joint_3` <child>: no link named `iiwa_link_9`",
        ),
        (
            edited(
                r#"<limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.7453292519943295" effort="176"/>"#,
                "",
            ),
            "joint `iiwa_joint_3` <limit>: missing",
        ),
        (
            edited(r#"velocity="1.3089969389957472""#, r#"velocity="NaN""#),
            "joint `iiwa_joint_4` <limit>: values must be finite",
        ),
        (
            edited(r#"<mass value="3.461245"/>"#, r#"<mass value="-1"/>"#),
            "link `iiwa_link_3` <inertial><mass>",
        ),
        (
            edited(
                "<axis xyz=\"0 -1 0\"/>\n    <!-- +-120 deg, 75",
                "<axis xyz=\"0 0 0\"/>\n    <!-- +-120 deg, 75",
            ),
            "joint `iiwa_joint_4` <axis>",
        ),
        (
            edited(
                r#"<joint name="iiwa_joint_5" type="revolute">"#,
                r#"<joint name="iiwa_joint_5" type="continuous">"#,
            ),
            "joint `iiwa_joint_5` type",
        ),
        (
            edited(
                r#"<joint name="iiwa_joint_6" type="revolute">"#,
                r#"<joint name="iiwa_joint_5" type="revolute">"#,
            ),
            "joint `iiwa_joint_5`: name used twice",
        ),
        (
            edited(
                r#"<link name="tcp"/>"#,
                "<link name=\"tcp\"/><link name=\"stray\"/>",
            ),
            "2 root links",
        ),
        (
            edited(
                r#"<mimic joint="rg2_finger_left_joint""#,
                r#"<mimic joint="nope""#,
            ),
            "<mimic>: no joint named `nope`",
        ),
    ];
    for (xml, expected) in cases {
        let message = error_of(&xml);
        assert!(
            message.contains(expected),
            "expected `{expected}` in: {message}"
        );
        assert!(message.starts_with("bad.urdf"), "{message}");
    }
}

#[test]
fn a_missing_file_names_the_path() {
    match UrdfModel::from_urdf_file("/nonexistent/robot.urdf") {
        Err(e @ RobotError::Read { .. }) => {
            assert!(e.to_string().contains("/nonexistent/robot.urdf"))
        }
        other => panic!("expected a read error, got {other:?}"),
    }
}

#[test]
fn unknown_links_and_inverted_chains_are_errors() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    assert!(matches!(
        model.chain("iiwa_link_0", "nope"),
        Err(RobotError::UnknownLink { .. })
    ));
    assert!(matches!(
        model.chain("tcp", "iiwa_link_0"),
        Err(RobotError::NotAChain { .. })
    ));
    assert!(matches!(
        model.chain("rg2_finger_left", "tcp"),
        Err(RobotError::NotAChain { .. })
    ));
    let chain = model
        .chain(
            robot::description::BASE_LINK,
            robot::description::FLANGE_LINK,
        )
        .unwrap();
    assert!(matches!(
        chain.forward(&[0.0; 6]),
        Err(RobotError::JointCount {
            expected: 7,
            got: 6,
            ..
        })
    ));
    assert!(matches!(
        chain.forward(&[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Err(RobotError::NotFinite { .. })
    ));
}
