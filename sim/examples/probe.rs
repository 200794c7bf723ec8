use human_model::Script;
use scenarios::{Layout, LayoutRules};
use sim::{run_scripted, SceneSettings, ScriptedOptions};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let layout = Layout::parse(&args[1], &LayoutRules::default()).unwrap();
    let script = if args.len() > 3 {
        Script::load(&args[3]).unwrap()
    } else {
        Script::none()
    };
    let r = run_scripted(
        &layout,
        script,
        &args[2],
        {
            let mut st = SceneSettings::default();
            if let Ok(v) = std::env::var("RATE") {
                st.physics.dt_s = 1.0 / v.parse::<f64>().unwrap();
            }
            if let Ok(v) = std::env::var("ITER") {
                st.physics.solver_iterations = v.parse().unwrap();
            }
            st
        },
        &ScriptedOptions::default(),
    )
    .unwrap();
    for e in &r.events {
        println!("{:.3} {:?}", e.t, e.kind);
    }
    println!(
        "grasps {} placements {} in {:?} contacts {} dmin {:.3} sim {:.2} wall {:.3} failure {:?}",
        r.grasps,
        r.placements,
        r.in_container,
        r.robot_hand_contacts,
        r.min_robot_hand_distance_m,
        r.sim_time_s,
        r.wall_time_s,
        r.failure
    );
}
