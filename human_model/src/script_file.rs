//! Reading scripts from JSON or TOML text and files, each action parsed on its own so an error
//! can name its index.

use std::path::Path;

use serde::Deserialize;

use crate::error::ScriptError;
use crate::script::{Action, Script};

/// The top level of a script file, with the actions still unparsed.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScript<V> {
    actions: Vec<V>,
}

impl Script {
    /// Reads a script from a `.json` or `.toml` file and checks its actions (not object indices:
    /// see [`Script::validate`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Script, ScriptError> {
        let path = path.as_ref();
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let parse = match extension.as_deref() {
            Some("json") => Script::from_json_str,
            Some("toml") => Script::from_toml_str,
            _ => {
                return Err(ScriptError::UnknownFormat {
                    file: path.to_path_buf(),
                })
            }
        };
        let text = std::fs::read_to_string(path).map_err(|source| ScriptError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        parse(&text, &path.display().to_string())
    }

    /// Parses a JSON script; `origin` names its source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Script, ScriptError> {
        let raw: RawScript<serde_json::Value> =
            serde_json::from_str(text).map_err(|e| parse_error(origin, e))?;
        let actions = raw
            .actions
            .into_iter()
            .enumerate()
            .map(|(index, value)| {
                serde_json::from_value(value).map_err(|e| action_error(origin, index, e))
            })
            .collect::<Result<Vec<Action>, _>>()?;
        finish(actions, origin)
    }

    /// Parses a TOML script (`[[actions]]` tables); `origin` names its source in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Script, ScriptError> {
        let raw: RawScript<toml::Value> =
            toml::from_str(text).map_err(|e| parse_error(origin, e))?;
        let actions = raw
            .actions
            .into_iter()
            .enumerate()
            .map(|(index, value)| value.try_into().map_err(|e| action_error(origin, index, e)))
            .collect::<Result<Vec<Action>, _>>()?;
        finish(actions, origin)
    }
}

fn finish(actions: Vec<Action>, origin: &str) -> Result<Script, ScriptError> {
    let script = Script {
        actions,
        origin: origin.to_string(),
    };
    script.check(None)?;
    Ok(script)
}

fn parse_error(origin: &str, e: impl std::fmt::Display) -> ScriptError {
    ScriptError::Parse {
        origin: origin.to_string(),
        message: e.to_string().trim_end().to_string(),
    }
}

fn action_error(origin: &str, index: usize, e: impl std::fmt::Display) -> ScriptError {
    ScriptError::Action {
        origin: origin.to_string(),
        index,
        message: e.to_string().trim_end().to_string(),
    }
}
