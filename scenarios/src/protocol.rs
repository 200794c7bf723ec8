//! Evaluation protocols as data: phases of stimulus changes, settling, and scored checks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::scoring::Scoring;

/// Defaults applied where a phase or action does not say otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ProtocolDefaults {
    /// Stimulus amplitude (reference 6).
    pub amplitude: f64,
    /// Stimulus width (reference 3).
    pub sigma: f64,
    /// Euler steps a phase settles for (reference 500).
    pub settle_steps: usize,
    /// A move changes the position by this many samples at a time (reference 5).
    pub move_step: f64,
    /// Euler steps run after each change of a move (reference 125).
    pub steps_per_move: usize,
}

impl Default for ProtocolDefaults {
    fn default() -> Self {
        ProtocolDefaults {
            amplitude: 6.0,
            sigma: 3.0,
            settle_steps: 500,
            move_step: 5.0,
            steps_per_move: 125,
        }
    }
}

/// How a run is judged a success.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SuccessRule {
    /// Every objective reaches the threshold (the paper's rule).
    EveryObjective,
    /// The weighted total reaches the threshold (the authors' code).
    Total,
}

/// The success rule and its threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Success {
    /// Which scores must reach the threshold.
    pub rule: SuccessRule,
    /// The threshold (paper 0.90).
    pub threshold: f64,
}

impl Default for Success {
    fn default() -> Self {
        Success {
            rule: SuccessRule::EveryObjective,
            threshold: 0.9,
        }
    }
}

/// The named faster variant of "settle": stop a settle once max |du| per step stayed below
/// `tolerance` for `patience` steps. Off by default; results differ slightly from full settling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SettleEarly {
    /// Whether settles may stop early.
    pub enabled: bool,
    /// Largest |du| of a step that counts as converged.
    pub tolerance: f64,
    /// Consecutive converged steps needed.
    pub patience: usize,
}

impl Default for SettleEarly {
    fn default() -> Self {
        SettleEarly {
            enabled: false,
            tolerance: 1e-2,
            patience: 25,
        }
    }
}

/// A change of the stimuli. Exactly one of `add`, `move`, `remove` or `remove_all` is given.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Action {
    /// Name of a new stimulus (needs `field` and `at`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub add: Option<String>,
    /// Name of a stimulus to move (needs `to`).
    #[serde(rename = "move", skip_serializing_if = "Option::is_none")]
    pub move_: Option<String>,
    /// Name of a stimulus to remove (amplitude set to 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub remove: Option<String>,
    /// Remove every stimulus.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub remove_all: Option<bool>,
    /// Field id the new stimulus is on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<u32>,
    /// Position of the new stimulus.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// Target position of a move.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Amplitude of the new stimulus (default from `defaults`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Width of the new stimulus (default from `defaults`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
}

/// What a check looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// Exactly one bump at each position of `at`.
    Bumps,
    /// Just one bump, at any one position of `at`.
    OneOf,
    /// No supra-threshold activation.
    NoBump,
    /// A negative pre-shape with its lowest point at the single position of `at`.
    Trough,
    /// Activation back near the resting level.
    AtRest,
}

/// One scored objective, read at the end of its phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Objective name (for example "f1").
    pub name: String,
    /// What is looked for.
    pub kind: CheckKind,
    /// Field id read.
    pub field: u32,
    /// Target positions.
    #[serde(default)]
    pub at: Vec<f64>,
    /// Expected bump amplitude (scored with `scoring.amplitude`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Expected bump width (scored with `scoring.width`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Weight in the total (default 1; the total is the weighted mean).
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// A phase: stimulus changes, then settling, then checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Human-readable name.
    pub name: String,
    /// Stimulus changes, in order.
    #[serde(default)]
    pub actions: Vec<Action>,
    /// Settling steps after the actions (default from `defaults`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<usize>,
    /// Objectives read at the end of the phase.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// The phase begins a stage (a layout of `paper-layouts`): a staged evaluation
    /// ([`crate::evaluate_until`]) may stop before it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub begins_stage: bool,
}

/// A complete evaluation protocol: one continuous simulation through its phases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Protocol {
    /// Short name (for example "paper").
    pub name: String,
    /// What the protocol is.
    #[serde(default)]
    pub description: String,
    /// Defaults for stimuli, settling and moves.
    #[serde(default)]
    pub defaults: ProtocolDefaults,
    /// Scoring weights.
    #[serde(default)]
    pub scoring: Scoring,
    /// Success rule.
    #[serde(default)]
    pub success: Success,
    /// Optional early end of settles.
    #[serde(default)]
    pub settle_early: SettleEarly,
    /// Phases, in order.
    pub phases: Vec<Phase>,
}

