//! A regression: a genome's controller on many random layouts with random human scripts, every
//! episode judged by the oracle, on this machine's threads or a cluster's workers, the episodes
//! recorded where asked (every one, or those with a wrong response or a failure).

use std::path::{Path, PathBuf};

use controller::DnfSettings;
use evolution::Genome;
use rayon::prelude::*;
use scenarios::fluency::{fluency_rows, FluencyRow};
use scenarios::oracle::{summary, SummaryRow};
use scenarios::{LayoutRules, Scenario};
use sim::fitness::{EmbodiedSettings, ScenarioResult};
use sim::runner::{EpisodeJob, EpisodeRunner, LocalRunner};
use sim::SceneError;

use crate::error::JobsError;

/// A regression asked for.
#[derive(Debug, Clone)]
pub struct Regression {
    /// The task.
    pub task: &'static dyn sim::Task,
    /// The genome.
    pub genome: Genome,
    /// Random layouts to run.
    pub layouts: usize,
    /// Seed of the first layout (layout i uses seed + i, for its layout, script and noise).
    pub seed: u64,
    /// The field settings.
    pub dnf: DnfSettings,
    /// The episodes' settings.
    pub settings: EmbodiedSettings,
    /// Record every episode into this folder.
    pub record_all: Option<PathBuf>,
    /// Record every episode with a wrong response or a failure into this folder.
    pub record_failures: Option<PathBuf>,
}

/// A regression run: its episodes and what recording them left.
#[derive(Debug)]
pub struct RegressionOutcome {
    /// The task.
    pub task: &'static dyn sim::Task,
    /// The layouts and scripts, in order.
    pub scenarios: Vec<Scenario>,
    /// Each one's episode, judged and scored.
    pub results: Vec<ScenarioResult>,
    /// Episodes recorded.
    pub recorded: usize,
    /// Why recordings failed, one line each.
    pub recording_errors: Vec<String>,
}

impl Regression {
    /// The layouts and human scripts, one per seed.
    pub fn scenarios(&self) -> Result<Vec<Scenario>, JobsError> {
        (0..self.layouts as u64)
            .map(|i| {
                self.task.random_scenario(
                    self.seed + i,
                    &LayoutRules::default(),
                    &self.settings.scene.hand,
                )
            })
            .collect::<Result<_, _>>()
            .map_err(JobsError::from)
    }

    /// The id of this regression on a cluster: it tells it apart from others sharing the
    /// cluster, also from the same regression started twice (a regression is never resumed).
    pub fn cluster_run_id(&self) -> Result<String, JobsError> {
        let started = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let id = serde_json::to_vec(&(
            "regress",
            std::process::id(),
            started,
            self.genome.to_json_value(),
            self.seed,
            self.layouts,
            &self.dnf,
            &self.settings,
        ))
        .map_err(|source| JobsError::JsonWrite {
            what: "the regression's id",
            source,
        })?;
        Ok(cluster::coordinator::run_id(&id))
    }

    /// Makes the recording folders.
    pub fn create_folders(&self) -> Result<(), JobsError> {
        for dir in [&self.record_all, &self.record_failures]
            .into_iter()
            .flatten()
        {
            std::fs::create_dir_all(dir).map_err(|source| JobsError::CreateDir {
                path: dir.clone(),
                source,
            })?;
        }
        Ok(())
    }

    /// What episode `i` of `scenario` runs with.
    fn inputs(&self, i: usize, scenario: &Scenario) -> logs::EpisodeInputs {
        logs::EpisodeInputs {
            task: self.task,
            genome: self.genome.clone(),
            scenario: scenario.clone(),
            dnf: self.dnf,
            settings: self.settings.clone(),
            seed: self.seed + i as u64,
        }
    }

