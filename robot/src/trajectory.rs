//! Joint-space motion that respects velocity and acceleration limits and can change its goal at
//! any step: the state carries the commanded velocity, so a new goal bends the motion smoothly
//! instead of jerking the motors (rapier's motors chase whatever target they are given).

use crate::model::JointLimits;

/// Speed below which a joint counts as stopped, rad/s or m/s (rounding, not motion).
const STOPPED_SPEED: f64 = 1e-9;

/// The least share of the limits a motion runs at, so a speed of 0 still arrives.
const LEAST_SPEED_SHARE: f64 = 1e-3;

/// Relative slack on the one-step braking bound, for rounding in `l.acceleration * speed * dt`.
const ROUNDING_SLACK: f64 = 1e-9;

/// Distance from the goal within which a motion slow enough to stop in one step snaps onto it,
/// rad or m (no endless creep toward it).
const SNAP_DISTANCE: f64 = 1e-4;

/// One joint's limits for motion: position range, speed and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Lowest position, rad or m.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed, per second.
    pub velocity: f64,
    /// Largest acceleration, per second squared.
    pub acceleration: f64,
}

impl AxisLimits {
    /// Limits from a URDF joint's and an acceleration.
    pub fn new(limits: &JointLimits, acceleration: f64) -> Self {
        Self {
            lower: limits.lower,
            upper: limits.upper,
            velocity: limits.velocity,
            acceleration,
        }
    }
}

/// The commanded joint positions and velocities of a moving arm.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMotion {
    /// Commanded positions (the motor targets).
    pub q: Vec<f64>,
    /// Commanded velocities.
    pub v: Vec<f64>,
}

impl JointMotion {
    /// At rest at `q`.
    pub fn at_rest(q: &[f64]) -> Self {
        Self {
            q: q.to_vec(),
            v: vec![0.0; q.len()],
        }
    }

    /// Largest distance of any joint from `goal`.
    pub fn distance_to(&self, goal: &[f64]) -> f64 {
        self.q
            .iter()
            .zip(goal)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    /// Whether the motion is at `goal` and stopped (within `tolerance`, rad or m).
    pub fn has_arrived(&self, goal: &[f64], tolerance: f64) -> bool {
        self.distance_to(goal) <= tolerance && self.v.iter().all(|v| v.abs() <= STOPPED_SPEED)
    }

    /// Advances `dt` seconds toward `goal` (clamped to the position limits) along the straight
    /// line in joint space, at no more than `speed` (0..1) of the velocity and acceleration
    /// limits, braking so as to stop at the goal.
    pub fn step(&mut self, goal: &[f64], limits: &[AxisLimits], speed: f64, dt: f64) {
        let speed = speed.clamp(LEAST_SPEED_SHARE, 1.0);
        let goal: Vec<f64> = goal
            .iter()
            .zip(limits)
            .map(|(g, l)| g.clamp(l.lower, l.upper))
            .collect();
        let delta: Vec<f64> = goal.iter().zip(&self.q).map(|(g, q)| g - q).collect();
        let distance = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
        // The path speed every joint can follow along the unit direction, and the braking
        // acceleration along it: the most constrained joint decides.
        let (mut path_velocity, mut path_acceleration) = (f64::INFINITY, f64::INFINITY);
        if distance > 0.0 {
            for (d, l) in delta.iter().zip(limits) {
                let share = d.abs() / distance;
                if share > 0.0 {
                    path_velocity = path_velocity.min(l.velocity * speed / share);
                    path_acceleration = path_acceleration.min(l.acceleration * speed / share);
                }
            }
        }
        let along = if distance > 0.0 {
            // The fastest speed that still stops at the goal when braking in whole steps of
            // a*dt: n(n+1)/2 * a*dt^2 = distance with v = n*a*dt (the continuous sqrt(2ad)
            // would arrive a little too fast and need one harder step to stop).
            let a_dt = path_acceleration * dt;
            let braking = a_dt * ((0.25 + 2.0 * distance / (a_dt * dt)).sqrt() - 0.5);
            path_velocity.min(braking).min(distance / dt)
        } else {
            0.0
        };
        // Stopping at once is within the acceleration limits only if every joint was already
        // as slow as one step of braking.
        let slow = self
            .v
            .iter()
            .zip(limits)
            .all(|(v, l)| v.abs() <= l.acceleration * speed * dt * (1.0 + ROUNDING_SLACK));
        for i in 0..self.q.len() {
            let l = &limits[i];
            let wanted = if distance > 0.0 {
                delta[i] / distance * along
            } else {
                0.0
            };
            let dv = l.acceleration * speed * dt;
            let v = wanted
                .clamp(self.v[i] - dv, self.v[i] + dv)
                .clamp(-l.velocity * speed, l.velocity * speed);
            let q = (self.q[i] + v * dt).clamp(l.lower, l.upper);
            // Hitting a position limit stops the joint there.
            self.v[i] = (q - self.q[i]) / dt;
            self.q[i] = q;
        }
        // Within a step's worth of braking of the goal: arrive and stop (no endless creep).
        let close = self.distance_to(&goal);
        if slow && close <= SNAP_DISTANCE {
            self.q = goal;
            self.v.iter_mut().for_each(|v| *v = 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Accelerations of an arm's joints for the tests, rad/s^2 (the iiwa 14's, as its profile).
    const ACCELERATIONS: [f64; 7] = [8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72];

    fn limits() -> Vec<AxisLimits> {
        ACCELERATIONS
            .iter()
            .enumerate()
            .map(|(i, &acceleration)| AxisLimits {
                lower: -2.0,
                upper: 2.0,
                velocity: 1.0 + 0.2 * i as f64,
                acceleration,
            })
            .collect()
    }

    #[test]
    fn reaches_the_goal_within_velocity_and_acceleration_limits() {
        let limits = limits();
        let goal = [1.0, -0.5, 0.3, 1.5, -1.0, 0.2, 0.0];
        let mut m = JointMotion::at_rest(&vec![0.0; limits.len()]);
        let dt = 1.0 / 240.0;
        let mut v_prev = m.v.clone();
        for step in 0..2400 {
            // Change of mind half-way: the motion bends without breaking the limits.
            let g: Vec<f64> = if step < 100 {
                vec![-1.0; limits.len()]
            } else {
                goal.to_vec()
            };
            m.step(&g, &limits, 0.8, dt);
            for i in 0..limits.len() {
                assert!(m.v[i].abs() <= limits[i].velocity * 0.8 + 1e-9);
                let a = (m.v[i] - v_prev[i]).abs() / dt;
                assert!(
                    a <= limits[i].acceleration * 0.8 + 1e-6,
                    "joint {i}: {a} at step {step}, v {} -> {}, q {:?}",
                    v_prev[i],
                    m.v[i],
                    m.q
                );
            }
            v_prev = m.v.clone();
        }
        assert!(m.has_arrived(&goal, 1e-9), "{:?}", m.q);
    }

    #[test]
    fn a_goal_beyond_the_limits_stops_at_the_limit() {
        let limits = limits();
        let mut m = JointMotion::at_rest(&vec![0.0; limits.len()]);
        for _ in 0..5000 {
            m.step(&vec![5.0; limits.len()], &limits, 1.0, 1.0 / 240.0);
        }
        assert!(m.q.iter().all(|&q| q == 2.0));
    }
}
