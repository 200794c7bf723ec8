//! Scenarios: a layout and what the human does in it, as data (JSON or TOML) or built in: the
//! paper's eight Table 1 configurations (`table1-s2l1`: two small frames, one large).

use std::path::Path;

use human_model::{Action, Script, ScriptObject};
use serde::Deserialize;

use crate::layout::{FrameKind, Layout, LayoutRules};

/// A layout with the human's script.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Its name (the built-in name or the file).
    pub name: String,
    /// The frames.
    pub layout: Layout,
    /// What the human does.
    pub script: Script,
}

/// What can be wrong with a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioFileError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// The file is not a scenario.
    #[error("scenario {origin}: {message}")]
    Invalid {
        /// The file or name.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// No file and no built-in scenario has that name.
    #[error("no scenario file or built-in scenario named `{name}` (built-in: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The built-in names.
        known: String,
    },
}

/// The two spellings of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScenarioFormat {
    /// JSON (any file not ending in `.toml`).
    Json,
    /// TOML (a file ending in `.toml`).
    Toml,
}

/// The scenario file format: `{"layout": "s:10,l:30", "script": {"actions": [...]} | "random" | "none", "seed": 1}`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    layout: String,
    #[serde(default)]
    script: Option<serde_json::Value>,
    #[serde(default)]
    seed: u64,
}

/// Multiplies a random scenario's seed into its human script's seed (so layout and script are
/// drawn from unrelated streams).
pub const RANDOM_SCRIPT_SEED_MULTIPLIER: u64 = 0x9e37_79b9_7f4a_7c15;

/// The built-in scenario names.
pub const BUILTIN: [&str; 8] = [
    "table1-s1l0",
    "table1-s0l1",
    "table1-s2l0",
    "table1-s0l2",
    "table1-s1l1",
    "table1-s2l1",
    "table1-s1l2",
    "table1-s2l2",
];

/// The objects of a layout as the human model's random scripts see them.
pub fn script_objects(layout: &Layout) -> Vec<ScriptObject> {
    layout
        .objects
        .iter()
        .map(|o| ScriptObject {
            large: o.kind == FrameKind::Large,
            p_cm: o.p,
        })
        .collect()
}

/// The human packs the frames in `order`: each large one carried with the robot, each small one
/// alone, with a pause before the first reach, then leaves.
fn packing_script(order: &[usize], pause_s: f64) -> Script {
    let mut script = Script::packing(order);
    script.actions.insert(0, Action::Wait { seconds: pause_s });
    script
}

impl Scenario {
    /// A built-in scenario: the paper's Table 1 configurations, each a layout with a human who
    /// reaches every large frame (so the robot must join) and some small ones (so the robot
    /// must take the others, or hold back from the last).
    pub fn builtin(name: &str) -> Option<Self> {
        let (layout, order, pause): (&str, &[usize], f64) = match name {
            "table1-s1l0" => ("s:30", &[0], 0.5),
            "table1-s0l1" => ("l:30", &[0], 0.5),
            "table1-s2l0" => ("s:15,s:45", &[0, 1], 0.5),
            "table1-s0l2" => ("l:15,l:45", &[0, 1], 0.5),
            "table1-s1l1" => ("s:15,l:45", &[1, 0], 0.5),
            "table1-s2l1" => ("s:10,l:30,s:50", &[1, 0, 2], 0.5),
            "table1-s1l2" => ("l:10,s:30,l:50", &[0, 2, 1], 0.5),
            "table1-s2l2" => ("s:10,l:25,s:40,l:55", &[1, 0, 3, 2], 0.5),
            _ => return None,
        };
        let layout = Layout::parse(layout, &LayoutRules::default()).ok()?;
        Some(Self {
            name: name.to_string(),
            layout,
            script: packing_script(order, pause),
        })
    }

    /// N for `random-N`, the name of regression layout N (the names `neatfield regress` prints;
    /// it runs layout N with seed N); None for any other name.
    pub fn regression_seed(name: &str) -> Option<u64> {
        name.strip_prefix("random-")?.parse().ok()
    }

    /// A built-in (packing) scenario by name, `random-N`, or a scenario file (JSON or TOML).
    pub fn resolve(name_or_path: &str) -> Result<Self, ScenarioFileError> {
        let hand = human_model::HandSettings::default();
        Self::resolve_with(
            name_or_path,
            &Self::builtin,
            &|seed| Self::random(seed, &LayoutRules::default(), &hand),
            &BUILTIN,
            &script_objects,
        )
    }

