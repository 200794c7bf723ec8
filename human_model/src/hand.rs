//! The hand's state machine: plays a [`Script`] one physics step at a time against a [`HandView`].
//!
//! Every movement is a chain of minimum-jerk segments planned from where the hand is at the
//! step it starts, so the position never jumps. A reach aims at the grasp point seen when it starts;
//! if the object has moved more than `track_tolerance_m` by the end, a short corrective
//! segment follows (at most `max_corrections`), which tracks slow targets without re-planning
//! mid-flight. A reach whose object is gone stops where the hand is, and the grasp, carry and
//! release after it are skipped.

use nalgebra::{Point3, Vector3};

use crate::event::{HandEvent, HandEventKind, HandPhase, SkipReason};
use crate::path::Path;
use crate::script::{Action, Script};
use crate::settings::HandSettings;
use crate::view::{HandCommand, HandView};

mod actions;

/// What the hand is busy with between steps.
#[derive(Debug, Clone)]
enum Activity {
    /// Start the next action on this step.
    Start,
    /// Moving to `object`'s grasp point, planned for `target` (without the offset).
    Reach {
        object: usize,
        path: Path,
        target: Point3<f64>,
        offset: Vector3<f64>,
        corrections: usize,
    },
    /// Still until `until`.
    Dwell { until: f64 },
    /// Attach asked for on the previous step.
    Grasp { object: usize },
    /// Holding `object` still since `since`, until the partner holds it too; then a carry of `duration`.
    WaitPartner {
        object: usize,
        since: f64,
        duration: f64,
    },
    /// Carrying `object` along `path`.
    Carry { object: usize, path: Path },
    /// Rising along `path` after a release low in the container.
    Rise { path: Path },
    /// Moving to the hover point above `p_cm`.
    Hover { p_cm: f64, path: Path },
    /// A `wait` action, until `until`.
    Wait { until: f64 },
    /// Moving to the rest point.
    Leave { path: Path },
    /// The script has ended.
    Finished,
}

/// Whether an activity used up this step or ended on it (so the next one starts at once).
enum Flow {
    Stay,
    Next,
}

/// The scripted human hand: call [`Hand::step`] once per physics step.
#[derive(Debug, Clone)]
pub struct Hand {
    actions: Vec<Action>,
    settings: HandSettings,
    next: usize,
    activity: Activity,
    stepped: bool,
    position: Point3<f64>,
    /// The object last reached for: the one `grasp`, `carry_to_container` and `release` are about.
    last_reached: Option<usize>,
    /// The object the human attends to (set by a reach, cleared by release, hover, leave, skip).
    focus: Option<usize>,
    /// The object the hand holds, as last confirmed by the view.
    held: Option<usize>,
    /// A gone object whose remaining grasp, carry and release are skipped.
    skipping: Option<usize>,
    /// Where the hand rises to after the release that ends the current carry, if that carry
    /// set its frame down below the height it crossed at.
    rise_to: Option<Point3<f64>>,
    /// Where the hand backs out to, the way it came in, before it moves anywhere else after a
    /// reach that came down onto an object it did not carry off: a hand leaving sideways sweeps
    /// the frames beside it along the table (docs/embodied-evolution.md, the human's scripts).
    back_out: Option<Point3<f64>>,
    events: Vec<HandEvent>,
}

impl Hand {
    /// A hand at `start` that will play `script` (validate both beforehand: objects that are out
    /// of range are treated as gone, and an action before any reach is ignored).
    pub fn new(script: Script, settings: HandSettings, start: Point3<f64>) -> Self {
        Self {
            actions: script.actions,
            settings,
            next: 0,
            activity: Activity::Start,
            stepped: false,
            position: start,
            last_reached: None,
            focus: None,
            held: None,
            skipping: None,
            rise_to: None,
            back_out: None,
            events: Vec::new(),
        }
    }

    /// Advances to simulation time `t` (seconds; `dt` is the step, used to end timed activities
    /// within half a step) and says where the hand is and what the scene should do.
    pub fn step(&mut self, t: f64, dt: f64, view: &impl HandView) -> HandCommand {
        self.stepped = true;
        let mut command = HandCommand {
            position: self.position,
            attach: None,
            release: false,
        };
        // Each `Next` either starts the following action or moves to a later stage of the
        // current one, so this ends after at most a few passes per action.
        while let Flow::Next = self.advance(t, dt, view, &mut command) {}
        command.position = self.position;
        command
    }

    /// Where the hand's centre is (as of the last step).
    pub fn position(&self) -> Point3<f64> {
        self.position
    }

