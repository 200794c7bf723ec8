//! The pick: approach, descend, close on the object and lift, and when the grasp has settled.

use super::reach::raised;
use super::*;

impl Robot {
    /// The pick state machine: approach over the grasp, descend, close until both pads are on
    /// the object, then lift a small frame or hold a large one where it lies.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn pick(
        &mut self,
        world: &PhysicsWorld,
        k: usize,
        object: &ObjectView,
        active: &mut Active,
        phase: Phase,
        s: &SkillSettings,
        next: impl Fn(&mut Active, Phase),
    ) -> Result<bool, SkillError> {
        let moved = active.aim.is_none_or(|aim| {
            (aim.translation.vector - object.grasp.translation.vector).norm() > s.replan_distance_m
        });
        match phase {
            Phase::Rise => {
                // The aim stays unset, so the approach plans afresh from up here.
                if self.settled(world) {
                    next(active, Phase::Approach);
                }
                Ok(false)
            }
            Phase::Approach => {
                self.opening = s.open_width_m;
                if moved {
                    let above = raised(&object.grasp, s.approach_height_m);
                    let tcp = self.tcp(world);
                    let below = above.translation.z - tcp.translation.z;
                    if below > s.rise_below_m {
                        // Straight up first: the way across starts clear of every frame.
                        self.goal = self.solve_near(&raised(&tcp, below), MOVE_UP_IK_ITERATIONS);
                        next(active, Phase::Rise);
                        active.aim = None;
                        return Ok(false);
                    }
                    self.check_free(world, &above)?;
                    self.goal = self.solve(&above, &self.motion.q.clone(), IK_ITERATIONS)?;
                    // The grasp itself must be reachable too, or the approach is pointless.
                    self.solve(&object.grasp, &self.goal.clone(), IK_ITERATIONS)?;
                    active.aim = Some(object.grasp);
                }
                if self.settled(world)
                    && self.opening(world) >= s.open_width_m - OPEN_BEFORE_DESCENT_M
                {
                    next(active, Phase::Descend);
                    active.aim = None;
                }
                Ok(false)
            }
            Phase::Descend => {
                if active.aim.is_none() {
                    self.goal = self.solve(&object.grasp, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(object.grasp);
                } else if moved {
                    // The pads met the frame and push it: back up and come down on it afresh.
                    active.retries += 1;
                    if active.retries > s.descend_retries {
                        return Err(SkillError::MovedUnderGripper {
                            object: k,
                            retries: active.retries,
                        });
                    }
                    next(active, Phase::Approach);
                    active.aim = None;
                    return Ok(false);
                }
                if self.settled(world) {
                    next(active, Phase::Close);
                }
                Ok(false)
            }
            Phase::Close => {
                self.opening = 0.0;
                let opening = self.opening(world);
                if opening < s.closed_on_nothing_m {
                    return Err(SkillError::ClosedOnNothing { object: k });
                }
                if active.phase_time > s.close_timeout_s {
                    return Err(SkillError::NoGrasp {
                        object: k,
                        timeout_s: s.close_timeout_s,
                    });
                }
                // The pads sink slowly into a held bar (soft contacts), so "still" means
                // closing far slower than the free closing speed, not stopped.
                let rate = (opening - active.last_opening).abs() / self.dt;
                active.last_opening = opening;
                let still = rate < STILL_CLOSING_SHARE * self.opening_rate;
                if self.pads_touch(world, object.body) && still {
                    active.still_steps += 1;
                } else {
                    active.still_steps = 0;
                }
                if active.still_steps as f64 * self.dt >= s.grasp_settle_s {
                    self.held = Some(object.body);
                    if object.needs_partner {
                        // A large frame stays where it lies until the partner holds it too.
                        return Ok(true);
                    }
                    let aim = active.aim.unwrap_or(object.grasp);
                    self.goal = self.solve_near(&raised(&aim, s.lift_height_m), IK_ITERATIONS);
                    next(active, Phase::Lift);
                }
                Ok(false)
            }
            Phase::Lift => {
                if self.held != Some(object.body) {
                    return Err(SkillError::Dropped { object: k });
                }
                Ok(self.settled(world))
            }
            other => Err(SkillError::NoPhase {
                skill: "pick",
                phase: other.name(),
            }),
        }
    }

    /// Whether the commanded motion has reached its goal and the simulated joints have followed.
    pub(super) fn settled(&self, world: &PhysicsWorld) -> bool {
        if !self.motion.has_arrived(&self.goal, COMMAND_ARRIVED_RAD) {
            return false;
        }
        let mut buffer = [0.0; MAX_ARM_JOINTS];
        let n = self.sim.read_arm_positions(world, &mut buffer);
        buffer[..n]
            .iter()
            .zip(&self.goal)
            .all(|(a, b)| (a - b).abs() <= self.settings.settle_tolerance_rad)
    }
}
