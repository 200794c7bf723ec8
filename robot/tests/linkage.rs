//! The published RG2 as a linkage: its opening table (from the pads' geometry) spans 104 mm to
//! closed and inverts; in both fidelities the pads reach a commanded opening and every follower
//! stays at its mimic of `finger_joint`, open, closing and at rest.

use rapier3d::prelude::*;
use robot::physics::{insert_robot_as, ArmDynamics, Articulation, MotorGains};
use robot::robots::{resolve, PUBLISHED};

const DT: f32 = 1.0 / 240.0;
/// Slack on a simulated opening against its target, m.
const OPENING_TOLERANCE_M: f64 = 2e-3;
/// Slack on a follower against its mimic of the driver, rad.
const MIMIC_TOLERANCE_RAD: f64 = 0.02;

#[test]
fn the_opening_table_spans_the_rg2s_stroke_and_inverts() {
    let robot = resolve(PUBLISHED).expect("the published robot");
    let linkage = robot.linkage().expect("a linkage");
    assert_eq!(linkage.driver, "finger_joint");
    assert_eq!(linkage.followers.len(), 5);
    let (lo, hi) = linkage.range();
    assert!(
        (linkage.opening_at(lo) - 0.104).abs() < 1e-3,
        "{}",
        linkage.opening_at(lo)
    );
    assert!(
        linkage.opening_at(hi).abs() < 2e-3,
        "{}",
        linkage.opening_at(hi)
    );
    for opening in [0.01, 0.035, 0.06, 0.1] {
        let back = linkage.opening_at(linkage.position_for(opening));
        assert!((back - opening).abs() < 1e-6, "{opening} -> {back}");
    }
    // Beyond the stroke the driver stops at its limits.
    assert_eq!(linkage.position_for(0.2), lo);
    assert_eq!(linkage.position_for(-0.1), hi);
    assert!(linkage.opening_rate(0.5 * (lo + hi)) > 0.0);
}

fn world() -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = DT;
    world
}

/// Every follower's simulated position against its mimic of the driver's.
fn worst_mimic_error(
    robot: &Articulation,
    world: &PhysicsWorld,
    linkage: &robot::linkage::Linkage,
) -> f64 {
    let positions = robot.gripper_joint_positions(world);
    let driver = positions[0];
    linkage
        .followers
        .iter()
        .zip(&positions[1..])
        .map(|(f, &q)| (q - (f.multiplier * driver + f.offset)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn in_both_fidelities_the_pads_reach_the_opening_and_the_followers_keep_their_mimic() {
    let loaded = resolve(PUBLISHED).expect("the published robot");
    let linkage = loaded.linkage().expect("a linkage");
    let home = loaded.profile.arm.home.clone();
    for dynamics in ArmDynamics::ALL {
        let mut world = world();
        let mut sim = insert_robot_as(
            &loaded,
            &mut world,
            Pose::IDENTITY,
            MotorGains::default(),
            dynamics,
        )
        .expect("inserts");
        assert_eq!(
            sim.fingers.len(),
            6,
            "{dynamics}: the driver and five followers"
        );
        sim.set_posture(&mut world, &home, 0.08);
        for (target, steps) in [(0.08, 120), (0.03, 240), (0.09, 240)] {
            for _ in 0..steps {
                sim.set_arm_targets(&mut world, &home);
                sim.set_opening_target(&mut world, target);
                sim.set_grip_force(&mut world, 40.0);
                world.step();
                let error = worst_mimic_error(&sim, &world, &linkage);
                assert!(
                    error < MIMIC_TOLERANCE_RAD,
                    "{dynamics}: a follower is {error} rad off its mimic"
                );
            }
            let opening: f64 = sim.finger_positions(&world).iter().sum();
            assert!(
                (opening - target).abs() < OPENING_TOLERANCE_M,
                "{dynamics}: opening {opening} for {target}"
            );
        }
    }
}
