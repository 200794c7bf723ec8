//! The `/tf` frames put every robot link where the physics has it: the URDF joint chain at the
//! simulated joint positions, from the base pose, matches each link body's pose.

use logs::kinematics::{joint_transform, joint_values};
use robot::physics::pose_from_rapier;
use robot::{Pose, Skill, UrdfModel};
use scenarios::Scenario;
use sim::packing::Packing;
use sim::SceneSettings;

/// The pose of `link` in the world from the base pose and the joint positions.
fn chain_pose(model: &UrdfModel, base: &Pose, q: &[(String, f64)], link: &str) -> Pose {
    let mut pose = Pose::identity();
    let mut current = link.to_string();
    while let Some(joint) = model.joints().iter().find(|j| j.child == current) {
        let position = q
            .iter()
            .find(|(n, _)| *n == joint.name)
            .map_or(0.0, |(_, v)| *v);
        pose = joint_transform(joint, position) * pose;
        current = joint.parent.clone();
    }
    base * pose
}

#[test]
fn tf_chain_matches_the_simulated_links() {
    let scenario = Scenario::resolve("table1-s0l1").expect("scenario");
    let mut scene =
        Packing::scene(&scenario.layout, scenario.script, SceneSettings::default()).expect("scene");
    scene.command(Skill::Pick(0));
    let model = UrdfModel::iiwa14_rg2().expect("model");
    let start = joint_values(scene.robot(), scene.world());
    let mut moved = 0.0f64;
    for step in 0..400 {
        scene.step();
        if step % 100 != 99 {
            continue;
        }
        let q: Vec<(String, f64)> = joint_values(scene.robot(), scene.world())
            .into_iter()
            .map(|j| (j.name, j.position))
            .collect();
        for (a, (_, b)) in start.iter().zip(&q) {
            moved = moved.max((a.position - b).abs());
        }
        for (name, handle) in &scene.robot().sim().links {
            let body = pose_from_rapier(scene.world().bodies[*handle].position());
            let chain = chain_pose(&model, scene.robot().base(), &q, name);
            let d = (body.translation.vector - chain.translation.vector).norm();
            let angle = body.rotation.angle_to(&chain.rotation);
            assert!(
                d < 2e-3 && angle < 1e-2,
                "{name} at step {step}: {d} m, {angle} rad off"
            );
        }
    }
    assert!(
        moved > 0.05,
        "the arm must move for the check to mean something ({moved} rad)"
    );
}
