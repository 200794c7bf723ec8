//! The kinematic robot fidelity (`scene.robot.dynamics = "kinematic"`): the setting parses and
//! refuses other values, the arm's links sit where forward kinematics of the commanded joints
//! puts them, and the reference episode packs every frame in both fidelities (the deployed
//! genome on Table 1 with it: tests/closed_loop.rs).

use robot::description::BASE_LINK;
use robot::physics::pose_from_rapier;
use robot::{Skill, UrdfModel};
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;
use sim::packing::Packing;
use sim::{ArmDynamics, SceneSettings};

fn kinematic() -> SceneSettings {
    let mut settings = SceneSettings::default();
    settings.robot.dynamics = ArmDynamics::Kinematic;
    settings
}

#[test]
fn the_dynamics_setting_defaults_to_the_multibody_parses_both_names_and_refuses_others() {
    assert_eq!(
        SceneSettings::default().robot.dynamics,
        ArmDynamics::Multibody
    );
    for (text, want) in [
        (
            "[robot]\ndynamics = \"kinematic\"\n",
            ArmDynamics::Kinematic,
        ),
        (
            "[robot]\ndynamics = \"multibody\"\n",
            ArmDynamics::Multibody,
        ),
        ("[robot]\npedestal_radius = 0.15\n", ArmDynamics::Multibody),
    ] {
        let settings = SceneSettings::from_toml(text, "test").expect("valid settings");
        assert_eq!(settings.robot.dynamics, want, "{text}");
    }
    // The same key as the [scene] table of --embodied settings.
    let embodied: EmbodiedSettings =
        toml::from_str("[scene.robot]\ndynamics = \"kinematic\"\n").expect("embodied settings");
    assert_eq!(embodied.scene.robot.dynamics, ArmDynamics::Kinematic);
    for bad in ["rigid", "Kinematic", ""] {
        let text = format!("[robot]\ndynamics = \"{bad}\"\n");
        let message = SceneSettings::from_toml(&text, "bad.toml")
            .expect_err("an unknown fidelity is refused")
            .to_string();
        for needed in ["bad.toml", "dynamics", "multibody", "kinematic"] {
            assert!(message.contains(needed), "`{needed}` not in: {message}");
        }
    }
    let wrong_type = SceneSettings::from_toml("[robot]\ndynamics = 3\n", "bad.toml");
    assert!(wrong_type.is_err());
}

#[test]
fn the_kinematic_arm_links_sit_at_the_forward_kinematics_of_the_commanded_joints() {
    let scenario = Scenario::resolve("table1-s0l1").expect("scenario");
    let mut scene = Packing::scene(&scenario.layout, scenario.script, kinematic()).expect("scene");
    assert_eq!(scene.robot().sim().dynamics(), ArmDynamics::Kinematic);
    scene.command(Skill::Pick(0));
    let model = UrdfModel::iiwa14_rg2().expect("model");
    let base = *scene.robot().base();
    // Every body but the fixed base link and the two dynamic fingers is kinematic.
    let kinematic: Vec<(String, _)> = scene
        .robot()
        .sim()
        .links
        .iter()
        .filter(|(_, h)| scene.world().bodies[*h].is_kinematic())
        .cloned()
        .collect();
    assert_eq!(
        kinematic.len(),
        8,
        "links 1-7 and the RG2 body: {kinematic:?}"
    );
    let start = scene.robot().motion().q.clone();
    let mut moved = 0.0f64;
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..300 {
        scene.step();
        let q = scene.robot().motion().q.clone();
        for (a, b) in start.iter().zip(&q) {
            moved = moved.max((a - b).abs());
        }
        // The simulated joints are the commanded ones.
        let simulated = scene.robot().sim().arm_positions(scene.world());
        assert_eq!(simulated.to_vec(), q);
        for (name, handle) in &kinematic {
            let chain = model.chain(BASE_LINK, name).expect("chain");
            let want = base * chain.forward(&q[..chain.dof()]).expect("fk");
            let got = pose_from_rapier(scene.world().bodies[*handle].position());
            let d = (got.translation.vector - want.translation.vector).norm();
            let angle = got.rotation.angle_to(&want.rotation);
            worst = (worst.0.max(d), worst.1.max(angle));
        }
    }
    // f32 poses: micrometres, microradians.
    assert!(
        worst.0 < 1e-5 && worst.1 < 1e-4,
        "links off the forward kinematics by {} m, {} rad",
        worst.0,
        worst.1
    );
    assert!(
        moved > 0.05,
        "the arm must move for the check to mean something ({moved} rad)"
    );
    // The fingers are dynamic and between their limits.
    let fingers = scene.robot().sim().finger_positions(scene.world());
    assert!(
        fingers.iter().all(|f| (-1e-3..0.056).contains(f)),
        "{fingers:?}"
    );
}

#[test]
fn the_reference_episode_packs_every_frame_in_both_fidelities() {
    for settings in [SceneSettings::default(), kinematic()] {
        let dynamics = settings.robot.dynamics;
        let report = sim::benchmark::run_benchmark_episode(&settings).expect("episode");
        assert!(report.failure.is_none(), "{dynamics}: {:?}", report.failure);
        assert_eq!(report.in_container.len(), 3, "{dynamics}: {report:?}");
        assert_eq!(report.robot_hand_contacts, 0, "{dynamics}");
    }
}
