use rapier3d::prelude::*;
use robot::physics::{insert_robot, MotorGains};
use robot::RobotModel;
fn main() {
    let model = RobotModel::iiwa14_rg2().unwrap();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1.0 / 240.0;
    world.integration_parameters.num_solver_iterations =
        std::env::args().nth(1).map_or(4, |a| a.parse().unwrap());
    let robot = insert_robot(&model, &mut world, Pose::IDENTITY, MotorGains::default()).unwrap();
    robot.set_posture(&mut world, &[0.0, 0.2, 0.0, -1.6, 0.0, 1.3416, 0.0], 0.08);
    for i in 0..480 {
        let target = if i < 240 { 0.08 } else { 0.0 };
        robot.set_opening_target(&mut world, target);
        robot.set_grip_force(&mut world, 40.0);
        world.step();
        if i % 20 == 0 {
            let f = robot.finger_positions(&world);
            println!(
                "{i} target {target} fingers {:.4} {:.4} speeds {:?}",
                f[0],
                f[1],
                robot.finger_speeds(&world)
            );
        }
    }
}
