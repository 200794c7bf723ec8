//! The skills as phases: one step of the active skill (every skill but the pick's own phases,
//! which are in `pick.rs`).

use super::reach::raised;
use super::*;

impl Robot {
    /// One step of the active skill: Ok(true) when it has just finished.
    pub(super) fn advance(
        &mut self,
        world: &PhysicsWorld,
        context: &SkillContext,
        active: &mut Active,
    ) -> Result<bool, SkillError> {
        let s = self.settings.clone();
        let next = |active: &mut Active, phase: Phase| {
            active.phase = phase;
            active.phase_time = 0.0;
            active.still_steps = 0;
        };
        match (active.skill.clone(), active.phase) {
            (_, Phase::Finished) => Ok(false),
            (Skill::Home, Phase::GoHome) | (Skill::Withdraw, Phase::GoHome) => {
                self.opening = s.open_width_m;
                self.goal = s.home.clone();
                Ok(self.settled(world))
            }
            (Skill::MoveTo(pose), Phase::Moving) => {
                if active.aim.is_none() {
                    self.check_free(world, &pose)?;
                    self.goal = self.solve(&pose, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(pose);
                }
                Ok(self.settled(world))
            }
            (Skill::Pick(k), phase) => {
                let object = context.object.clone().ok_or(SkillError::ObjectMissing {
                    skill: "pick",
                    object: k,
                })?;
                self.pick(world, k, &object, active, phase, &s, next)
            }
            (Skill::Place { .. }, Phase::Transfer) => {
                if self.held.is_none() {
                    return Err(SkillError::HoldsNothing);
                }
                if active.aim.is_none() {
                    self.goal = self.solve(&context.drop, &self.motion.q.clone(), IK_ITERATIONS)?;
                    active.aim = Some(context.drop);
                }
                if self.settled(world) {
                    next(active, Phase::Release);
                }
                Ok(false)
            }
            (Skill::Place { .. }, Phase::Release) | (Skill::HoldWith(_), Phase::Release) => {
                self.opening = s.open_width_m;
                if self.opening(world) >= s.open_width_m - OPEN_AFTER_RELEASE_M {
                    self.held = None;
                    // Out over the walls whatever the height it let go at (a frame carried with
                    // the partner is set down low in the container): the next move goes across.
                    let tcp = self.tcp(world);
                    let lift = s.retreat_height_m
                        + (context.drop.translation.z - tcp.translation.z).max(0.0);
                    let up = raised(&tcp, lift);
                    self.goal = self.solve_near(&up, MOVE_UP_IK_ITERATIONS);
                    next(active, Phase::Retreat);
                }
                Ok(false)
            }
            (_, Phase::Retreat) => Ok(self.settled(world)),
            (Skill::HoldWith(k), Phase::AwaitPartner) => {
                let object = context.object.clone().ok_or(SkillError::ObjectMissing {
                    skill: "hold_with",
                    object: k,
                })?;
                if self.held != Some(object.body) {
                    return Err(SkillError::NotHeld { object: k });
                }
                if active.phase_time > s.partner_timeout_s {
                    return Err(SkillError::PartnerTimeout {
                        object: k,
                        timeout_s: s.partner_timeout_s,
                    });
                }
                if object.partner_holds {
                    self.opening = 0.0;
                    next(active, Phase::Follow);
                    active.aim = None;
                } else {
                    // Squeezing a frame that lies on the table for long lets the contact
                    // correction work its bar up between the pads: hold the pads where they
                    // closed instead of pressing on.
                    if active.last_opening.is_nan() {
                        active.last_opening = self.opening(world);
                    }
                    self.opening = active.last_opening;
                }
                Ok(false)
            }
            (Skill::HoldWith(k), Phase::Follow) => {
                let object = context.object.clone();
                let partner_holds = object.as_ref().is_some_and(|o| o.partner_holds);
                if !partner_holds {
                    next(active, Phase::Release);
                    return Ok(false);
                }
                if self.held.is_none() {
                    return Err(SkillError::LostGrip { object: k });
                }
                // The partner moves the frame; the gripper goes where its grasp now is (the
                // hand's pose plus a fixed offset would ignore the frame turning in the grip,
                // and the disagreement would be fought out through the pads).
                if let Some(object) = object {
                    // Keep the heading the carry started with: the partner does not turn the
                    // frame, and following a turn the arm itself caused would only feed it.
                    let heading = active.aim.get_or_insert(object.grasp).rotation;
                    let target = Pose::from_parts(object.grasp.translation, heading);
                    self.goal = self.solve_near(&target, FOLLOW_IK_ITERATIONS);
                }
                // Following lasts as long as the partner carries: no phase timeout.
                active.phase_time = 0.0;
                Ok(false)
            }
            (Skill::Withdraw, Phase::Backoff) => {
                self.opening = s.open_width_m;
                if active.aim.is_none() {
                    let up = raised(&self.tcp(world), s.retreat_height_m);
                    self.goal = self.solve_near(&up, MOVE_UP_IK_ITERATIONS);
                    active.aim = Some(up);
                }
                if self.settled(world) {
                    next(active, Phase::GoHome);
                }
                Ok(false)
            }
            (skill, phase) => Err(SkillError::NoPhase {
                skill: skill.name(),
                phase: phase.name(),
            }),
        }
    }
}
