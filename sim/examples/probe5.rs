use human_model::Script;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::{Scene, SceneSettings};
fn main() {
    let layout = Layout::parse(
        &std::env::var("LAYOUT").unwrap_or("s:30".into()),
        &LayoutRules::default(),
    )
    .unwrap();
    let mut st = SceneSettings::default();
    st.physics.dt_s = 1.0 / std::env::var("RATE").map_or(240.0, |v| v.parse().unwrap());
    st.physics.solver_iterations = std::env::var("ITER").map_or(8, |v| v.parse().unwrap());
    let n = (4.0 / st.physics.dt_s) as usize;
    let mut scene = Scene::new(&layout, Script::none(), st).unwrap();
    scene.command(Skill::Pick(0));
    for i in 0..n {
        scene.step();
        if i % (n / 80) == 0 && scene.time() > 1.5 {
            let w = scene.world();
            println!(
                "{:.2} {:?} open {:.4} speed {:.4?} touch {}",
                scene.time(),
                scene.robot().status(),
                scene.robot().opening(w),
                scene.robot().sim().finger_speeds(w),
                scene.robot().pads_touch(w, scene.frames()[0].body)
            );
        }
    }
}