/// The name of the paper's protocol, the default of every command that evaluates.
pub const PAPER_PROTOCOL: &str = "paper";

/// The packing task's shipped protocols (name, TOML text).
pub const PACKING_PROTOCOLS: [(&str, &str); 3] = [
    (PAPER_PROTOCOL, include_str!("../protocols/paper.toml")),
    (
        "paper-layouts",
        include_str!("../protocols/paper-layouts.toml"),
    ),
    (
        "reference-code",
        include_str!("../protocols/reference-code.toml"),
    ),
];

impl Protocol {
    /// Names of the protocols shipped with neatfield.
    pub fn builtin_names() -> Vec<&'static str> {
        PACKING_PROTOCOLS.iter().map(|(n, _)| *n).collect()
    }

    /// A shipped protocol by name.
    pub fn builtin(name: &str) -> Result<Protocol, ScenarioError> {
        Self::builtin_in(&PACKING_PROTOCOLS, name)
    }

    /// One of `shipped` (a task's protocols) by name.
    pub fn builtin_in(shipped: &[(&str, &str)], name: &str) -> Result<Protocol, ScenarioError> {
        let (_, text) = shipped.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            ScenarioError::UnknownProtocol {
                name: name.to_string(),
                known: shipped
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        })?;
        Protocol::from_toml(text, &format!("built-in protocol `{name}`"))
    }

    /// A protocol from a file path, or else one of `shipped` by name.
    pub fn resolve_in(
        shipped: &[(&str, &str)],
        name_or_path: &str,
    ) -> Result<Protocol, ScenarioError> {
        let path = Path::new(name_or_path);
        if path.exists() || name_or_path.ends_with(".toml") {
            Protocol::load(path)
        } else {
            Protocol::builtin_in(shipped, name_or_path)
        }
    }

    /// A protocol from a file path, or else a built-in name.
    pub fn resolve(name_or_path: &str) -> Result<Protocol, ScenarioError> {
        let path = Path::new(name_or_path);
        if path.exists() || name_or_path.ends_with(".toml") {
            Protocol::load(path)
        } else {
            Protocol::builtin(name_or_path)
        }
    }

    /// Loads and validates a protocol file.
    pub fn load(path: &Path) -> Result<Protocol, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Protocol::from_toml(&text, &path.display().to_string())
    }

    /// Parses and validates protocol text; `source` names it in errors.
    pub fn from_toml(text: &str, source: &str) -> Result<Protocol, ScenarioError> {
        let protocol: Protocol = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: source.to_string(),
            message: e.to_string(),
        })?;
        let problems = protocol.problems();
        if problems.is_empty() {
            Ok(protocol)
        } else {
            Err(ScenarioError::Invalid {
                origin: source.to_string(),
                problems,
            })
        }
    }

    /// Field ids the protocol puts stimuli on or reads.
    pub fn fields_used(&self) -> BTreeSet<u32> {
        let mut ids = BTreeSet::new();
        for phase in &self.phases {
            ids.extend(phase.actions.iter().filter_map(|a| a.field));
            ids.extend(phase.checks.iter().map(|c| c.field));
        }
        ids
    }

    /// Names of the objectives, in order.
    pub fn objective_names(&self) -> Vec<String> {
        self.phases
            .iter()
            .flat_map(|p| p.checks.iter().map(|c| c.name.clone()))
            .collect()
    }

    /// Every problem of the protocol, each naming its phase, action or check.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let d = &self.defaults;
        let finite_positive = |v: f64| v.is_finite() && v > 0.0;
        if !d.amplitude.is_finite() {
            out.push(format!(
                "defaults.amplitude = {} must be finite",
                d.amplitude
            ));
        }
        if !finite_positive(d.sigma) {
            out.push(format!(
                "defaults.sigma = {} must be a positive number",
                d.sigma
            ));
        }
        // A single count over the whole protocol's limit is named where it is written.
        for (name, steps) in [
            ("defaults.settle_steps", d.settle_steps),
            ("defaults.steps_per_move", d.steps_per_move),
        ] {
            if steps > MAX_PROTOCOL_STEPS {
                out.push(format!(
                    "{name} = {steps} is more than the limit of {MAX_PROTOCOL_STEPS} Euler steps"
                ));
            }
        }
        for (p, phase) in self.phases.iter().enumerate() {
            if let Some(steps) = phase.settle.filter(|&s| s > MAX_PROTOCOL_STEPS) {
                out.push(format!(
                    "phase {} ('{}'): settle = {steps} is more than the limit of {MAX_PROTOCOL_STEPS} Euler steps",
                    p + 1,
                    phase.name
                ));
            }
        }
        if !finite_positive(d.move_step) {
            out.push(format!(
                "defaults.move_step = {} must be a positive number",
                d.move_step
            ));
        } else if d.move_step < MIN_MOVE_STEP {
            out.push(format!(
                "defaults.move_step = {} is below the limit of {MIN_MOVE_STEP} samples",
                d.move_step
            ));
        }
        let s = &self.scoring;
        for (name, v) in [
            ("count", s.count),
            ("position", s.position),
            ("amplitude", s.amplitude),
            ("width", s.width),
            ("tolerance", s.tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                out.push(format!("scoring.{name} = {v} must be a finite number >= 0"));
            }
        }
        if !(self.success.threshold.is_finite() && (0.0..=1.0).contains(&self.success.threshold)) {
            out.push(format!(
                "success.threshold = {} must lie in [0, 1]",
                self.success.threshold
            ));
        }
        if !(self.settle_early.tolerance.is_finite() && self.settle_early.tolerance > 0.0) {
            out.push(format!(
                "settle_early.tolerance = {} must be a positive number",
                self.settle_early.tolerance
            ));
        }
        if self.settle_early.patience == 0 {
            out.push("settle_early.patience must be at least 1".to_string());
        }
        if self.phases.is_empty() {
            out.push("the protocol has no phases".to_string());
        }
        let mut live: BTreeSet<String> = BTreeSet::new();
        let mut names: BTreeSet<String> = BTreeSet::new();
        let mut checks = 0;
        for (p, phase) in self.phases.iter().enumerate() {
            let at = format!("phase {} ('{}')", p + 1, phase.name);
            for (a, action) in phase.actions.iter().enumerate() {
                let at = format!("{at} action {}", a + 1);
                let verbs = [
                    action.add.is_some(),
                    action.move_.is_some(),
                    action.remove.is_some(),
                    action.remove_all.is_some(),
                ];
                if verbs.iter().filter(|&&v| v).count() != 1 {
                    out.push(format!(
                        "{at}: give exactly one of `add`, `move`, `remove`, `remove_all`"
                    ));
                    continue;
                }
                for (key, v) in [
                    ("at", action.at),
                    ("to", action.to),
                    ("amplitude", action.amplitude),
                ] {
                    if let Some(v) = v.filter(|v| !v.is_finite()) {
                        out.push(format!("{at}: `{key}` = {v} must be finite"));
                    }
                }
                for (key, v) in [("at", action.at), ("to", action.to)] {
                    if let Some(v) = v.filter(|v| v.is_finite() && v.abs() > MAX_POSITION) {
                        out.push(format!(
                            "{at}: `{key}` = {v} is beyond the limit of {MAX_POSITION} samples from 0"
                        ));
                    }
                }
                if let Some(v) = action.sigma.filter(|&v| !finite_positive(v)) {
                    out.push(format!("{at}: `sigma` = {v} must be a positive number"));
                }
                let extra = |keys: &[(&str, bool)]| -> Vec<String> {
                    keys.iter()
                        .filter(|(_, present)| *present)
                        .map(|(k, _)| format!("{at}: `{k}` does not apply here"))
                        .collect()
                };
                if let Some(name) = &action.add {
                    if action.field.is_none() {
                        out.push(format!("{at}: adding '{name}' needs `field`"));
                    }
                    if action.at.is_none() {
                        out.push(format!("{at}: adding '{name}' needs `at`"));
                    }
                    out.extend(extra(&[("to", action.to.is_some())]));
                    if !live.insert(name.clone()) {
                        out.push(format!("{at}: stimulus '{name}' is already present"));
                    }
                } else if let Some(name) = &action.move_ {
                    if action.to.is_none() {
                        out.push(format!("{at}: moving '{name}' needs `to`"));
                    }
                    out.extend(extra(&[
                        ("field", action.field.is_some()),
                        ("at", action.at.is_some()),
                        ("amplitude", action.amplitude.is_some()),
                        ("sigma", action.sigma.is_some()),
                    ]));
                    if !live.contains(name) {
                        out.push(format!("{at}: there is no stimulus '{name}' to move"));
                    }
                } else if let Some(name) = &action.remove {
                    out.extend(extra(&[
                        ("field", action.field.is_some()),
                        ("at", action.at.is_some()),
                        ("to", action.to.is_some()),
                        ("amplitude", action.amplitude.is_some()),
                        ("sigma", action.sigma.is_some()),
                    ]));
                    if !live.remove(name) {
                        out.push(format!("{at}: there is no stimulus '{name}' to remove"));
                    }
                } else {
                    live.clear();
                }
            }
            for (c, check) in phase.checks.iter().enumerate() {
                checks += 1;
                let at = format!("{at} check {} ('{}')", c + 1, check.name);
                if !names.insert(check.name.clone()) {
                    out.push(format!(
                        "{at}: objective name '{}' is used twice",
                        check.name
                    ));
                }
                let wanted = match check.kind {
                    CheckKind::Bumps | CheckKind::OneOf => {
                        (1..=usize::MAX, "at least one position in `at`")
                    }
                    CheckKind::Trough => (1..=1, "exactly one position in `at`"),
                    CheckKind::NoBump | CheckKind::AtRest => (0..=0, "no `at` positions"),
                };
                if !wanted.0.contains(&check.at.len()) {
                    out.push(format!("{at}: a {:?} check needs {}", check.kind, wanted.1));
                }
                if let Some(v) = check.at.iter().find(|v| !v.is_finite()) {
                    out.push(format!("{at}: position {v} must be finite"));
                }
                for (key, v) in [("amplitude", check.amplitude), ("width", check.width)] {
                    if let Some(v) = v.filter(|v| !v.is_finite()) {
                        out.push(format!("{at}: `{key}` = {v} must be finite"));
                    }
                }
                if !(check.weight.is_finite() && check.weight >= 0.0) {
                    out.push(format!(
                        "{at}: `weight` = {} must be a finite number >= 0",
                        check.weight
                    ));
                }
            }
        }
        if checks == 0 && !self.phases.is_empty() {
            out.push("the protocol has no checks, so nothing is scored".to_string());
        }
        let steps = self.euler_steps();
        if steps > MAX_PROTOCOL_STEPS as f64 {
            out.push(format!(
                "the protocol runs {steps} Euler steps, more than the limit of {MAX_PROTOCOL_STEPS}"
            ));
        }
        out
    }

    /// Euler steps an evaluation with this protocol runs at most (every settle to its end), in
    /// f64 so that no sum overflows; a change of a move that runs no steps counts as one, as it
    /// costs a stimulus refresh.
    pub fn euler_steps(&self) -> f64 {
        let d = &self.defaults;
        let mut steps = Steps::default();
        let mut live: BTreeMap<&str, f64> = BTreeMap::new();
        for phase in &self.phases {
            steps.settle(phase.settle.unwrap_or(d.settle_steps));
            for action in &phase.actions {
                if let (Some(name), Some(at)) = (&action.add, action.at) {
                    live.insert(name, at);
                } else if let (Some(name), Some(to)) = (&action.move_, action.to) {
                    if let Some(position) = live.get_mut(name.as_str()) {
                        steps.moved(*position, to, d.move_step, d.steps_per_move);
                        *position = to;
                    }
                } else if let Some(name) = &action.remove {
                    live.remove(name.as_str());
                } else if action.remove_all == Some(true) {
                    live.clear();
                }
            }
        }
        steps.total()
    }
}

