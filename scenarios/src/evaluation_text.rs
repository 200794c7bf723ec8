//! An evaluation as `neatfield evaluate` prints it: the documented JSON, or a line per
//! objective marked against the protocol's success threshold, then the total and the rule.

use std::fmt::Write;

use serde_json::{json, Value};

use crate::evaluation::Evaluation;
use crate::protocol::{Success, SuccessRule};

impl Evaluation {
    /// The documented JSON: {"protocol", "objectives", "objective_names", "total", "success",
    /// "seed", "steps"}; `seed` is the noise seed it was run with.
    pub fn json(&self, seed: u64) -> Value {
        json!({
            "protocol": self.protocol,
            "objectives": self.scores(),
            "objective_names": self.objectives.iter().map(|o| o.name.clone()).collect::<Vec<_>>(),
            "total": self.total,
            "success": self.success,
            "seed": seed,
            "steps": self.steps,
        })
    }

    /// The text, each line ending in a newline; `success` is the protocol's rule.
    pub fn text(&self, success: &Success, seed: u64) -> String {
        let mut out = format!(
            "protocol `{}`, seed {}, {} Euler steps\n",
            self.protocol, seed, self.steps
        );
        let threshold = success.threshold;
        for objective in &self.objectives {
            let mark = if objective.score >= threshold {
                "ok"
            } else {
                "below"
            };
            let _ = writeln!(
                out,
                "  {:<48} {:.4}  {mark}",
                objective.name, objective.score
            );
        }
        let rule = match success.rule {
            SuccessRule::EveryObjective => format!("every objective >= {threshold:.2}"),
            SuccessRule::Total => format!("total >= {threshold:.2}"),
        };
        let _ = writeln!(
            out,
            "total {:.4}; success: {} ({rule})",
            self.total,
            if self.success { "yes" } else { "no" }
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::evaluation::{Evaluation, Objective};
    use crate::protocol::{Success, SuccessRule};

    #[test]
    fn objectives_below_the_threshold_are_marked() {
        let evaluation = Evaluation {
            protocol: "paper".to_string(),
            objectives: vec![
                Objective {
                    name: "a".to_string(),
                    score: 0.95,
                },
                Objective {
                    name: "b".to_string(),
                    score: 0.5,
                },
            ],
            total: 0.725,
            success: false,
            steps: 100,
        };
        let rule = Success {
            rule: SuccessRule::EveryObjective,
            threshold: 0.9,
        };
        let text = evaluation.text(&rule, 3);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "protocol `paper`, seed 3, 100 Euler steps");
        assert!(lines[1].ends_with(" 0.9500  ok") && lines[2].ends_with(" 0.5000  below"));
        assert_eq!(
            lines[3],
            "total 0.7250; success: no (every objective >= 0.90)"
        );
        assert_eq!(evaluation.json(3)["objective_names"][1], "b");
    }
}
