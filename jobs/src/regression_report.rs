//! What `neatfield regress` says of its episodes: the documented JSON, and the text (one line
//! per layout with its wrong responses, the Table 1 sums, the fluency, the robot's skill
//! failures, the unfinished and failed episodes).

use std::collections::BTreeMap;
use std::fmt::Write;

use scenarios::fluency::render_fluency_table;
use scenarios::oracle::{render_summary, response_kinds};
use serde_json::{json, Value};
use sim::episode_report::episode_json;

use crate::regression::RegressionOutcome;

impl RegressionOutcome {
    /// The documented JSON: {"unfinished", "episodes", "table", "fluency", "wrong", "failures"}.
    pub fn json(&self) -> Value {
        json!({
            "unfinished": self.unfinished(),
            "episodes": self.scenarios.iter().zip(&self.results).map(|(s, r)| episode_json(s, r)).collect::<Vec<_>>(),
            "table": self.table(),
            "fluency": self.fluency(),
            "wrong": self.wrong(),
            "failures": self.failures(),
        })
    }

    /// The text `neatfield regress` prints (its `--help` explains the lines), each line ending
    /// in a newline.
    pub fn text(&self) -> String {
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = self.write_text(&mut out);
        out
    }

    fn write_text(&self, out: &mut String) -> std::fmt::Result {
        for (s, r) in self.scenarios.iter().zip(&self.results) {
            let mark = if r.judgement.wrong == 0 {
                "ok"
            } else {
                "WRONG"
            };
            writeln!(
                out,
                "{:<11} {:<22} responses {:>2} ({}), wrong {}, {} {}/{}  {mark}",
                s.name,
                s.layout.to_string(),
                r.judgement.responses.len(),
                response_kinds(&r.judgement),
                r.judgement.wrong,
                self.task.done_word(),
                r.outcome.packed,
                s.layout.objects.len()
            )?;
            for resp in r.judgement.responses.iter().filter(|x| !x.correct) {
                writeln!(
                    out,
                    "    {:.2} s: {}",
                    resp.t,
                    resp.reason.clone().unwrap_or_default()
                )?;
            }
        }
        writeln!(
            out,
            "{}",
            render_summary(self.task.summary_columns(), &self.table())
        )?;
        writeln!(
            out,
            "fluency (mean ± sd per configuration; docs/fluency.md):"
        )?;
        writeln!(out, "{}", render_fluency_table(&self.fluency()))?;
        let skill_failures: Vec<_> = self
            .results
            .iter()
            .map(|r| r.outcome.report.skill_failures())
            .collect();
        if let Some(line) = skill_failures_line(&skill_failures) {
            writeln!(out, "{line}")?;
        }
        let unfinished = self.unfinished();
        if !unfinished.is_empty() {
            writeln!(
                out,
                "episodes that ended with frames left: {} ({})",
                unfinished.len(),
                unfinished.join(", ")
            )?;
        }
        for f in &self.failures() {
            writeln!(out, "episode failed: {f}")?;
        }
        Ok(())
    }
}

/// How often the robot's skills failed (a frame dropped, a grip lost): physics trouble that the
/// controller then has to recover from, reported apart from the oracle's verdicts; none if no
/// skill failed. `per_episode` holds each episode's failures as (time s, skill, why).
pub fn skill_failures_line(per_episode: &[Vec<(f64, &str, &str)>]) -> Option<String> {
    let mut by_skill: BTreeMap<&str, usize> = BTreeMap::new();
    for &(_, skill, _) in per_episode.iter().flatten() {
        *by_skill.entry(skill).or_default() += 1;
    }
    let episodes = per_episode.iter().filter(|f| !f.is_empty()).count();
    (episodes > 0).then(|| {
        let list: Vec<String> = by_skill.iter().map(|(s, n)| format!("{s} {n}")).collect();
        format!(
            "robot skill failures in {episodes} of {} episodes: {}",
            per_episode.len(),
            list.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::skill_failures_line;

    #[test]
    fn skill_failures_are_counted_by_skill_over_the_episodes_that_had_any() {
        assert_eq!(skill_failures_line(&[vec![], vec![]]), None);
        let line = skill_failures_line(&[
            vec![(1.0, "pick", "dropped"), (2.0, "place", "lost")],
            vec![],
            vec![(3.0, "pick", "dropped")],
        ]);
        assert_eq!(
            line.as_deref(),
            Some("robot skill failures in 2 of 3 episodes: pick 2, place 1")
        );
    }
}
