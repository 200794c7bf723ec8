//! Picks that meet trouble low over the table: a pick redirected mid-descent rises before it
//! crosses, a frame pushed under the descending gripper is approached afresh, and a frame lying
//! upside down is grasped at its top.

use human_model::Script;
use robot::physics::pose_to_rapier;
use robot::{Pose, Skill, SkillStatus};
use scenarios::{Layout, LayoutRules};
use sim::packing::Packing;
use sim::{Scene, SceneSettings};

fn scene(text: &str) -> Scene {
    let layout = Layout::parse(text, &LayoutRules::default()).expect("layout");
    Packing::scene(&layout, Script::none(), SceneSettings::default()).expect("scene")
}

/// Steps until the robot's status is `Running(phase)`, or fails the test after `seconds`.
fn step_until_phase(scene: &mut Scene, phase: &str, seconds: f64) {
    let until = scene.time() + seconds;
    while !matches!(scene.robot().status(), SkillStatus::Running(p) if *p == phase) {
        assert!(
            scene.time() < until,
            "no phase {phase} within {seconds} s: {:?}",
            scene.robot().status()
        );
        scene.step();
    }
}

/// Steps a pick of frame `k` into its descent until the tool is `fraction` of the approach
/// height above the grasp.
fn descend_until(scene: &mut Scene, k: usize, fraction: f64) {
    step_until_phase(scene, "descend", 10.0);
    let grasp_z = scene.frames()[k].grasp_pose(scene.world()).translation.z;
    let approach = scene.settings().skills.approach_height_m;
    while scene.robot().tcp(scene.world()).translation.z > grasp_z + fraction * approach {
        scene.step();
    }
}

/// How far frame `k` has moved (m) and turned (rad) since `start`.
fn displacement(scene: &Scene, k: usize, start: &Pose) -> (f64, f64) {
    let now = scene.frames()[k].pose(scene.world());
    let moved = (now.translation.vector - start.translation.vector).norm();
    let turned = now.rotation.angle_to(&start.rotation);
    (moved, turned)
}

/// Puts frame `k` at `pose` at once.
fn place(scene: &mut Scene, k: usize, pose: &Pose) {
    let body = scene.frames()[k].body;
    scene.world_mut().bodies[body].set_position(pose_to_rapier(pose), true);
}

/// The phases the robot passes through until its skill is done, fails or `until` s.
fn phases_until_done(scene: &mut Scene, until: f64) -> Vec<&'static str> {
    let mut phases = Vec::new();
    while scene.time() < until && scene.robot().status() != &SkillStatus::Done {
        scene.step();
        match scene.robot().status() {
            SkillStatus::Running(p) if phases.last() != Some(p) => phases.push(*p),
            SkillStatus::Failed(reason) => panic!("{reason} after {phases:?}"),
            _ => {}
        }
    }
    phases
}

#[test]
fn a_pick_redirected_low_over_the_table_rises_before_it_crosses() {
    let mut scene = scene("l:27,s:41");
    let start = scene.frames()[1].pose(scene.world());
    scene.command(Skill::Pick(1));
    // Half way down onto the small frame, the controller turns to the large one.
    descend_until(&mut scene, 1, 0.4);
    scene.command(Skill::Pick(0));
    let phases = phases_until_done(&mut scene, 25.0);
    let (moved, turned) = displacement(&scene, 1, &start);
    assert!(
        moved < 0.002 && turned < 0.01,
        "the small frame was swept {moved} m and turned {turned} rad"
    );
    assert_eq!(&phases[..2], &["rise", "approach"], "{phases:?}");
    assert_eq!(scene.robot().status(), &SkillStatus::Done);
}

#[test]
fn a_frame_pushed_under_the_descending_gripper_is_approached_afresh_and_grasped() {
    let mut scene = scene("s:30");
    scene.command(Skill::Pick(0));
    descend_until(&mut scene, 0, 0.5);
    // Something nudges the frame 3 cm along the table while the gripper comes down.
    let mut pose = scene.frames()[0].pose(scene.world());
    pose.translation.y += 0.03;
    place(&mut scene, 0, &pose);
    let phases = phases_until_done(&mut scene, 25.0);
    assert!(
        phases
            .windows(4)
            .any(|w| w == ["rise", "approach", "descend", "close"]),
        "{phases:?}"
    );
    assert_eq!(scene.robot().held(), Some(scene.frames()[0].body));
}

#[test]
fn a_frame_lying_upside_down_is_grasped_at_its_top() {
    let mut scene = scene("s:30");
    let upright = scene.frames()[0].grasp_pose(scene.world());
    let mut pose = scene.frames()[0].pose(scene.world());
    pose.rotation = nalgebra::UnitQuaternion::from_axis_angle(
        &nalgebra::Vector3::x_axis(),
        std::f64::consts::PI,
    ) * pose.rotation;
    place(&mut scene, 0, &pose);
    let flipped = scene.frames()[0].grasp_pose(scene.world());
    assert!(
        (flipped.translation.z - upright.translation.z).abs() < 1e-6,
        "upright {} m, upside down {} m",
        upright.translation.z,
        flipped.translation.z
    );
}