    /// The object the hand is reaching for or holding (the human's current target): set when a
    /// reach starts and kept through waits, the grasp and the carry; None after a release or a
    /// skip, and while hovering or leaving empty-handed.
    pub fn target(&self) -> Option<usize> {
        self.focus.or(self.held)
    }

    /// What the hand is doing now.
    pub fn phase(&self) -> HandPhase {
        match &self.activity {
            Activity::Start if !self.stepped => HandPhase::Idle,
            Activity::Start | Activity::Dwell { .. } => HandPhase::Dwelling,
            Activity::Reach { object, .. } => HandPhase::Reaching { object: *object },
            Activity::Grasp { object } => HandPhase::Grasping { object: *object },
            Activity::WaitPartner { object, .. } => {
                HandPhase::WaitingForPartner { object: *object }
            }
            Activity::Carry { object, .. } => HandPhase::Carrying { object: *object },
            Activity::Rise { .. } => HandPhase::Rising,
            Activity::Hover { p_cm, .. } => HandPhase::Hovering { p_cm: *p_cm },
            Activity::Wait { .. } => HandPhase::Waiting,
            Activity::Leave { .. } => HandPhase::Leaving,
            Activity::Finished => HandPhase::Finished,
        }
    }

    /// Whether the whole script has been played.
    pub fn is_finished(&self) -> bool {
        matches!(self.activity, Activity::Finished)
    }

    /// Everything that happened so far, in order.
    pub fn events(&self) -> &[HandEvent] {
        &self.events
    }

    fn record(&mut self, t: f64, kind: HandEventKind) {
        self.events.push(HandEvent { t, kind });
    }

    /// A reach from afar comes in from the human's side, over the object and down onto it, as a
    /// person reaches across a table: a straight line from the container would cut through the
    /// partner's workspace and sweep whatever the robot is carrying.
    fn reach_path(&mut self, t: f64, to: Point3<f64>, duration: f64) -> Path {
        let from = self.back_out.unwrap_or(self.position);
        let mut via: Vec<Point3<f64>> = self.back_out.take().into_iter().collect();
        if let Some(approach) = self.approach().filter(|a| (from - to).norm() > a.norm()) {
            via.push(to + approach);
        }
        via.push(to);
        self.through(t, &via, duration)
    }

    /// The way a reach comes down onto an object, reversed (None: reaches go straight in).
    fn approach(&self) -> Option<Vector3<f64>> {
        let approach = Vector3::from(self.settings.reach_approach_m);
        (approach.norm() > 0.0).then_some(approach)
    }

    fn path_to(&self, t: f64, to: Point3<f64>, duration: f64) -> Path {
        self.through(t, &[to], duration)
    }

    /// A move of an empty hand to `to`, backing out first if it is down at an object.
    fn move_path(&mut self, t: f64, to: Point3<f64>, duration: f64) -> Path {
        let via: Vec<Point3<f64>> = self.back_out.take().into_iter().chain([to]).collect();
        self.through(t, &via, duration)
    }

    /// From where the hand is through `via`, within the speed limit.
    fn through(&self, t: f64, via: &[Point3<f64>], duration: f64) -> Path {
        Path::through(t, self.position, via, duration, self.settings.max_speed_m_s)
    }

    fn dwell(&mut self, t: f64) -> Flow {
        self.activity = Activity::Dwell {
            until: t + self.settings.dwell_s,
        };
        Flow::Next
    }

    fn skip(&mut self, t: f64, object: usize, reason: SkipReason) -> Flow {
        if reason == SkipReason::Gone {
            self.skipping = Some(object);
        }
        if self.held == Some(object) {
            self.held = None;
        }
        self.rise_to = None;
        self.focus = None;
        self.record(t, HandEventKind::Skipped { object, reason });
        self.activity = Activity::Start;
        Flow::Next
    }

    /// Lifts the held object straight up to a height clear of the container, moves it over the
    /// drop point and lowers it there, stopping at each via point; a frame carried with the
    /// partner is set down slowly, so that the partner's gripper can follow it down.
    fn begin_carry(&mut self, t: f64, object: usize, duration: f64, view: &impl HandView) {
        self.record(t, HandEventKind::CarryStarted { object });
        // The carry lifts the frame straight up itself.
        self.back_out = None;
        let drop = view.container_drop_point(object);
        // Up first, then across level: rising on the way would drag the frame (and the
        // partner's fingers under it) over the container's wall.
        let level = (self.position.z + self.settings.lift_height_m)
            .max(view.container_clear_height(object))
            .max(drop.z);
        let lifted = Point3::new(self.position.x, self.position.y, level);
        let over = Point3::new(drop.x, drop.y, level);
        // Out of the container the way it came, before anything else: a reach from low inside
        // it would sweep through its wall and the frames already packed.
        self.rise_to = (over.z > drop.z).then_some(over);
        // Alone, a person draws the frame toward themselves before crossing to the container,
        // rather than sweeping it through the other partner's workspace; carried jointly, the
        // frame goes straight, as both must keep hold of it.
        let retreat = Vector3::from(self.settings.carry_retreat_m);
        let max_speed = self.settings.max_speed_m_s;
        let path = if view.needs_partner(object) {
            Path::through(t, self.position, &[lifted, over], duration, max_speed).then(
                drop,
                self.settings.set_down_duration_s,
                max_speed,
            )
        } else if retreat.norm() == 0.0 {
            Path::through(t, self.position, &[lifted, over, drop], duration, max_speed)
        } else {
            let back = lifted + retreat;
            let via = [lifted, back, over + retreat, over, drop];
            Path::through(t, self.position, &via, duration, max_speed)
        };
        self.activity = Activity::Carry { object, path };
    }

