//! Properties of the minimum-jerk profile.

use human_model::MinimumJerk;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

fn point() -> impl Strategy<Value = Point3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

proptest! {
    #[test]
    fn ends_at_rest_and_exactly(from in point(), to in point(), duration in 0.05..5.0f64) {
        let m = MinimumJerk::new(from, to, duration);
        let scale = 1.0 + m.displacement().norm() / (duration * duration);
        for t in [0.0, duration] {
            prop_assert!(m.velocity(t).norm() <= 1e-12 * scale);
            prop_assert!(m.acceleration(t).norm() <= 1e-9 * scale);
        }
        prop_assert_eq!(m.position(0.0), from);
        prop_assert_eq!(m.position(duration), to);
        prop_assert!(m.is_done(duration) && !m.is_done(0.5 * duration));
    }

    #[test]
    fn peak_speed_at_mid_time(from in point(), to in point(), duration in 0.05..5.0f64) {
        let m = MinimumJerk::new(from, to, duration);
        let expected = 1.875 * (to - from).norm() / duration;
        prop_assert!((m.velocity(0.5 * duration).norm() - expected).abs() <= 1e-9 * (1.0 + expected));
        prop_assert!((m.peak_speed() - expected).abs() <= 1e-9 * (1.0 + expected));
        for i in 0..=100 {
            let t = duration * i as f64 / 100.0;
            prop_assert!(m.velocity(t).norm() <= expected * (1.0 + 1e-12) + 1e-12);
        }
    }

    #[test]
    fn monotone_along_the_displacement(from in point(), to in point(), duration in 0.05..5.0f64) {
        let m = MinimumJerk::new(from, to, duration);
        let d = m.displacement();
        let mut previous = 0.0;
        for i in 0..=200 {
            let t = duration * i as f64 / 200.0;
            let offset = m.position(t) - from;
            let along = offset.dot(&d);
            prop_assert!(along >= previous - 1e-12);
            // The path is straight: no component across D.
            prop_assert!((offset - d * (along / d.norm_squared().max(1e-300))).norm() <= 1e-9);
            previous = along;
        }
    }

    #[test]
    fn derivatives_match_finite_differences(from in point(), to in point(), duration in 0.2..5.0f64, u in 0.05..0.95f64) {
        let m = MinimumJerk::new(from, to, duration);
        let t = u * duration;
        let h = 1e-5 * duration;
        let v = (m.position(t + h) - m.position(t - h)) / (2.0 * h);
        let a = (m.velocity(t + h) - m.velocity(t - h)) / (2.0 * h);
        prop_assert!((v - m.velocity(t)).norm() <= 1e-5 * (1.0 + v.norm()));
        prop_assert!((a - m.acceleration(t)).norm() <= 1e-4 * (1.0 + a.norm()));
    }
}

#[test]
fn known_values() {
    let m = MinimumJerk::new(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 2.0);
    assert!((m.position(1.0).x - 0.5).abs() < 1e-15);
    assert!((m.velocity(1.0).x - 0.9375).abs() < 1e-15);
    assert_eq!(m.acceleration(1.0), Vector3::zeros());
    assert_eq!(MinimumJerk::min_duration(1.0, 1.875), 1.0);
}
