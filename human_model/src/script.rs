//! A script of the human's actions: plain data, checked before a [`crate::Hand`] plays it.

use serde::{Deserialize, Serialize};

use crate::error::ScriptError;

/// One thing the human does; `duration_s` left out means the default from [`crate::HandSettings`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "action", rename_all = "snake_case", deny_unknown_fields)]
pub enum Action {
    /// Move the (empty) hand to object `object`'s grasp point, tracking it if it moves.
    Reach {
        /// The object's index in the layout.
        object: usize,
        /// Movement time in seconds (default `reach_duration_s`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
        /// Offset of the endpoint from the grasp point, metres, world frame (random-script jitter).
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_m: [f64; 3],
    },
    /// Ask the sim to attach the object last reached (a struct variant, so that stray fields are rejected).
    Grasp {},
    /// Lift the held object, carry it over the container and lower it to the drop point,
    /// first waiting for the partner when the object needs two carriers.
    CarryToContainer {
        /// Time of the whole carry, lift to drop, in seconds (default `carry_duration_s`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
    },
    /// Ask the sim to let go of the held object.
    Release {},
    /// Move to the hover point above task position `p_cm` without grasping.
    Hover {
        /// Task position in cm along the task axis.
        p_cm: f64,
        /// Movement time in seconds (default `reach_duration_s`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
        /// Offset of the endpoint from the hover point, metres, world frame.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_m: [f64; 3],
    },
    /// Stay where the hand is.
    Wait {
        /// How long, in seconds.
        seconds: f64,
    },
    /// Move to the rest point outside the workspace.
    Leave {
        /// Movement time in seconds (default `reach_duration_s`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
        /// Offset of the endpoint from the rest point, metres, world frame.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_m: [f64; 3],
    },
}

fn is_zero(offset: &[f64; 3]) -> bool {
    offset.iter().all(|&x| x == 0.0)
}

impl Action {
    /// The action's name as written in a script, e.g. `carry_to_container`.
    pub fn name(&self) -> &'static str {
        match self {
            Action::Reach { .. } => "reach",
            Action::Grasp {} => "grasp",
            Action::CarryToContainer { .. } => "carry_to_container",
            Action::Release {} => "release",
            Action::Hover { .. } => "hover",
            Action::Wait { .. } => "wait",
            Action::Leave { .. } => "leave",
        }
    }
}

/// A list of actions played in order; the file format is `{"actions": [...]}` (TOML: `[[actions]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Script {
    /// The actions, played in order.
    pub actions: Vec<Action>,
    /// Where the script came from (a file name, "random script (seed 3)", ...), for error messages.
    #[serde(skip, default = "default_origin")]
    pub origin: String,
}

fn default_origin() -> String {
    "script".to_string()
}

impl Script {
    /// A script of these actions.
    pub fn new(actions: Vec<Action>) -> Self {
        Self {
            actions,
            origin: default_origin(),
        }
    }

    /// The empty script: the hand stays where it starts (at rest).
    pub fn none() -> Self {
        Self::new(Vec::new())
    }

    /// The human packs `objects` in order (reach, grasp, carry to the container and release
    /// each one), then leaves the workspace.
    pub fn packing(objects: &[usize]) -> Self {
        let mut actions = Vec::with_capacity(4 * objects.len() + 1);
        for &object in objects {
            actions.extend([
                Action::Reach {
                    object,
                    duration_s: None,
                    offset_m: [0.0; 3],
                },
                Action::Grasp {},
                Action::CarryToContainer { duration_s: None },
                Action::Release {},
            ]);
        }
        actions.push(Action::Leave {
            duration_s: None,
            offset_m: [0.0; 3],
        });
        Self::new(actions)
    }

    /// Checks every action against a layout of `object_count` objects, naming the first bad one.
    pub fn validate(&self, object_count: usize) -> Result<(), ScriptError> {
        self.check(Some(object_count))
    }

    /// Checks the numbers and the order of actions, and object indices when a count is given.
    pub(crate) fn check(&self, object_count: Option<usize>) -> Result<(), ScriptError> {
        let mut reached = false;
        for (index, action) in self.actions.iter().enumerate() {
            let name = action.name();
            let value_error = |field, value, why| ScriptError::Value {
                origin: self.origin.clone(),
                index,
                action: name,
                field,
                value,
                why,
            };
            let duration = |d: Option<f64>| match d {
                Some(d) if !(d.is_finite() && d > 0.0) => Err(value_error(
                    "duration_s",
                    d,
                    "must be a positive finite number of seconds",
                )),
                _ => Ok(()),
            };
            let offset = |o: &[f64; 3]| match o.iter().find(|x| !x.is_finite()) {
                Some(&x) => Err(value_error("offset_m", x, "must be finite")),
                None => Ok(()),
            };
            match action {
                Action::Reach {
                    object,
                    duration_s,
                    offset_m,
                } => {
                    duration(*duration_s)?;
                    offset(offset_m)?;
                    if let Some(count) = object_count.filter(|&count| *object >= count) {
                        return Err(ScriptError::ObjectOutOfRange {
                            origin: self.origin.clone(),
                            index,
                            action: name,
                            object: *object,
                            count,
                        });
                    }
                    reached = true;
                }
                Action::Grasp {} | Action::Release {} | Action::CarryToContainer { .. } => {
                    if let Action::CarryToContainer { duration_s } = action {
                        duration(*duration_s)?;
                    }
                    if !reached {
                        return Err(ScriptError::NoObject {
                            origin: self.origin.clone(),
                            index,
                            action: name,
                        });
                    }
                }
                Action::Hover {
                    p_cm,
                    duration_s,
                    offset_m,
                } => {
                    if !p_cm.is_finite() {
                        return Err(value_error("p_cm", *p_cm, "must be finite"));
                    }
                    duration(*duration_s)?;
                    offset(offset_m)?;
                }
                Action::Wait { seconds } => {
                    if !(seconds.is_finite() && *seconds > 0.0) {
                        return Err(value_error(
                            "seconds",
                            *seconds,
                            "must be a positive finite number of seconds",
                        ));
                    }
                }
                Action::Leave {
                    duration_s,
                    offset_m,
                } => {
                    duration(*duration_s)?;
                    offset(offset_m)?;
                }
            }
        }
        Ok(())
    }
}
