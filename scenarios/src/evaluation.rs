//! Running a protocol on an architecture: the seven-objective evaluation.

use std::collections::BTreeMap;

use controller::{Architecture, ArchitectureSpec, DnfSettings, Stimulus};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::protocol::{Action, Check, CheckKind, Phase, Protocol, SuccessRule};
use crate::scoring::{self, ShapeTargets};

/// One scored objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Objective {
    /// Objective name from the protocol.
    pub name: String,
    /// Score in [0, 1].
    pub score: f64,
}

/// The result of evaluating an architecture under a protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Protocol name.
    pub protocol: String,
    /// Objectives in protocol order.
    pub objectives: Vec<Objective>,
    /// Weighted mean of the objectives.
    pub total: f64,
    /// Whether the protocol's success rule holds.
    pub success: bool,
    /// Euler steps simulated.
    pub steps: u64,
}

impl Evaluation {
    /// The objective scores alone, in order.
    pub fn scores(&self) -> Vec<f64> {
        self.objectives.iter().map(|o| o.score).collect()
    }
}

/// A stimulus the protocol has placed, by name.
#[derive(Debug, Clone, Copy)]
struct Placed {
    field: usize,
    stimulus: Stimulus,
}

/// Runs `protocol` on `spec` from rest, with noise seeded by `seed`: a pure function of its inputs.
pub fn evaluate(
    spec: &ArchitectureSpec,
    protocol: &Protocol,
    settings: &DnfSettings,
    seed: u64,
) -> Result<Evaluation, ScenarioError> {
    evaluate_until(spec, protocol, settings, seed, None)
}

/// [`evaluate`], stopped at the end of the first stage (phases up to one that
/// [`Phase::begins_stage`]) with an objective below `floor` (None: never). The simulation is one
/// continuous run, so the objectives read before the stop are those of the whole evaluation,
/// and the ones never read score 0. A genome that reaches the last stage is scored exactly as
/// by [`evaluate`]; one that stops earlier scores more the further it got, and within its
/// stage by every objective of it (a stage is a layout: the paper's seven objectives).
pub fn evaluate_until(
    spec: &ArchitectureSpec,
    protocol: &Protocol,
    settings: &DnfSettings,
    seed: u64,
    floor: Option<f64>,
) -> Result<Evaluation, ScenarioError> {
    let arch = Architecture::new(spec, *settings, seed)?;
    for id in protocol.fields_used() {
        arch.field_index(id)
            .map_err(|_| ScenarioError::MissingField {
                protocol: protocol.name.clone(),
                field: id,
            })?;
    }
    let mut run = Run {
        arch,
        protocol,
        placed: BTreeMap::new(),
    };
    let mut objectives: Vec<Objective> = Vec::new();
    let mut weights = Vec::new();
    let mut stopped = false;
    let mut stage_start = 0;
    for phase in &protocol.phases {
        if phase.begins_stage {
            stopped |= floor.is_some_and(|f| objectives[stage_start..].iter().any(|o| o.score < f));
            stage_start = objectives.len();
        }
        if !stopped {
            run.phase(phase)?;
        }
        for check in &phase.checks {
            objectives.push(Objective {
                name: check.name.clone(),
                score: if stopped { 0.0 } else { run.score(check)? },
            });
            weights.push(check.weight);
        }
    }
    let weight_sum: f64 = weights.iter().sum();
    let total = if weight_sum > 0.0 {
        objectives
            .iter()
            .zip(&weights)
            .map(|(o, w)| o.score * w)
            .sum::<f64>()
            / weight_sum
    } else {
        0.0
    };
    let threshold = protocol.success.threshold;
    let success = match protocol.success.rule {
        SuccessRule::EveryObjective => objectives.iter().all(|o| o.score >= threshold),
        SuccessRule::Total => total >= threshold,
    };
    Ok(Evaluation {
        protocol: protocol.name.clone(),
        objectives,
        total,
        success,
        steps: run.arch.steps_taken(),
    })
}

struct Run<'a> {
    arch: Architecture,
    protocol: &'a Protocol,
    placed: BTreeMap<String, Placed>,
}

impl Run<'_> {
    fn phase(&mut self, phase: &Phase) -> Result<(), ScenarioError> {
        for action in &phase.actions {
            self.act(action)?;
        }
        self.settle(phase.settle.unwrap_or(self.protocol.defaults.settle_steps));
        Ok(())
    }

    fn settle(&mut self, steps: usize) {
        let early = self.protocol.settle_early;
        if early.enabled {
            self.arch
                .run_until_converged(steps, early.tolerance, early.patience);
        } else {
            self.arch.run(steps);
        }
    }

    fn act(&mut self, action: &Action) -> Result<(), ScenarioError> {
        let d = self.protocol.defaults;
        if let (Some(name), Some(id), Some(at)) = (&action.add, action.field, action.at) {
            let field = self.arch.field_index(id)?;
            let stimulus = Stimulus {
                position: at,
                amplitude: action.amplitude.unwrap_or(d.amplitude),
                sigma: action.sigma.unwrap_or(d.sigma),
            };
            self.placed.insert(name.clone(), Placed { field, stimulus });
            self.refresh(field)?;
        } else if let (Some(name), Some(to)) = (&action.move_, action.to) {
            // A continuous reach: move_step samples at a time, steps_per_move steps after each
            // change, the last change clamped to the target, in either direction.
            let Some(placed) = self.placed.get(name).copied() else {
                return Ok(());
            };
            let mut position = placed.stimulus.position;
            while (to - position).abs() > 1e-9 {
                let step = d.move_step.min((to - position).abs());
                position += step * (to - position).signum();
                if let Some(p) = self.placed.get_mut(name) {
                    p.stimulus.position = position;
                }
                self.refresh(placed.field)?;
                self.arch.run(d.steps_per_move);
            }
        } else if let Some(name) = &action.remove {
            if let Some(placed) = self.placed.remove(name) {
                self.refresh(placed.field)?;
            }
        } else if action.remove_all == Some(true) {
            let fields: Vec<usize> = self.placed.values().map(|p| p.field).collect();
            self.placed.clear();
            for field in fields {
                self.refresh(field)?;
            }
        }
        Ok(())
    }

    fn refresh(&mut self, field: usize) -> Result<(), ScenarioError> {
        let stimuli: Vec<Stimulus> = self
            .placed
            .values()
            .filter(|p| p.field == field)
            .map(|p| p.stimulus)
            .collect();
        self.arch.set_stimuli(field, &stimuli)?;
        Ok(())
    }

    fn score(&self, check: &Check) -> Result<f64, ScenarioError> {
        let index = self.arch.field_index(check.field)?;
        let settings = self.arch.settings();
        let period = settings.period();
        let scoring = &self.protocol.scoring;
        let targets = ShapeTargets {
            amplitude: check.amplitude,
            width: check.width,
        };
        let u = || -> Vec<f64> {
            self.arch
                .activation(index)
                .iter()
                .map(|&v| v as f64)
                .collect()
        };
        let score = match check.kind {
            CheckKind::Bumps => {
                scoring.bumps_at(&self.arch.bumps(index), &check.at, targets, period)
            }
            CheckKind::OneOf => scoring.one_of(&self.arch.bumps(index), &check.at, targets, period),
            CheckKind::NoBump => scoring::no_bump(self.arch.max_activation(index)),
            CheckKind::Trough => scoring::trough_at(
                &u(),
                check.at[0],
                |i| settings.coordinate(i),
                scoring.tolerance,
                period,
            ),
            CheckKind::AtRest => scoring::at_rest(&u(), self.arch.resting_level(index)),
        };
        Ok(score)
    }
}
