//! Joint-space motion within the velocity limits: rapier's motors chase their targets with no
//! speed limit, so targets are moved toward a goal no faster than each joint's URDF velocity.

use crate::model::JointLimits;

/// The next targets after `dt` seconds, moving each joint from `current` toward `goal` at no more
/// than its velocity limit (scaled by `speed`, 0..1) and never outside its position limits.
/// All joints are scaled together, so the motion stays on the straight line in joint space.
pub fn step_toward(
    current: &[f64],
    goal: &[f64],
    limits: &[JointLimits],
    speed: f64,
    dt: f64,
) -> Vec<f64> {
    let speed = speed.clamp(0.0, 1.0);
    // The fraction of the remaining way every joint can cover this step; the slowest joint decides.
    let fraction = current
        .iter()
        .zip(goal)
        .zip(limits)
        .map(|((&from, &to), l)| {
            let distance = (l.clamp(to) - from).abs();
            let reach = l.velocity * speed * dt;
            if distance <= reach {
                1.0
            } else {
                reach / distance
            }
        })
        .fold(1.0_f64, f64::min);
    current
        .iter()
        .zip(goal)
        .zip(limits)
        .map(|((&from, &to), l)| l.clamp(from + (l.clamp(to) - from) * fraction))
        .collect()
}
