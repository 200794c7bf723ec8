//! Helpers shared by the scene tests.

use robot::SkillStatus;
use sim::Scene;

/// Steps until the robot's skill is done, failing the test on a failure or after `seconds`.
pub fn until_done(scene: &mut Scene, seconds: f64, what: &str) {
    let until = scene.time() + seconds;
    while scene.robot().status() != &SkillStatus::Done {
        if let SkillStatus::Failed(reason) = scene.robot().status() {
            panic!("{what} failed at {:.2} s: {reason}", scene.time());
        }
        assert!(
            scene.time() < until,
            "{what} not done within {seconds} s: {:?}",
            scene.robot().status()
        );
        scene.step();
    }
}
