use human_model::Script;
use robot::{RobotModel, Skill};
use scenarios::{Layout, LayoutRules};
use sim::{RobotScript, Scene, SceneSettings};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let layout = Layout::parse(&args[1], &LayoutRules::default()).unwrap();
    let script = if args.len() > 3 {
        Script::load(&args[3]).unwrap()
    } else {
        Script::none()
    };
    let mut st = SceneSettings::default();
    if let Ok(v) = std::env::var("HZ") {
        st.physics.contact_frequency_hz = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("ZETA") {
        st.physics.contact_damping_ratio = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("MU") {
        st.large_frame.friction = v.parse().unwrap();
    }
    let mut scene = Scene::new(&layout, script, st).unwrap();
    if std::env::var("COULOMB").is_ok() {
        scene.world_mut().integration_parameters.friction_model =
            rapier3d::prelude::FrictionModel::Coulomb;
    }
    if std::env::var("FBIAS").is_ok() {
        scene
            .world_mut()
            .integration_parameters
            .friction_in_bias_pass = true;
    }
    let mut rs = RobotScript::parse(&args[2]).unwrap();
    let limits = RobotModel::iiwa14_rg2()
        .unwrap()
        .arm_to_tcp()
        .unwrap()
        .limits();
    let dt = scene.settings().physics.dt_s;
    let mut prev = scene.robot().sim().arm_positions(scene.world());
    let _ = Skill::Home;
    while scene.time() < 30.0 {
        rs.advance(&mut scene, 3.0);
        scene.step();
        let q = scene.robot().sim().arm_positions(scene.world());
        for i in 0..7 {
            let v = (q[i] - prev[i]).abs() / dt;
            if v > limits[i].velocity * 0.7 {
                println!(
                    "{:.3} A{} {:.2} rad/s status {:?} hand {:?}",
                    scene.time(),
                    i + 1,
                    v,
                    scene.robot().status(),
                    scene.hand_holds()
                );
            }
        }
        prev = q;
        if matches!(
            scene.robot().status(),
            robot::SkillStatus::Running("follow") | robot::SkillStatus::Running("release")
        ) && scene.steps() % 6 == 0
        {
            let m = scene.robot().motion();
            let lag: f64 =
                m.q.iter()
                    .zip(&q)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            println!(
                "{:.3} {:?} track lag {:.4} rad, hand {:?} tcp {:.3?} hand at {:.3?}",
                scene.time(),
                scene.robot().status(),
                lag,
                scene.hand_holds(),
                scene
                    .robot()
                    .tcp(scene.world())
                    .translation
                    .vector
                    .as_slice(),
                scene.hand_position().coords.as_slice()
            );
        }
        let f = scene.frames()[0].pose(scene.world());
        if scene.steps() % 30 == 0 {
            println!(
                "{:.2} {:?} frame0 z {:.4} tilt {:.3} tcp z {:.4} open {:.4}",
                scene.time(),
                scene.robot().status(),
                f.translation.z,
                (f.rotation * nalgebra::Vector3::x()).z,
                scene.robot().tcp(scene.world()).translation.z,
                scene.robot().opening(scene.world())
            );
        }
        if rs.is_finished() && !matches!(scene.robot().status(), robot::SkillStatus::Running(_)) {
            break;
        }
    }
}
