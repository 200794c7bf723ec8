use human_model::Script;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::{Scene, SceneSettings};
fn main() {
    let layout = Layout::parse("s:30", &LayoutRules::default()).unwrap();
    let mut scene = Scene::new(&layout, Script::none(), SceneSettings::default()).unwrap();
    scene.command(Skill::Pick(0));
    for i in 0..560 {
        scene.step();
        if i > 420 && i % 12 == 0 {
            let w = scene.world();
            let tcp = scene.robot().tcp(w);
            let y = tcp.rotation * nalgebra::Vector3::y();
            let z = tcp.rotation * nalgebra::Vector3::z();
            let l = scene.robot().sim().link("rg2_finger_left").unwrap();
            let r = scene.robot().sim().link("rg2_finger_right").unwrap();
            let pl = w.bodies[l].translation();
            let pr = w.bodies[r].translation();
            let mut pairs: Vec<String> = vec![];
            for b in [l, r] {
                for c in w.bodies[b].colliders() {
                    for p in w.narrow_phase.contact_pairs_with(*c) {
                        if let rapier3d::geometry::PairContacts::Rigid(rc) = &p.contacts {
                            for m in &rc.manifolds {
                                for pt in &m.points {
                                    pairs.push(format!(
                                        "{:?}-{:?} d {:.4} imp {:.3} n {:.2?}",
                                        p.collider1.into_raw_parts().0,
                                        p.collider2.into_raw_parts().0,
                                        pt.dist,
                                        pt.data.impulse,
                                        m.data.normal
                                    ));
                                }
                            }
                        }
                    }
                }
            }
            println!(
                "{:.2} {:?} y {:.2?} z {:.2?} left {:.3?} right {:.3?} contacts {:?}",
                scene.time(),
                scene.robot().status(),
                y.as_slice(),
                z.as_slice(),
                pl,
                pr,
                pairs
            );
        }
    }
}
