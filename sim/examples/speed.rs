use human_model::Script;
use scenarios::{Layout, LayoutRules};
use sim::{Scene, SceneSettings};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let layout = Layout::parse(&args[1], &LayoutRules::default()).unwrap();
    let mut st = SceneSettings::default();
    st.physics.solver_iterations = args[2].parse().unwrap();
    st.physics.dt_s = 1.0 / args[3].parse::<f64>().unwrap();
    let mut scene = Scene::new(&layout, Script::none(), st).unwrap();
    scene.run_for(1.0);
    let w = scene.world_mut();
    w.integration_parameters
        .num_internal_stabilization_iterations = args.get(4).map_or(1, |a| a.parse().unwrap());
    let t = Instant::now();
    for _ in 0..1200 {
        w.step();
    }
    let per = t.elapsed().as_secs_f64() / 1200.0;
    println!(
        "{} it {} rate {} stab {:?}: {:.1} us/step, {:.0}x real time",
        args[1],
        args[2],
        args[3],
        args.get(4),
        per * 1e6,
        1.0 / args[3].parse::<f64>().unwrap() / per
    );
}
