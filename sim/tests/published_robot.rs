//! The published robot (`iiwa14-rg2-published`: Drake's iiwa 14 with its decomposed collision
//! meshes, Osaka's RG2 linkage) in the scene: every mesh link collides through its convex parts,
//! and it picks a small frame and places it in the container in both fidelities.

use human_model::Script;
use robot::physics::ArmDynamics;
use robot::robots::PUBLISHED;
use robot::Skill;
use scenarios::{Layout, LayoutRules};
use sim::packing::Packing;
use sim::{FrameState, SceneSettings};

mod common;
use common::until_done;

#[test]
fn the_published_robot_collides_by_its_meshes_and_picks_and_places_in_both_fidelities() {
    let loaded = robot::robots::resolve(PUBLISHED).expect("the published robot");
    let layout = Layout::parse("s:30", &LayoutRules::default()).expect("layout");
    for dynamics in ArmDynamics::ALL {
        let mut settings = SceneSettings::default();
        settings.robot.model = PUBLISHED.to_string();
        settings.robot.dynamics = dynamics;
        let mut scene = Packing::scene(&layout, Script::none(), settings).expect("scene");
        // Every link whose URDF collides by a mesh has colliders in the world.
        for link in loaded.urdf.links.iter().filter(|l| !l.collision.is_empty()) {
            let body = scene
                .robot()
                .sim()
                .link(&link.name)
                .unwrap_or_else(|| panic!("{dynamics}: link {} in the world", link.name));
            assert!(
                !scene.world().bodies[body].colliders().is_empty(),
                "{dynamics}: link {} has no collider",
                link.name
            );
        }
        scene.command(Skill::Pick(0));
        until_done(&mut scene, 15.0, &format!("{dynamics} pick"));
        assert_eq!(
            scene.robot().held(),
            Some(scene.frames()[0].body),
            "{dynamics}"
        );
        scene.command(Skill::Place { container: 0 });
        until_done(&mut scene, 20.0, &format!("{dynamics} place"));
        scene.run_for(1.0);
        assert_eq!(
            scene.frame_states(),
            &[FrameState::InContainer],
            "{dynamics}"
        );
    }
}
