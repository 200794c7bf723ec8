//! One minimum-jerk point-to-point movement (Flash & Hogan 1985), the classic model of a human reach.

use nalgebra::{Point3, Vector3};

/// Peak speed of a minimum-jerk movement, as a multiple of its mean speed |D| / T (reached at tau = 0.5).
pub const PEAK_SPEED_FACTOR: f64 = 1.875;

/// A straight movement from `from` to `to` in `duration` seconds with zero velocity and
/// acceleration at both ends; times are seconds from the segment's start, clamped to [0, T].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinimumJerk {
    /// Where the movement starts (metres, world frame).
    pub from: Point3<f64>,
    /// Where it ends.
    pub to: Point3<f64>,
    /// How long it takes, in seconds; a duration that is not positive means "already there".
    pub duration: f64,
}

impl MinimumJerk {
    /// A movement from `from` to `to` taking `duration` seconds.
    pub fn new(from: Point3<f64>, to: Point3<f64>, duration: f64) -> Self {
        Self { from, to, duration }
    }

    /// The displacement D = to - from.
    pub fn displacement(&self) -> Vector3<f64> {
        self.to - self.from
    }

    /// The normalised time tau in [0, 1], or None when the duration is not positive (or NaN).
    fn tau(&self, t: f64) -> Option<f64> {
        // A NaN duration degrades to a finished segment rather than NaN positions.
        if self.duration.is_nan() || self.duration <= 0.0 {
            return None;
        }
        Some((t / self.duration).clamp(0.0, 1.0))
    }

    /// Position at time `t`: x0 + D (10 tau^3 - 15 tau^4 + 6 tau^5).
    pub fn position(&self, t: f64) -> Point3<f64> {
        match self.tau(t) {
            None => self.to,
            Some(tau) if tau >= 1.0 => self.to,
            Some(tau) => {
                let s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
                self.from + self.displacement() * s
            }
        }
    }

    /// Velocity at time `t` (m/s): (D / T)(30 tau^2 - 60 tau^3 + 30 tau^4).
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        match self.tau(t) {
            None => Vector3::zeros(),
            Some(tau) => {
                let ds = 30.0 * tau * tau * (1.0 + tau * (-2.0 + tau));
                self.displacement() * (ds / self.duration)
            }
        }
    }

    /// Acceleration at time `t` (m/s^2): (D / T^2)(60 tau - 180 tau^2 + 120 tau^3).
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        match self.tau(t) {
            None => Vector3::zeros(),
            Some(tau) => {
                let dds = 60.0 * tau * (1.0 + tau * (-3.0 + 2.0 * tau));
                self.displacement() * (dds / (self.duration * self.duration))
            }
        }
    }

    /// Whether the movement has ended at time `t`.
    pub fn is_done(&self, t: f64) -> bool {
        self.tau(t).is_none_or(|tau| tau >= 1.0)
    }

    /// The peak speed |D| / T * 1.875 (m/s); zero for a segment that does not move.
    pub fn peak_speed(&self) -> f64 {
        if self.duration > 0.0 {
            PEAK_SPEED_FACTOR * self.displacement().norm() / self.duration
        } else {
            0.0
        }
    }

    /// The shortest duration that keeps the peak speed of a movement over `distance` at or below `max_speed`.
    pub fn min_duration(distance: f64, max_speed: f64) -> f64 {
        if max_speed > 0.0 {
            PEAK_SPEED_FACTOR * distance / max_speed
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_duration_is_already_there() {
        let m = MinimumJerk::new(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.0);
        assert!(m.is_done(0.0));
        assert_eq!(m.position(0.0), m.to);
        assert_eq!(m.velocity(0.0), Vector3::zeros());
        let nan = MinimumJerk {
            duration: f64::NAN,
            ..m
        };
        assert!(nan.is_done(0.0));
        assert_eq!(nan.position(0.5), m.to);
    }

    #[test]
    fn times_are_clamped() {
        let m = MinimumJerk::new(Point3::origin(), Point3::new(0.0, 2.0, 0.0), 1.0);
        assert_eq!(m.position(-1.0), m.from);
        assert_eq!(m.position(5.0), m.to);
        assert!(!m.is_done(0.999));
        assert!(m.is_done(1.0));
    }
}
