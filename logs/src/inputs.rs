//! Everything an episode is made from, stored with its recording as attachments (genome,
//! scenario, settings) so the episode can be run again from the file alone.

use controller::DnfSettings;
use evolution::Genome;
use human_model::Script;
use scenarios::{Layout, LayoutRules, Scenario};
use serde_json::{json, Value};
use sim::fitness::{EmbodiedSettings, ScenarioResult};

/// The genome, the scenario, the settings and the seed of an episode.
#[derive(Debug, Clone)]
pub struct EpisodeInputs {
    /// The task.
    pub task: &'static dyn sim::Task,
    /// The controller's genome.
    pub genome: Genome,
    /// The layout and the human's script.
    pub scenario: Scenario,
    /// The field simulation's settings.
    pub dnf: DnfSettings,
    /// The closed loop, the scene, the oracle and the fitness weights.
    pub settings: EmbodiedSettings,
    /// The episode's seed (field noise, camera).
    pub seed: u64,
}

impl EpisodeInputs {
    /// `scenario.json`: the scenario file format (`neatfield episode --scenario` reads it).
    pub fn scenario_json(&self) -> Value {
        let mut value = json!({
            "layout": self.scenario.layout.to_string(),
            "script": self.scenario.script,
            "seed": self.seed,
        });
        // Packing's recordings name no task, so they stay as they were before tasks.
        if self.task.name() != sim::DEFAULT_TASK {
            value["task"] = json!(self.task.name());
        }
        value
    }

    /// `settings.json`: the DNF and embodied settings.
    pub fn settings_json(&self) -> Value {
        json!({ "dnf": self.dnf, "embodied": self.settings })
    }

    /// Rebuilds the inputs from the attachments' texts; `origin` names the file in errors.
    pub fn from_attachments(
        genome: &str,
        scenario: &str,
        settings: &str,
        name: &str,
        origin: &str,
    ) -> Result<Self, String> {
        let genome = Genome::from_json_str(genome, &format!("{origin} genome.json"))
            .map_err(|e| e.to_string())?;
        let file: Value =
            serde_json::from_str(scenario).map_err(|e| format!("scenario.json: {e}"))?;
        let layout = file
            .get("layout")
            .and_then(Value::as_str)
            .ok_or("scenario.json has no layout")?;
        let layout = Layout::parse(layout, &LayoutRules::default())
            .map_err(|e| format!("scenario.json layout: {e}"))?;
        let script = file.get("script").ok_or("scenario.json has no script")?;
        let script = Script::from_json_str(&script.to_string(), &format!("{origin} scenario.json"))
            .map_err(|e| e.to_string())?;
        let seed = file
            .get("seed")
            .and_then(Value::as_u64)
            .ok_or("scenario.json has no seed")?;
        let task = match file.get("task") {
            None => None,
            Some(Value::String(name)) => Some(name.as_str()),
            Some(other) => return Err(format!("scenario.json task: not a name: {other}")),
        };
        let task = tasks::named(task).map_err(|e| format!("scenario.json: {e}"))?;
        let settings: Value =
            serde_json::from_str(settings).map_err(|e| format!("settings.json: {e}"))?;
        let dnf = serde_json::from_value(settings.get("dnf").cloned().unwrap_or(Value::Null))
            .map_err(|e| format!("settings.json dnf: {e}"))?;
        let embodied =
            serde_json::from_value(settings.get("embodied").cloned().unwrap_or(Value::Null))
                .map_err(|e| format!("settings.json embodied: {e}"))?;
        Ok(Self {
            task,
            genome,
            scenario: Scenario {
                name: name.to_string(),
                layout,
                script,
            },
            dnf,
            settings: embodied,
            seed,
        })
    }
}

/// An episode's result as compared between runs: the judgement, the fitness and the report,
/// without wall-clock times and with the oracle's per-cycle samples counted, not listed.
pub fn outcome_json(result: &ScenarioResult) -> Value {
    let mut value = serde_json::to_value(result).unwrap_or(Value::Null);
    if let Some(outcome) = value.get_mut("outcome").and_then(Value::as_object_mut) {
        if let Some(report) = outcome.get_mut("report").and_then(Value::as_object_mut) {
            report.remove("wall_time_s");
        }
        if let Some(record) = outcome.get_mut("record").and_then(Value::as_object_mut) {
            let samples = record
                .remove("samples")
                .and_then(|s| s.as_array().map(Vec::len))
                .unwrap_or(0);
            record.insert("sample_count".to_string(), json!(samples));
        }
    }
    value
}
