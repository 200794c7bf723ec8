use human_model::Script;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::{Scene, SceneSettings};
fn main() {
    let layout = Layout::parse("s:30", &LayoutRules::default()).unwrap();
    let mut scene = Scene::new(&layout, Script::none(), SceneSettings::default()).unwrap();
    scene.command(Skill::Pick(0));
    for i in 0..1200 {
        scene.step();
        if i % 24 == 0 {
            let w = scene.world();
            let tcp = scene.robot().tcp(w);
            let g = scene.frames()[0].grasp_pose(w);
            println!(
                "{:.2} {:?} open {:.4} touch {} tcp {:.3?} grasp {:.3?} frame {:.3?}",
                scene.time(),
                scene.robot().status(),
                scene.robot().opening(w),
                scene.robot().pads_touch(w, scene.frames()[0].body),
                tcp.translation.vector.as_slice(),
                g.translation.vector.as_slice(),
                scene.frames()[0].centre(w).coords.as_slice()
            );
        }
    }
}
