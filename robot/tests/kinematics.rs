//! Forward and inverse kinematics of the shipped arm against docs/method.md (Robot, Task).

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use robot::ik::{self, IkOptions};
use robot::{Pose, UrdfModel};

/// docs/method.md, Robot 1.1: heights of A1..A7 above the mounting face at q = 0.
const JOINT_HEIGHTS: [f64; 7] = [0.1475, 0.360, 0.588, 0.780, 0.9875, 1.180, 1.271];
const FLANGE_HEIGHT: f64 = 1.306;
/// docs/method.md, Robot 2.2: the TCP is 0.235 m from the link_7 origin, so 0.200 m beyond the
/// flange.
const TCP_HEIGHT: f64 = 1.306 + 0.200;

/// A bent, non-singular posture with the tool pointing down in front of the robot (A2 + A6 - A4 = pi).
const READY: [f64; 7] = [0.0, 0.5, 0.0, -1.3, 0.0, 1.3416, 0.0];

#[test]
fn at_q_zero_every_joint_and_the_flange_are_at_the_tabled_heights() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let flange = model
        .chain(
            robot::description::BASE_LINK,
            robot::description::FLANGE_LINK,
        )
        .unwrap();
    let frames = flange.joint_frames(&[0.0; 7]).unwrap();
    for (i, (frame, height)) in frames.iter().zip(JOINT_HEIGHTS).enumerate() {
        let p = frame.translation.vector;
        assert!(
            (p.z - height).abs() < 1e-3,
            "A{} at {} m, table {height}",
            i + 1,
            p.z
        );
        assert!(
            p.x.abs() < 1e-12 && p.y.abs() <= 0.0707 + 1e-12,
            "A{} at {p:?}",
            i + 1
        );
    }
    let pose = flange.forward(&[0.0; 7]).unwrap();
    let p = pose.translation.vector;
    assert!((p.z - FLANGE_HEIGHT).abs() < 1e-3, "flange at {} m", p.z);
    // The y offsets cancel: the flange is on the A1 axis, and its frame is the base frame's.
    assert!(
        p.x.abs() < 1e-9 && p.y.abs() < 1e-9,
        "flange off axis: {p:?}"
    );
    assert!(pose.rotation.angle() < 1e-12);
    let tcp = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap()
        .forward(&[0.0; 7])
        .unwrap();
    assert!(
        (tcp.translation.z - TCP_HEIGHT).abs() < 1e-9,
        "tcp at {}",
        tcp.translation.z
    );
}

#[test]
fn reach_from_the_shoulder_is_the_r820_plus_the_flange() {
    // A2 at 90 deg lays the arm out horizontally: the flange is 0.42 + 0.40 + 0.126 = 0.946 m from
    // the A2 axis, at the shoulder height.
    let chain = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(
            robot::description::BASE_LINK,
            robot::description::FLANGE_LINK,
        )
        .unwrap();
    let q = [0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0];
    let p = chain.forward(&q).unwrap().translation.vector;
    assert!(
        (p.x - 0.946).abs() < 1e-3 && (p.z - 0.360).abs() < 1e-3,
        "{p:?}"
    );
}

#[test]
fn the_jacobian_matches_finite_differences_of_forward_kinematics() {
    let chain = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let q = [0.3, 0.5, -0.4, -1.2, 0.7, 1.1, -0.6];
    let (pose, jacobian) = chain.jacobian(&q).unwrap();
    let h = 1e-6;
    for i in 0..7 {
        let mut qh = q;
        qh[i] += h;
        let moved = chain.forward(&qh).unwrap();
        let dv = (moved.translation.vector - pose.translation.vector) / h;
        let dw = (moved.rotation * pose.rotation.inverse()).scaled_axis() / h;
        for r in 0..3 {
            assert!((jacobian[(r, i)] - dv[r]).abs() < 1e-5, "linear ({r},{i})");
            assert!(
                (jacobian[(r + 3, i)] - dw[r]).abs() < 1e-5,
                "angular ({r},{i})"
            );
        }
    }
}

