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
    run_protocol(spec, protocol, settings, seed, floor, &mut |_| {})
}

/// One phase of [`evaluate_phases`] once it has run: the fields as they are at its end.
#[derive(Debug, Clone, Copy)]
pub struct PhaseEnd<'a> {
    /// The phase (its position among the protocol's phases is `index`).
    pub phase: &'a Phase,
    /// Index of the phase in the protocol, from 0.
    pub index: usize,
    /// The architecture at the phase's end: activations, bumps and the stimuli on each field.
    pub arch: &'a Architecture,
    /// The phase's objectives, scored at its end.
    pub objectives: &'a [Objective],
}

/// [`evaluate`], calling `at_end` with the fields at the end of every phase: the same
/// simulation and the same evaluation, seen phase by phase (the paper's Figure 7 is the
/// paper protocol's four phases).
pub fn evaluate_phases(
    spec: &ArchitectureSpec,
    protocol: &Protocol,
    settings: &DnfSettings,
    seed: u64,
    mut at_end: impl FnMut(PhaseEnd<'_>),
) -> Result<Evaluation, ScenarioError> {
    run_protocol(spec, protocol, settings, seed, None, &mut at_end)
}

/// [`evaluate_until`], calling `at_end` after every phase that ran.
fn run_protocol(
    spec: &ArchitectureSpec,
    protocol: &Protocol,
    settings: &DnfSettings,
    seed: u64,
    floor: Option<f64>,
    at_end: &mut dyn FnMut(PhaseEnd<'_>),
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
    for (index, phase) in protocol.phases.iter().enumerate() {
        if phase.begins_stage {
            stopped |= floor.is_some_and(|f| objectives[stage_start..].iter().any(|o| o.score < f));
            stage_start = objectives.len();
        }
        if !stopped {
            run.phase(phase)?;
        }
        let phase_start = objectives.len();
        for check in &phase.checks {
            objectives.push(Objective {
                name: check.name.clone(),
                score: if stopped { 0.0 } else { run.score(check)? },
            });
            weights.push(check.weight);
        }
        if !stopped {
            at_end(PhaseEnd {
                phase,
                index,
                arch: &run.arch,
                objectives: &objectives[phase_start..],
            });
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

#[cfg(test)]
mod tests {
    use super::*;
    use controller::{FieldSpec, KernelSpec};

    /// Four unconnected fields with the interface's ids: the inputs hold their stimuli's bumps
    /// and the output stays quiet, so what each phase ends with is known.
    fn four_fields() -> ArchitectureSpec {
        let field = |id| FieldSpec {
            id,
            tau: 20.0,
            h: -5.0,
            beta: 5.0,
            kernel: KernelSpec::Gaussian {
                a: 4.0,
                sigma: 2.0,
                a_glob: -0.2,
            },
        };
        ArchitectureSpec {
            fields: (1..=4).map(field).collect(),
            couplings: vec![],
        }
    }

    #[test]
    fn the_paper_protocol_ends_four_phases_and_evaluates_as_evaluate_does() {
        let spec = four_fields();
        let protocol = Protocol::builtin(crate::protocol::PAPER_PROTOCOL).expect("paper");
        let settings = DnfSettings::default();
        let mut ends = Vec::new();
        let evaluation = evaluate_phases(&spec, &protocol, &settings, 7, |end| {
            let hand = end.arch.field_index(3).expect("hand field");
            let small = end.arch.field_index(1).expect("small objects field");
            let positions =
                |i| -> Vec<f64> { end.arch.stimuli(i).iter().map(|s| s.position).collect() };
            ends.push((
                end.index,
                end.phase.name.clone(),
                positions(small),
                positions(hand),
                end.objectives
                    .iter()
                    .map(|o| o.name.clone())
                    .collect::<Vec<_>>(),
            ));
        })
        .expect("evaluation");
        let names: Vec<&str> = ends.iter().map(|e| e.1.as_str()).collect();
        assert_eq!(
            names,
            protocol
                .phases
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
        );
        assert_eq!(ends.len(), 4);
        assert!(names[0].starts_with("cooperative"), "{names:?}");
        assert!(names[3].starts_with("inhibition"), "{names:?}");
        // The hand reaches 30, then 10, then 50; the small object at 10 goes last.
        let hands: Vec<&[f64]> = ends.iter().map(|e| e.3.as_slice()).collect();
        assert_eq!(hands, [&[30.0][..], &[10.0], &[50.0], &[50.0]]);
        assert_eq!(ends[2].2, vec![10.0, 50.0]);
        assert_eq!(ends[3].2, vec![50.0]);
        assert_eq!(ends[0].4, vec!["f1", "f2", "f3", "f4"]);
        assert_eq!(ends[3].4, vec!["f7"]);
        assert_eq!(ends.iter().map(|e| e.0).collect::<Vec<_>>(), [0, 1, 2, 3]);
        // Watching the phases changes nothing of the evaluation.
        assert_eq!(
            evaluation,
            evaluate(&spec, &protocol, &settings, 7).expect("evaluation")
        );
    }
}
