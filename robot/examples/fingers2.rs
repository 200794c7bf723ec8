use rapier3d::prelude::*;
use robot::physics::MotorGains;
use robot::{Robot, RobotModel, Skill, SkillContext, SkillSettings};
fn main() {
    let model = RobotModel::iiwa14_rg2().unwrap();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1.0 / 240.0;
    let base = robot::Pose::translation(0.0, 0.0, 0.67);
    let mut r = Robot::new(
        &model,
        &mut world,
        base,
        MotorGains::default(),
        SkillSettings::default(),
        1.0 / 240.0,
    )
    .unwrap();
    let down = nalgebra::UnitQuaternion::from_axis_angle(
        &nalgebra::Vector3::z_axis(),
        std::f64::consts::FRAC_PI_2,
    ) * nalgebra::UnitQuaternion::from_axis_angle(
        &nalgebra::Vector3::y_axis(),
        std::f64::consts::PI,
    );
    let arg: f64 = std::env::args()
        .nth(1)
        .map_or(0.775, |a| a.parse().unwrap());
    let target = robot::Pose::from_parts(nalgebra::Translation3::new(0.56, 0.0, arg), down);
    r.command(Skill::MoveTo(target));
    let ctx = SkillContext {
        object: None,
        drop: target,
        partner: None,
    };
    for i in 0..1200 {
        if i < 600 {
            r.step(&mut world, &ctx);
        } else {
            let q = r.motion().q.clone();
            r.sim().set_arm_motion(&mut world, &q, &[0.0; 7]);
            r.sim().set_opening_target(&mut world, 0.0);
            r.sim().set_grip_force(&mut world, 40.0);
        }
        world.step();
        if i % 40 == 0 {
            println!(
                "{i} {:?} fingers {:.4?}",
                r.status(),
                r.sim().finger_positions(&world)
            );
        }
    }
}
