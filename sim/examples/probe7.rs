use human_model::Script;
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
    if std::env::var("NOFB").is_ok() {
        st.physics.friction_in_bias_pass = false;
    }
    let mut scene = Scene::new(&layout, script, st).unwrap();
    let mut rs = RobotScript::parse(&args[2]).unwrap();
    while scene.time() < 40.0 {
        rs.advance(&mut scene, 3.0);
        scene.step();
        if scene.steps() % 60 == 0 {
            let s: Vec<String> = scene
                .frames()
                .iter()
                .map(|f| {
                    let p = f.pose(scene.world());
                    format!(
                        "({:.3},{:.3},{:.3} tilt {:.2})",
                        p.translation.x,
                        p.translation.y,
                        p.translation.z,
                        (p.rotation * nalgebra::Vector3::x()).z
                    )
                })
                .collect();
            println!(
                "{:.1} {:?} {:?} {}",
                scene.time(),
                scene.robot().status(),
                scene.frame_states(),
                s.join(" ")
            );
        }
        if rs.is_finished() && !matches!(scene.robot().status(), robot::SkillStatus::Running(_)) {
            break;
        }
    }
}
