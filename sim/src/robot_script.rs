//! A fixed sequence of robot skills for controller-less episodes: `"pick:50,place"`,
//! `"pick:30,hold:30"`, `"home"`, `"withdraw"`, `"wait:1.5"`, `"place:1"` (into the scene's
//! second container); positions name frames by their layout position (cm), within a tolerance.

use robot::Skill;

use crate::error::SceneError;
use crate::scene::Scene;

/// One step of a robot script.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotAction {
    /// Pick the frame laid out at this position, cm.
    Pick(f64),
    /// Place what the gripper holds in this container (0: the first).
    Place(usize),
    /// Carry the frame at this position with the human.
    Hold(f64),
    /// Go home.
    Home,
    /// Abandon the action and go home.
    Withdraw,
    /// Do nothing new for this many seconds.
    Wait(f64),
}

/// A robot script and how far it has got.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotScript {
    actions: Vec<RobotAction>,
    texts: Vec<String>,
    next: usize,
    waiting_until: Option<f64>,
    failure: Option<String>,
    started: bool,
    completed: bool,
}

impl RobotScript {
    /// Reads a comma-separated script; an empty text or `none` is no script.
    pub fn parse(text: &str) -> Result<Self, SceneError> {
        let mut actions = Vec::new();
        let mut texts = Vec::new();
        let text = text.trim();
        if text.is_empty() || text == "none" {
            return Ok(Self::default());
        }
        for (index, item) in text.split(',').map(str::trim).enumerate() {
            let bad = |message: &str| SceneError::RobotScript {
                index,
                item: item.to_string(),
                message: message.to_string(),
            };
            let (name, value) = match item.split_once(':') {
                Some((n, v)) => (n.trim(), Some(v.trim())),
                None => (item, None),
            };
            let number = |v: Option<&str>| -> Result<f64, SceneError> {
                let v = v.ok_or_else(|| bad("needs a value after `:`"))?;
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite() && *x >= 0.0)
                    .ok_or_else(|| bad("the value must be a non-negative number"))
            };
            let action = match (name, value) {
                ("pick", v) => RobotAction::Pick(number(v)?),
                ("hold" | "hold_with", v) => RobotAction::Hold(number(v)?),
                ("wait", v) => RobotAction::Wait(number(v)?),
                ("place", None) => RobotAction::Place(0),
                ("place", Some(v)) => RobotAction::Place(
                    v.parse()
                        .map_err(|_| bad("the container must be a whole number (0: the first)"))?,
                ),
                ("home", None) => RobotAction::Home,
                ("withdraw", None) => RobotAction::Withdraw,
                ("home" | "withdraw", Some(_)) => return Err(bad("takes no value")),
                _ => return Err(bad(
                    "unknown action (use pick:P, place, place:C, hold:P, home, withdraw, wait:S)",
                )),
            };
            actions.push(action);
            texts.push(item.to_string());
        }
        Ok(Self {
            actions,
            texts,
            ..Self::default()
        })
    }

    /// Checks that every position names a frame of the scene's layout (within `tolerance_cm`).
    pub fn check(&self, scene: &Scene, tolerance_cm: f64) -> Result<(), SceneError> {
        for (index, action) in self.actions.iter().enumerate() {
            if let RobotAction::Pick(p) | RobotAction::Hold(p) = action {
                if scene.frame_at(*p, tolerance_cm).is_none() {
                    return Err(SceneError::RobotScript {
                        index,
                        item: self.texts[index].clone(),
                        message: format!("no frame within {tolerance_cm} cm of p = {p} cm"),
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether every action has run to its end (or one failed), as seen by [`Self::advance`].
    pub fn is_finished(&self) -> bool {
        self.failure.is_some() || self.completed
    }

    /// The first failed action's reason.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// Starts the next action when the current one is done; call before each scene step.
    pub fn advance(&mut self, scene: &mut Scene, tolerance_cm: f64) {
        if self.failure.is_some() {
            return;
        }
        if let Some(until) = self.waiting_until {
            if scene.time() < until {
                return;
            }
            self.waiting_until = None;
        } else if self.started {
            match scene.robot().status() {
                robot::SkillStatus::Running(_) => return,
                robot::SkillStatus::Failed(reason) => {
                    self.failure = Some(format!(
                        "robot script action {}: {reason}",
                        self.next.saturating_sub(1)
                    ));
                    return;
                }
                _ => {}
            }
        }
        let Some(action) = self.actions.get(self.next).cloned() else {
            self.completed = true;
            return;
        };
        self.next += 1;
        self.started = true;
        let frame = |p: f64| scene.frame_at(p, tolerance_cm).unwrap_or(usize::MAX);
        let skill = match action {
            RobotAction::Pick(p) => Skill::Pick(frame(p)),
            RobotAction::Hold(p) => Skill::HoldWith(frame(p)),
            RobotAction::Place(container) => Skill::Place { container },
            RobotAction::Home => Skill::Home,
            RobotAction::Withdraw => Skill::Withdraw,
            RobotAction::Wait(seconds) => {
                self.waiting_until = Some(scene.time() + seconds);
                return;
            }
        };
        scene.command(skill);
    }
}