/// The most Euler steps a protocol may run: the paper's protocol runs 3,500 and
/// `paper-layouts` 14,625, so a million is room for far longer experiments, while an
/// evaluation stays within seconds per genome (a few microseconds a step for a small genome).
pub const MAX_PROTOCOL_STEPS: usize = 1_000_000;

/// The farthest a stimulus may be placed or moved from position 0, in samples: beyond any field
/// (at most 100,000 samples), and near enough that a move's steps stay exact in an f64.
pub const MAX_POSITION: f64 = 1e6;

/// The smallest `move_step`, in samples: a move of shorter steps would not advance a position
/// of up to [`MAX_POSITION`] reliably, or would take more steps than any protocol may.
pub const MIN_MOVE_STEP: f64 = 1e-6;

/// Euler steps counted in f64, so that no sum overflows.
#[derive(Debug, Default)]
struct Steps(f64);

impl Steps {
    fn settle(&mut self, steps: usize) {
        self.0 += steps as f64;
    }

    /// A move from `from` to `to`: one change per `move_step` (the last one shorter), each
    /// followed by `steps_per_move` steps (a change counts as one step at least). NaN (an
    /// unusable position or step, reported on its own) counts as no limit at all.
    fn moved(&mut self, from: f64, to: f64, move_step: f64, steps_per_move: usize) {
        let changes = ((to - from).abs() / move_step).ceil();
        let steps = changes * (steps_per_move as f64).max(1.0);
        self.0 += if steps.is_nan() { f64::INFINITY } else { steps };
    }

    fn total(&self) -> f64 {
        self.0
    }
}