    /// Runs the episodes of `scenarios`: recorded here (with `record_all`), else on `cluster`'s
    /// workers if given (finished once the episodes are in), else on this machine's threads;
    /// then the episodes with a wrong response or a failure are run again to be recorded (with
    /// `record_failures`, unless already recorded there).
    pub fn run(
        &self,
        scenarios: Vec<Scenario>,
        cluster: Option<cluster::Coordinator>,
    ) -> Result<RegressionOutcome, JobsError> {
        let runs: Vec<(Result<ScenarioResult, SceneError>, Option<String>)> = match &self.record_all
        {
            Some(dir) => scenarios
                .par_iter()
                .enumerate()
                .map(|(i, s)| {
                    let run = logs::record_scenario(&self.inputs(i, s), &recording_path(dir, s));
                    (run.result, run.recording.err().map(|e| e.to_string()))
                })
                .collect(),
            None => {
                let spec = self.genome.architecture();
                let runner: &dyn EpisodeRunner = match &cluster {
                    Some(c) => c,
                    None => &LocalRunner,
                };
                let jobs: Vec<EpisodeJob> = scenarios
                    .iter()
                    .enumerate()
                    .map(|(i, s)| EpisodeJob {
                        task: self.task,
                        spec: &spec,
                        dnf: &self.dnf,
                        scenario: s,
                        settings: &self.settings,
                        seed: self.seed + i as u64,
                    })
                    .collect();
                let results = runner.run_episodes(&jobs).map_err(JobsError::Episodes)?;
                if let Some(c) = cluster {
                    c.finish()?;
                }
                results.into_iter().map(|r| (r, None)).collect()
            }
        };
        let mut recording_errors: Vec<String> = Vec::new();
        let mut results = Vec::with_capacity(runs.len());
        for (result, error) in runs {
            results.push(result?);
            recording_errors.extend(error);
        }
        let mut recorded = if self.record_all.is_some() {
            results.len()
        } else {
            0
        };
        if let Some(dir) = &self.record_failures {
            let again: Vec<Option<String>> = scenarios
                .par_iter()
                .zip(&results)
                .enumerate()
                .filter(|(_, (_, r))| r.judgement.wrong > 0 || r.outcome.report.failure.is_some())
                .filter(|(_, (s, _))| {
                    self.record_all.as_deref() != Some(dir.as_path())
                        || !recording_path(dir, s).exists()
                })
                .map(|(i, (s, _))| {
                    logs::record_scenario(&self.inputs(i, s), &recording_path(dir, s))
                        .recording
                        .err()
                        .map(|e| e.to_string())
                })
                .collect();
            recorded += again.len();
            recording_errors.extend(again.into_iter().flatten());
        }
        Ok(RegressionOutcome {
            task: self.task,
            scenarios,
            results,
            recorded,
            recording_errors,
        })
    }
}

impl RegressionOutcome {
    /// The episodes summed up like the paper's Table 1, in the task's columns.
    pub fn table(&self) -> Vec<SummaryRow> {
        summary(
            self.scenarios
                .iter()
                .zip(&self.results)
                .map(|(s, r)| (s.layout.clone(), r.judgement.clone())),
        )
    }

    /// The episodes' fluency per configuration, in Table 1's order, then the total.
    pub fn fluency(&self) -> Vec<FluencyRow> {
        fluency_rows(
            self.scenarios
                .iter()
                .zip(&self.results)
                .map(|(s, r)| (s.layout.clone(), r.fluency)),
        )
    }

    /// Wrong responses in all.
    pub fn wrong(&self) -> usize {
        self.results.iter().map(|r| r.judgement.wrong).sum()
    }

    /// The episodes that failed, as "scenario: why".
    pub fn failures(&self) -> Vec<String> {
        self.scenarios
            .iter()
            .zip(&self.results)
            .filter_map(|(s, r)| {
                r.outcome
                    .report
                    .failure
                    .as_ref()
                    .map(|f| format!("{}: {f}", s.name))
            })
            .collect()
    }

    /// The episodes that ended with frames left (time limit, a frame dropped, a failure): no
    /// verdict need be wrong, but the task is not done.
    pub fn unfinished(&self) -> Vec<&str> {
        self.scenarios
            .iter()
            .zip(&self.results)
            .filter(|(s, r)| r.outcome.packed < s.layout.objects.len())
            .map(|(s, _)| s.name.as_str())
            .collect()
    }
}

/// Where an episode's recording goes: DIR/<scenario name>.mcap.
fn recording_path(dir: &Path, scenario: &Scenario) -> PathBuf {
    let name: String = scenario
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{name}.mcap"))
}
