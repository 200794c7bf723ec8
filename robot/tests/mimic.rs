//! `<mimic>` joints read into the model: one written with limits 0..0 (as OnRobot's SolidWorks
//! export writes its `left_outer_proximal_finger_joint`) is accepted and moves as its mimic says,
//! over its leader's range; one with no leader to lend limits, or without a mimic, is refused.

use robot::UrdfModel;

/// A driver with OnRobot's limits and one follower, written as `follower` says.
fn gripper(follower: &str) -> String {
    format!(
        r#"<robot name="g">
  <link name="body"/><link name="a"/><link name="b"/>
  <joint name="finger_joint" type="revolute">
    <parent link="body"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.22277767395" effort="140" velocity="3.0"/>
  </joint>
  <joint name="follower" type="revolute">
    <parent link="body"/><child link="b"/><axis xyz="0 0 1"/>
    {follower}
  </joint>
</robot>"#
    )
}

/// The driver's speed limit, rad/s (OnRobot writes 3.14).
const LEADER_VELOCITY: f64 = 3.0;

const LIMITS_0_0: &str = r#"<limit lower="0" upper="0" effort="0" velocity="0"/>"#;

#[test]
fn a_follower_with_limits_0_0_takes_its_leaders_range_through_the_mimic() {
    for (multiplier, offset, lower, upper) in [
        (1.0f64, 0.0, 0.0, 1.22277767395),
        (-1.0, 0.0, -1.22277767395, 0.0),
        (0.5, 0.1, 0.1, 0.1 + 0.5 * 1.22277767395),
    ] {
        let xml = gripper(&format!(
            r#"{LIMITS_0_0}<mimic joint="finger_joint" multiplier="{multiplier}" offset="{offset}"/>"#
        ));
        let model = UrdfModel::from_urdf_str(&xml, "g.urdf").expect("accepted");
        let joint = model.joint("follower").expect("joint");
        let mimic = joint.mimic.as_ref().expect("follows");
        assert_eq!(mimic.joint, "finger_joint");
        assert!(mimic.limits_from_leader, "marked as following its leader");
        let l = joint.limits.expect("limits lent by the leader");
        assert!(
            (l.lower - lower).abs() < 1e-12 && (l.upper - upper).abs() < 1e-12,
            "m {multiplier}: {l:?}"
        );
        assert!((l.velocity - multiplier.abs() * LEADER_VELOCITY).abs() < 1e-12);
        assert_eq!(l.effort, 140.0);
    }
}

#[test]
fn a_follower_with_limits_of_its_own_keeps_them() {
    let xml = gripper(
        r#"<limit lower="-0.5" upper="0.5" effort="10" velocity="1"/><mimic joint="finger_joint"/>"#,
    );
    let model = UrdfModel::from_urdf_str(&xml, "g.urdf").expect("accepted");
    let joint = model.joint("follower").expect("joint");
    assert!(!joint.mimic.as_ref().expect("follows").limits_from_leader);
    let l = joint.limits.expect("limits");
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (-0.5, 0.5, 10.0, 1.0)
    );
}

fn error_of(xml: &str) -> String {
    match UrdfModel::from_urdf_str(xml, "g.urdf") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("expected an error for {xml}"),
    }
}

#[test]
fn limits_0_0_without_a_leader_to_lend_them_are_refused() {
    // No mimic: a joint that cannot move is an error, as before.
    let message = error_of(&gripper(LIMITS_0_0));
    assert!(message.contains("joint `follower` <limit>"), "{message}");
    // A multiplier of 0 would give no range.
    let message = error_of(&gripper(&format!(
        r#"{LIMITS_0_0}<mimic joint="finger_joint" multiplier="0"/>"#
    )));
    assert!(message.contains("multiplier of 0"), "{message}");
    // A leader that has no limits of its own to lend.
    let xml = gripper(&format!(r#"{LIMITS_0_0}<mimic joint="finger_joint"/>"#)).replace(
        r#"<limit lower="0" upper="1.22277767395" effort="140" velocity="3.0"/>"#,
        r#"<limit lower="0" upper="0" effort="0" velocity="0"/><mimic joint="follower"/>"#,
    );
    let message = error_of(&xml);
    assert!(message.contains("none to lend"), "{message}");
    let message = error_of(&gripper(&format!(r#"{LIMITS_0_0}<mimic joint="nope"/>"#)));
    assert!(message.contains("no joint named `nope`"), "{message}");
}
