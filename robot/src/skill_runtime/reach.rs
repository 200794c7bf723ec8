//! Reaching: joint goals for tool poses by inverse kinematics, and the check that a gripper
//! pose is clear of the scene's fixed parts.

use super::*;

impl Robot {
    /// Joint angles that put the tool at `target` (world frame), or why not.
    pub(super) fn solve(
        &self,
        target: &Pose,
        seed: &[f64],
        iterations: usize,
    ) -> Result<Vec<f64>, SkillError> {
        let local = self.base.inverse() * target;
        let options = IkOptions {
            max_iterations: iterations,
            rest_posture: Some(self.settings.home.clone()),
            ..IkOptions::default()
        };
        let p = target.translation.vector;
        let attempt = |seed: &[f64]| match ik::solve(&self.chain, &local, seed, &options) {
            Ok(solution) => Ok(solution.q),
            Err(crate::IkError::NotConverged { best })
                if best.position_error <= self.settings.reach_tolerance_m
                    && best.orientation_error <= REACH_ORIENTATION_TOLERANCE_RAD =>
            {
                Ok(best.q)
            }
            Err(e) => Err(e),
        };
        // From an arm bent far from home the solver can settle in a local minimum tens of
        // centimetres off a pose that is well within reach; a second start from the home
        // posture (the planner then moves the arm over in joint space) finds it.
        let home = &self.settings.home[..];
        attempt(seed)
            .or_else(|first| {
                if seed == home {
                    Err(first)
                } else {
                    attempt(home).map_err(|_| first)
                }
            })
            .map_err(|source| SkillError::OutOfReach {
                position: [p.x, p.y, p.z],
                source: Box::new(source),
            })
    }

    /// The best joint angles toward `target` from the current goal; used while moving with an
    /// object, where stopping on a failed solve would be worse than getting close.
    pub(super) fn solve_near(&self, target: &Pose, iterations: usize) -> Vec<f64> {
        let local = self.base.inverse() * target;
        let options = IkOptions {
            max_iterations: iterations,
            rest_posture: Some(self.settings.home.clone()),
            ..IkOptions::default()
        };
        match ik::solve(&self.chain, &local, &self.goal, &options) {
            Ok(solution) => solution.q,
            Err(crate::IkError::NotConverged { best }) => best.q,
            Err(_) => self.goal.clone(),
        }
    }

    /// Fails if the gripper at tool pose `tcp` would overlap a fixed part of the scene (table,
    /// container, pedestal): such a request is refused before the arm moves.
    pub(super) fn check_free(&self, world: &PhysicsWorld, tcp: &Pose) -> Result<(), SkillError> {
        // The gripper's body and the open pads as one box (the profile's grasp box).
        let half = Vector::new(
            self.grasp.box_half_x_m as f32,
            0.5 * self.gripper.max_opening_m as f32,
            self.grasp.box_half_z_m as f32,
        );
        let shape = Cuboid::new(half);
        let centre = tcp * nalgebra::Translation3::new(0.0, 0.0, self.grasp.box_centre_z_m);
        let own = &self.bodies;
        let predicate =
            |_: ColliderHandle, c: &Collider| c.parent().is_none_or(|p| !own.contains(&p));
        let filter = QueryFilter::only_fixed().predicate(&predicate);
        let hit = world
            .intersect_shape(pose_to_rapier(&centre), &shape, filter)
            .next()
            .map(|(handle, _)| handle);
        match hit {
            Some(handle) => {
                let p = tcp.translation.vector;
                Err(SkillError::IntoFixedPart {
                    position: [p.x, p.y, p.z],
                    collider: handle.into_raw_parts(),
                })
            }
            None => Ok(()),
        }
    }
}

/// `pose` moved up by `height` along the world z axis.
pub(super) fn raised(pose: &Pose, height: f64) -> Pose {
    nalgebra::Translation3::new(0.0, 0.0, height) * pose
}
