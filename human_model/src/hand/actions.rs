//! Starting each kind of script action: where the hand's plan for it comes from.

use nalgebra::Vector3;

use super::{Activity, Flow, Hand};
use crate::event::{HandEventKind, SkipReason};
use crate::script::Action;
use crate::view::{HandCommand, HandView};

impl Hand {
    /// Starts the next action at time `t`, or finishes the script when there is none.
    pub(super) fn start_next(
        &mut self,
        t: f64,
        view: &impl HandView,
        command: &mut HandCommand,
    ) -> Flow {
        let Some(action) = self.actions.get(self.next).cloned() else {
            self.record(t, HandEventKind::Finished);
            self.activity = Activity::Finished;
            return Flow::Stay;
        };
        self.next += 1;
        // Only the release that ends a carry rises out of the container after it.
        if !matches!(action, Action::Release {}) {
            self.rise_to = None;
        }
        let s = self.settings;
        let object = self.last_reached;
        let skipped = object.is_some() && object == self.skipping;
        match (action, object) {
            (
                Action::Reach {
                    object,
                    duration_s,
                    offset_m,
                },
                _,
            ) => {
                self.last_reached = Some(object);
                self.skipping = None;
                self.focus = Some(object);
                let Some(target) = view.grasp_point(object) else {
                    return self.skip(t, object, SkipReason::Gone);
                };
                self.record(t, HandEventKind::ReachStarted { object });
                let offset = Vector3::from(offset_m);
                let path =
                    self.reach_path(t, target + offset, duration_s.unwrap_or(s.reach_duration_s));
                self.activity = Activity::Reach {
                    object,
                    path,
                    target,
                    offset,
                    corrections: 0,
                };
                Flow::Stay
            }
            (Action::Grasp {}, Some(object)) => {
                if skipped || view.grasp_point(object).is_none() {
                    return self.skip(t, object, SkipReason::Gone);
                }
                command.attach = Some(object);
                self.activity = Activity::Grasp { object };
                Flow::Stay
            }
            (Action::CarryToContainer { duration_s }, Some(reached)) => match view.holding() {
                None if skipped => self.skip(t, reached, SkipReason::Gone),
                None => self.skip(t, reached, SkipReason::NotHeld),
                Some(held) => {
                    self.held = Some(held);
                    let duration = duration_s.unwrap_or(s.carry_duration_s);
                    if view.needs_partner(held) && !view.partner_holds(held) {
                        self.record(t, HandEventKind::WaitingForPartner { object: held });
                        self.activity = Activity::WaitPartner {
                            object: held,
                            since: t,
                            duration,
                        };
                    } else {
                        self.begin_carry(t, held, duration, view);
                    }
                    Flow::Stay
                }
            },
            (Action::Release {}, Some(reached)) => match view.holding() {
                Some(held) => self.release(t, held, command),
                None if skipped => self.skip(t, reached, SkipReason::Gone),
                None => self.skip(t, reached, SkipReason::NotHeld),
            },
            // Only an unvalidated script has these before any reach: there is no object to act on.
            (Action::Grasp {} | Action::CarryToContainer { .. } | Action::Release {}, None) => {
                Flow::Next
            }
            (
                Action::Hover {
                    p_cm,
                    duration_s,
                    offset_m,
                },
                _,
            ) => {
                self.focus = None;
                let to = view.hover_point(p_cm) + Vector3::from(offset_m);
                let path = self.move_path(t, to, duration_s.unwrap_or(s.reach_duration_s));
                self.activity = Activity::Hover { p_cm, path };
                Flow::Stay
            }
            (Action::Wait { seconds }, _) => {
                self.activity = Activity::Wait { until: t + seconds };
                Flow::Next
            }
            (
                Action::Leave {
                    duration_s,
                    offset_m,
                },
                _,
            ) => {
                self.focus = None;
                let to = view.rest_point() + Vector3::from(offset_m);
                let path = self.move_path(t, to, duration_s.unwrap_or(s.reach_duration_s));
                self.activity = Activity::Leave { path };
                Flow::Stay
            }
        }
    }
}