    /// A scenario by name or file with a task's pieces: its built-in scenarios (`builtin`,
    /// named `known`), its `random-N` (`random`) and its view of the frames for a file's
    /// `"random"` script (`objects`).
    pub fn resolve_with(
        name_or_path: &str,
        builtin: &dyn Fn(&str) -> Option<Scenario>,
        random: &dyn Fn(u64) -> Result<Scenario, crate::LayoutError>,
        known: &[&str],
        objects: &dyn Fn(&Layout) -> Vec<ScriptObject>,
    ) -> Result<Self, ScenarioFileError> {
        if let Some(s) = builtin(name_or_path) {
            return Ok(s);
        }
        if let Some(seed) = Self::regression_seed(name_or_path) {
            return random(seed).map_err(|e| ScenarioFileError::Invalid {
                origin: name_or_path.to_string(),
                message: e.to_string(),
            });
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(ScenarioFileError::Unknown {
                name: name_or_path.to_string(),
                known: format!("{}, random-N", known.join(", ")),
            });
        }
        Self::load_with(path, objects)
    }

    /// Reads a scenario file: JSON, or TOML by its `.toml` extension.
    pub fn load(path: &Path) -> Result<Self, ScenarioFileError> {
        Self::load_with(path, &script_objects)
    }

    /// [`Scenario::load`] where a `"random"` script sees the frames as `objects` says (a task's
    /// rule: which frames the human carries with the robot).
    pub fn load_with(
        path: &Path,
        objects: &dyn Fn(&Layout) -> Vec<ScriptObject>,
    ) -> Result<Self, ScenarioFileError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioFileError::Read {
            path: origin.clone(),
            message: e.to_string(),
        })?;
        let format = if path.extension().is_some_and(|e| e == "toml") {
            ScenarioFormat::Toml
        } else {
            ScenarioFormat::Json
        };
        Self::from_text_with(&text, format, &origin, objects)
    }

    /// Reads a scenario from the text of a scenario file; `origin` names it in errors and is
    /// the scenario's name.
    pub fn from_text(
        text: &str,
        format: ScenarioFormat,
        origin: &str,
    ) -> Result<Self, ScenarioFileError> {
        Self::from_text_with(text, format, origin, &script_objects)
    }

    /// [`Scenario::from_text`] with a task's view of the frames for a `"random"` script.
    pub fn from_text_with(
        text: &str,
        format: ScenarioFormat,
        origin: &str,
        objects: &dyn Fn(&Layout) -> Vec<ScriptObject>,
    ) -> Result<Self, ScenarioFileError> {
        let invalid = |message: String| ScenarioFileError::Invalid {
            origin: origin.to_string(),
            message,
        };
        let file: ScenarioFile = match format {
            ScenarioFormat::Toml => toml::from_str(text).map_err(|e| invalid(e.to_string()))?,
            ScenarioFormat::Json => {
                serde_json::from_str(text).map_err(|e| invalid(e.to_string()))?
            }
        };
        let layout = Layout::parse(&file.layout, &LayoutRules::default())
            .map_err(|e| invalid(format!("layout: {e}")))?;
        let script = match file.script {
            None => Script::none(),
            Some(serde_json::Value::String(s)) if s == "none" => Script::none(),
            Some(serde_json::Value::String(s)) if s == "random" => Script::random(
                file.seed,
                &objects(&layout),
                &human_model::HandSettings::default(),
            ),
            Some(serde_json::Value::String(s)) => {
                return Err(invalid(format!(
                    "script `{s}`: use an object with actions, \"random\" or \"none\""
                )))
            }
            Some(value) => Script::from_json_str(&value.to_string(), origin)
                .map_err(|e| invalid(e.to_string()))?,
        };
        script
            .validate(layout.objects.len())
            .map_err(|e| invalid(e.to_string()))?;
        Ok(Self {
            name: origin.to_string(),
            layout,
            script,
        })
    }

    /// A random layout with a random human script, both from `seed` (the regression layouts).
    pub fn random(
        seed: u64,
        rules: &LayoutRules,
        hand: &human_model::HandSettings,
    ) -> Result<Self, crate::LayoutError> {
        let layout = Layout::random(seed, rules)?;
        let script = Script::random(
            seed.wrapping_mul(RANDOM_SCRIPT_SEED_MULTIPLIER) ^ 1,
            &script_objects(&layout),
            hand,
        );
        Ok(Self {
            name: format!("random-{seed}"),
            layout,
            script,
        })
    }
}