    fn release(&mut self, t: f64, object: usize, command: &mut HandCommand) -> Flow {
        command.release = true;
        self.held = None;
        self.focus = None;
        self.record(t, HandEventKind::Released { object });
        match self.rise_to.take() {
            Some(up) => {
                let path = self.path_to(t, up, self.settings.rise_duration_s);
                self.activity = Activity::Rise { path };
                Flow::Next
            }
            None => self.dwell(t),
        }
    }

    /// Follows `path` to time `t`; on its last step puts the hand exactly at its end.
    fn follow(&mut self, path: &Path, t: f64, dt: f64) -> bool {
        let done = path.is_done(t, dt);
        self.position = if done { path.end() } else { path.position(t) };
        done
    }

    fn advance(
        &mut self,
        t: f64,
        dt: f64,
        view: &impl HandView,
        command: &mut HandCommand,
    ) -> Flow {
        let half_step = 0.5 * dt;
        match self.activity.clone() {
            Activity::Start => self.start_next(t, view, command),
            Activity::Finished => Flow::Stay,
            Activity::Dwell { until } | Activity::Wait { until } => {
                if t + half_step >= until {
                    self.activity = Activity::Start;
                    Flow::Next
                } else {
                    Flow::Stay
                }
            }
            Activity::Reach {
                object,
                path,
                target,
                offset,
                corrections,
            } => {
                let Some(now) = view.grasp_point(object) else {
                    return self.skip(t, object, SkipReason::Gone);
                };
                if !self.follow(&path, t, dt) {
                    return Flow::Stay;
                }
                if (now - target).norm() > self.settings.track_tolerance_m
                    && corrections < self.settings.max_corrections
                {
                    let path = self.path_to(t, now + offset, self.settings.correction_duration_s);
                    self.activity = Activity::Reach {
                        object,
                        path,
                        target: now,
                        offset,
                        corrections: corrections + 1,
                    };
                    return Flow::Stay;
                }
                self.back_out = self.approach().map(|a| self.position + a);
                self.dwell(t)
            }
            Activity::Grasp { object } => {
                if view.holding() == Some(object) {
                    self.held = Some(object);
                    self.record(t, HandEventKind::Grasped { object });
                } else {
                    self.record(t, HandEventKind::GraspMissed { object });
                }
                self.dwell(t)
            }
            Activity::WaitPartner {
                object,
                since,
                duration,
            } => {
                if view.holding() != Some(object) {
                    return self.skip(t, object, SkipReason::Dropped);
                }
                if view.partner_holds(object) {
                    self.begin_carry(t, object, duration, view);
                    Flow::Stay
                } else if t - since + half_step >= self.settings.partner_timeout_s {
                    self.record(t, HandEventKind::PartnerTimeout { object });
                    self.release(t, object, command)
                } else {
                    Flow::Stay
                }
            }
            Activity::Carry { object, path } => {
                if view.holding() != Some(object) {
                    return self.skip(t, object, SkipReason::Dropped);
                }
                if self.follow(&path, t, dt) {
                    self.activity = Activity::Start;
                    return Flow::Next;
                }
                Flow::Stay
            }
            Activity::Rise { path } => {
                if self.follow(&path, t, dt) {
                    return self.dwell(t);
                }
                Flow::Stay
            }
            Activity::Hover { p_cm, path } => {
                if self.follow(&path, t, dt) {
                    self.record(t, HandEventKind::Hovered { p_cm });
                    self.activity = Activity::Start;
                    return Flow::Next;
                }
                Flow::Stay
            }
            Activity::Leave { path } => {
                if self.follow(&path, t, dt) {
                    self.record(t, HandEventKind::Left);
                    self.activity = Activity::Start;
                    return Flow::Next;
                }
                Flow::Stay
            }
        }
    }
}
