//! A recording's episode run again from its attachments and compared with what was recorded:
//! every control cycle's decision and the outcome (judgement, fitness, report) must be
//! identical, since episodes are deterministic. A recording cut by a crash holds a prefix of
//! the episode and no outcome: its decisions must be the re-run's first ones.

use sim::closed_loop::{Episode, EpisodeObserver};

use crate::describe;
use crate::episode::{run_observed, run_plain};
use crate::error::ReadError;
use crate::inputs::outcome_json;
use crate::messages::Decision;
use crate::reader::Recording;
use crate::time::{nanos, timestamp};

/// What the re-run found.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Control cycles recorded.
    pub recorded_decisions: usize,
    /// Control cycles of the re-run.
    pub rerun_decisions: usize,
    /// The first cycle whose decision differs (log time, ns), if any.
    pub first_difference: Option<u64>,
    /// Whether the outcome is the recorded one.
    pub outcome_identical: bool,
    /// The first differing part of the outcome (a JSON pointer), if any.
    pub outcome_difference: Option<String>,
    /// Whether the recording is cut (a prefix of the episode, without its outcome): only its
    /// decisions are compared, with the re-run's first ones.
    pub prefix: bool,
}

impl CheckReport {
    /// Whether the re-run is identical to the recording.
    pub fn identical(&self) -> bool {
        let counts = if self.prefix {
            self.recorded_decisions <= self.rerun_decisions
        } else {
            self.recorded_decisions == self.rerun_decisions
        };
        self.first_difference.is_none() && counts && self.outcome_identical
    }

    /// The verdict as the documented JSON of `neatfield replay --check --json`; `file` is the
    /// recording.
    pub fn verdict_json(&self, file: &std::path::Path) -> serde_json::Value {
        serde_json::json!({
            "file": file.display().to_string(),
            "identical": self.identical(),
            "prefix": self.prefix,
            "recorded_decisions": self.recorded_decisions,
            "rerun_decisions": self.rerun_decisions,
            "first_difference_s": self.first_difference.map(crate::time::seconds),
            "outcome_identical": (!self.prefix).then_some(self.outcome_identical),
            "outcome_difference": self.outcome_difference,
        })
    }

    /// The verdict as the one line `neatfield replay --check` prints.
    pub fn verdict_text(&self, file: &std::path::Path) -> String {
        if self.identical() && self.prefix {
            format!(
                "identical up to the cut: the {} recorded decisions are the first {} of the re-run's {} (the cut file has no outcome to compare)",
                self.recorded_decisions, self.recorded_decisions, self.rerun_decisions
            )
        } else if self.identical() {
            format!(
                "identical: {} decisions and the outcome match the recording",
                self.recorded_decisions
            )
        } else {
            format!("DIFFERENT: {}", self.verdict_json(file))
        }
    }
}

/// Collects each control cycle's decision, as the recorder logs it.
#[derive(Default)]
struct Decisions(Vec<(u64, Decision)>);

impl EpisodeObserver for Decisions {
    fn control_cycle(&mut self, episode: &Episode) {
        let ns = nanos(episode.scene().time());
        self.0
            .push((ns, describe::decision(episode, timestamp(ns))));
    }
}

/// The first place two JSON values differ, as a JSON pointer.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, at: String) -> Option<String> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                match y.get(k) {
                    Some(w) => {
                        if let Some(d) = first_difference(v, w, format!("{at}/{k}")) {
                            return Some(d);
                        }
                    }
                    None => return Some(format!("{at}/{k}")),
                }
            }
            y.keys()
                .find(|k| !x.contains_key(*k))
                .map(|k| format!("{at}/{k}"))
        }
        (Value::Array(x), Value::Array(y)) => {
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                if let Some(d) = first_difference(v, w, format!("{at}/{i}")) {
                    return Some(d);
                }
            }
            (x.len() != y.len()).then(|| format!("{at} (length {} vs {})", x.len(), y.len()))
        }
        _ => (a != b).then_some(if at.is_empty() { "/".to_string() } else { at }),
    }
}

/// Runs the recording's episode again: once observed (the decisions) and once plainly as
/// `run_scenario` does (the outcome), and compares both with the recording.
pub fn check_recording(recording: &Recording) -> Result<CheckReport, ReadError> {
    let inputs = recording.inputs()?;
    let prefix = recording.recovery().is_some();
    let recorded_outcome = if prefix {
        None
    } else {
        Some(recording.outcome()?)
    };
    let rerun_error = |e: sim::SceneError| ReadError::Content {
        path: recording.path.clone(),
        message: format!("the episode could not be run again: {e}"),
    };
    let mut decisions = Decisions::default();
    run_observed(&inputs, &mut decisions).map_err(rerun_error)?;
    let first = recording
        .decisions
        .iter()
        .zip(&decisions.0)
        .find(|(a, b)| a != b)
        .map(|(a, _)| a.0)
        .or_else(|| {
            let longer = if prefix {
                recording.decisions.len() > decisions.0.len()
            } else {
                recording.decisions.len() != decisions.0.len()
            };
            longer.then(|| {
                let shorter = recording.decisions.len().min(decisions.0.len());
                recording
                    .decisions
                    .get(shorter)
                    .or(decisions.0.get(shorter))
                    .map_or(0, |d| d.0)
            })
        });
    let outcome_difference = match &recorded_outcome {
        Some(recorded) => {
            let plain = run_plain(&inputs).map_err(rerun_error)?;
            first_difference(recorded, &outcome_json(&plain), String::new())
        }
        None => None,
    };
    Ok(CheckReport {
        recorded_decisions: recording.decisions.len(),
        rerun_decisions: decisions.0.len(),
        first_difference: first,
        outcome_identical: outcome_difference.is_none(),
        outcome_difference,
        prefix,
    })
}

#[cfg(test)]
mod tests {
    use super::CheckReport;

    fn report(prefix: bool, rerun_decisions: usize) -> CheckReport {
        CheckReport {
            recorded_decisions: 3,
            rerun_decisions,
            first_difference: None,
            outcome_identical: true,
            outcome_difference: None,
            prefix,
        }
    }

    #[test]
    fn the_verdict_says_identical_up_to_a_cut_or_different() {
        let file = std::path::Path::new("a.mcap");
        assert_eq!(
            report(false, 3).verdict_text(file),
            "identical: 3 decisions and the outcome match the recording"
        );
        assert!(report(true, 5).verdict_text(file).starts_with(
            "identical up to the cut: the 3 recorded decisions are the first 3 of the re-run's 5"
        ));
        let different = report(false, 4);
        assert!(different.verdict_text(file).starts_with("DIFFERENT: {"));
        assert_eq!(different.verdict_json(file)["outcome_identical"], true);
        assert!(report(true, 5).verdict_json(file)["outcome_identical"].is_null());
    }
}
