use human_model::Script;
use rapier3d::prelude::*;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::{Scene, SceneSettings};
fn main() {
    let layout = Layout::parse("s:30", &LayoutRules::default()).unwrap();
    let mut st = SceneSettings::default();
    st.physics.solver_iterations = std::env::args().nth(1).map_or(8, |a| a.parse().unwrap());
    let mut scene = Scene::new(&layout, Script::none(), st).unwrap();
    scene.command(Skill::Pick(0));
    for i in 0..700 {
        scene.step();
        if i > 380 && i % 8 == 0 {
            let w = scene.world();
            let f = scene.robot().sim().finger_positions(w);
            let tg: Vec<f32> = scene
                .robot()
                .sim()
                .fingers
                .iter()
                .map(|j| {
                    let (m, l) = w.multibody_joints.get(j.handle).unwrap();
                    let mo = m.link(l).unwrap().joint.data.motor(j.axis).unwrap();
                    (mo.target_pos * 1000.0).round() + mo.max_force * 0.0 + 0.0 * mo.stiffness
                })
                .collect();
            println!(
                "{:.2} {:?} fingers {:.4?} targets {:?}",
                scene.time(),
                scene.robot().status(),
                f,
                tg
            );
        }
    }
}
