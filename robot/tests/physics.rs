//! The URDF in a rapier3d multibody: stable under gravity, tracking rate-limited targets, and
//! agreeing with our own forward kinematics.

use rapier3d::prelude::*;
use robot::description::{ARM_JOINTS, TCP_LINK};
use robot::ik::{self, IkOptions};
use robot::physics::{insert_robot, Articulation, MotorGains};
use robot::{motion, Pose as RobotPose, UrdfModel};

const DT: f64 = 1.0 / 240.0;
const READY: [f64; 7] = [0.0, 0.5, 0.0, -1.3, 0.0, 1.3416, 0.0];

fn world_with_robot() -> (PhysicsWorld, Articulation) {
    let primitive = robot::robots::resolve(robot::robots::PRIMITIVE).expect("primitive robot");
    let mut world = PhysicsWorld::new();
    // PhysicsWorld's default gravity is -Y; URDF is Z-up.
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = DT as f32;
    let robot = insert_robot(
        &primitive,
        &mut world,
        Pose::IDENTITY,
        MotorGains::default(),
    )
    .expect("robot inserts");
    (world, robot)
}

/// Every body's position is finite and within 2 m of the base.
fn assert_sane(world: &PhysicsWorld, when: &str) {
    for (_, body) in world.bodies.iter() {
        let p = body.translation();
        assert!(p.is_finite() && p.length() < 2.0, "{when}: body at {p:?}");
    }
}

/// Pose of a world body as f64 nalgebra, for comparison with the chain's FK.
fn to_robot_pose(p: &Pose) -> RobotPose {
    let t = p.translation;
    let q = p.rotation;
    RobotPose::from_parts(
        nalgebra::Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

#[test]
fn the_multibody_has_every_link_and_joint_and_holds_still_under_gravity() {
    let (mut world, robot) = world_with_robot();
    assert_eq!(
        robot
            .arm
            .iter()
            .map(|j| j.name.as_str())
            .collect::<Vec<_>>(),
        ARM_JOINTS.to_vec()
    );
    assert_eq!(
        robot.arm.iter().map(|j| j.effort).collect::<Vec<_>>(),
        vec![320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0]
    );
    assert_eq!(
        robot.fingers.iter().map(|j| j.effort).collect::<Vec<_>>(),
        vec![40.0, 40.0]
    );
    assert_eq!(robot.links.len(), 11);
    let base = robot.link("iiwa_link_0").unwrap();
    let link7 = robot.link("iiwa_link_7").unwrap();
    for _ in 0..240 {
        world.step();
    }
    assert_sane(&world, "after 1 s at q = 0");
    assert!(
        world.bodies[base].translation().length() < 1e-6,
        "base moved"
    );
    // Straight up, the flange (0.035 above link_7) stays at 1.306 m.
    let flange = world.bodies[link7].position() * Vector::new(0.0, 0.0, 0.035);
    assert!(
        (flange.z - 1.306).abs() < 2e-3 && flange.x.abs() < 2e-3 && flange.y.abs() < 2e-3,
        "flange at {flange:?}"
    );
    for (q, name) in robot.arm_positions(&world).iter().zip(ARM_JOINTS) {
        assert!(q.abs() < 1e-2, "{name} drifted to {q}");
    }
}

#[test]
fn rate_limited_motion_to_a_pick_pose_respects_velocity_limits_and_reaches_the_ik_target() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let chain = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let limits = chain.limits();
    let link7_chain = model.chain("iiwa_link_0", "iiwa_link_7").unwrap();
    let (mut world, mut robot) = world_with_robot();
    let gripper = robot.link("rg2_base").unwrap();
    let link7 = robot.link("iiwa_link_7").unwrap();

    // A pick pose over the table, tool down, 15 cm to the side; solved from the ready posture.
    let down = nalgebra::UnitQuaternion::from_axis_angle(
        &nalgebra::Vector3::y_axis(),
        std::f64::consts::PI,
    );
    let target = RobotPose::from_parts(nalgebra::Translation3::new(0.6, -0.15, 0.10), down);
    let goal = ik::solve(&chain, &target, &READY, &IkOptions::default())
        .expect("IK")
        .q;

    let mut targets = vec![0.0; 7];
    let mut previous = robot.arm_positions(&world);
    let mut fastest = [0.0_f64; 7];
    robot.set_opening_target(&mut world, 0.08);
    // 6 s (3 s each): out of the singular straight-up pose to the ready posture, then to the pick pose.
    for step in 0..1440 {
        let goal_now: &[f64] = if step < 720 { &READY } else { &goal };
        // 90% of the limits leaves room for the motors' overshoot when a target starts or stops moving.
        targets = motion::step_toward(&targets, goal_now, &limits, 0.9, DT);
        let q: [f64; 7] = targets.clone().try_into().unwrap();
        robot.set_arm_targets(&mut world, &q);
        world.step();
        let now = robot.arm_positions(&world);
        for i in 0..7 {
            fastest[i] = fastest[i].max((now[i] - previous[i]).abs() / DT);
            assert!(
                limits[i].contains(now[i], 1e-3),
                "A{} = {} outside its limits",
                i + 1,
                now[i]
            );
        }
        previous = now;
    }
    assert_sane(&world, "after the motion");
    for (i, (v, l)) in fastest.iter().zip(&limits).enumerate() {
        assert!(
            *v <= l.velocity,
            "A{} reached {v:.3} rad/s, limit {:.3}",
            i + 1,
            l.velocity
        );
    }
    let q = robot.arm_positions(&world);
    // rapier's link_7 pose at the simulated joint angles is our forward kinematics.
    let fk = link7_chain.forward(&q).unwrap();
    let sim = to_robot_pose(world.bodies[link7].position());
    assert!(
        (fk.translation.vector - sim.translation.vector).norm() < 1e-4,
        "FK {fk:?} vs rapier {sim:?}"
    );
    assert!(fk.rotation.angle_to(&sim.rotation) < 1e-3);
    // The simulated TCP (0.2 m along the gripper axis) reaches the IK target within 5 mm.
    let tcp =
        to_robot_pose(world.bodies[gripper].position()) * nalgebra::Point3::new(0.0, 0.0, 0.200);
    let error = (tcp.coords - target.translation.vector).norm();
    assert!(
        error < 0.005,
        "simulated TCP {tcp:?}, {error} m from the target"
    );
    let opening: f64 = robot.finger_positions(&world).iter().sum();
    let ratios: Vec<String> = fastest
        .iter()
        .zip(&limits)
        .map(|(v, l)| format!("{:.3}", v / l.velocity))
        .collect();
    eprintln!("TCP error {error:.2e} m, peak speed / limit {ratios:?}, opening {opening:.4} m");
    assert!((opening - 0.08).abs() < 2e-3, "opening {opening}");
    assert_eq!(TCP_LINK, "tcp");
}