/// The tool pointing straight down (tool z = -base z, tool x = -base x at yaw 0, as in [`READY`]),
/// turned by `yaw` about the vertical.
fn downward(x: f64, y: f64, z: f64, yaw: f64) -> Pose {
    let down = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
    Pose::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down,
    )
}

/// Pick and pre-pick poses along a 60 cm section of table in front of the robot: every 5 cm of
/// the section, fingers across and along it, the TCP 5 cm above the mounting face
/// 0.5, 0.6 and 0.7 m in front of the base, and 20 cm above it at 0.6 m (pre-pick).
///
/// The authors' pick coordinates (x 0.75, z 0.9955; docs/method.md, Task 3) are in their pedestal
/// frame and out of reach in the arm-base frame, so the section is placed here at x = 0.6 m in
/// front of the base, y from -0.3 to +0.3 m; the scene will fix the real placement.
#[test]
fn ik_reaches_pick_poses_over_the_whole_60_cm_section_within_the_limits() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let chain = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let limits = chain.limits();
    let options = IkOptions::default();
    let mut worst: f64 = 0.0;
    let mut count = 0;
    let mut iterations = 0;
    for step in 0..=12 {
        let y = -0.30 + 0.05 * step as f64;
        for (x, z) in [(0.5, 0.05), (0.6, 0.05), (0.7, 0.05), (0.6, 0.20)] {
            for yaw in [
                -std::f64::consts::FRAC_PI_2,
                0.0,
                std::f64::consts::FRAC_PI_2,
            ] {
                let target = downward(x, y, z, yaw);
                let solution = ik::solve(&chain, &target, &READY, &options)
                    .unwrap_or_else(|e| panic!("x {x} y {y:.2} z {z} yaw {yaw:.2}: {e}"));
                for (i, (value, l)) in solution.q.iter().zip(&limits).enumerate() {
                    assert!(
                        l.contains(*value, 0.0),
                        "A{} = {value} outside limits",
                        i + 1
                    );
                }
                // Check with a fresh forward pass, not the solver's own bookkeeping.
                let reached = chain.forward(&solution.q).unwrap();
                let error = (reached.translation.vector - target.translation.vector).norm();
                assert!(error < 0.005, "y {y:.2} z {z}: {error} m");
                assert!(
                    reached.rotation.angle_to(&target.rotation) < 0.01,
                    "y {y:.2} z {z}: orientation"
                );
                worst = worst.max(error);
                iterations = iterations.max(solution.iterations);
                count += 1;
            }
        }
    }
    assert_eq!(count, 156);
    eprintln!("worst error {worst:.2e} m, most iterations {iterations}");
    assert!(worst < 1e-3, "worst position error {worst}");
}

#[test]
fn ik_stays_within_the_limits_when_the_target_is_out_of_reach() {
    let chain = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let limits = chain.limits();
    let target = downward(1.6, 0.0, 0.0, 0.0);
    match ik::solve(&chain, &target, &READY, &IkOptions::default()) {
        Err(robot::IkError::NotConverged { best }) => {
            assert!(best.position_error > 0.3);
            for (value, l) in best.q.iter().zip(&limits) {
                assert!(l.contains(*value, 0.0));
            }
        }
        other => panic!("expected no convergence, got {other:?}"),
    }
}

#[test]
fn ik_rejects_a_bad_seed_or_target() {
    let chain = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let target = downward(0.6, 0.0, 0.1, 0.0);
    assert!(ik::solve(&chain, &target, &READY[..6], &IkOptions::default()).is_err());
    let nan = downward(f64::NAN, 0.0, 0.1, 0.0);
    assert!(matches!(
        ik::solve(&chain, &nan, &READY, &IkOptions::default()),
        Err(robot::IkError::TargetNotFinite)
    ));
}
