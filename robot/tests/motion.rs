//! Rate-limited joint targets.

use robot::motion::step_toward;
use robot::UrdfModel;

#[test]
fn targets_move_no_faster_than_the_velocity_limits_and_arrive_together() {
    let limits = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap()
        .limits();
    let dt = 1.0 / 240.0;
    let goal: [f64; 7] = [1.0, -1.0, 2.0, -2.0, 0.5, 1.5, -3.0];
    let mut q: Vec<f64> = vec![0.0; 7];
    let mut steps = 0;
    while q.iter().zip(&goal).any(|(a, b)| (a - b).abs() > 1e-12) {
        let next = step_toward(&q, &goal, &limits, 1.0, dt);
        for i in 0..7 {
            assert!(
                (next[i] - q[i]).abs() <= limits[i].velocity * dt + 1e-12,
                "A{} too fast",
                i + 1
            );
        }
        // Straight line in joint space: every joint has covered the same fraction of its way.
        let fraction = next[6] / goal[6];
        for i in 0..7 {
            assert!((next[i] / goal[i] - fraction).abs() < 1e-9);
        }
        q = next;
        steps += 1;
        assert!(steps < 10_000);
    }
    // The slowest joint sets the duration: A4, 2 rad at 1.309 rad/s, 1.53 s or 367 steps.
    let slowest = goal
        .iter()
        .zip(&limits)
        .map(|(g, l)| (g.abs() / (l.velocity * dt)).ceil() as usize)
        .max();
    assert_eq!(Some(steps), slowest);
    assert_eq!(steps, 367);
}

#[test]
fn a_goal_beyond_the_limits_stops_at_the_limits() {
    let limits = UrdfModel::iiwa14_rg2()
        .unwrap()
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap()
        .limits();
    let mut q = vec![0.0; 7];
    for _ in 0..2000 {
        q = step_toward(&q, &[10.0; 7], &limits, 0.5, 0.01);
    }
    for (value, l) in q.iter().zip(&limits) {
        assert_eq!(*value, l.upper);
    }
}
