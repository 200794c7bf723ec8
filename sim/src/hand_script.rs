//! The human hand's script as a command names it: from a file, drawn at random for a layout, or
//! none. Shared by `neatfield scene` and `neatfield episode`.

use std::path::{Path, PathBuf};

use human_model::{Script, ScriptError};
use scenarios::Layout;

use crate::SceneSettings;

/// Why a script could not be had.
#[derive(Debug, thiserror::Error)]
pub enum HandScriptError {
    /// The source is neither `random`, `none` nor an existing file.
    #[error("no such file (or use `random` or `none`)")]
    NoFile(PathBuf),
    /// The file is not a script, or does not fit the layout.
    #[error(transparent)]
    Script(#[from] ScriptError),
}

/// The script `source` names: `none`, `random` (drawn from `seed` for `layout` as `task` shows
/// it to the human, with the scene's hand settings) or a JSON or TOML file, checked against the
/// layout.
pub fn hand_script(
    task: &dyn crate::task::Task,
    source: &str,
    seed: u64,
    layout: &Layout,
    settings: &SceneSettings,
) -> Result<Script, HandScriptError> {
    match source {
        "none" => Ok(Script::none()),
        "random" => Ok(Script::random(
            seed,
            &task.script_objects(layout),
            &settings.hand,
        )),
        path => {
            if !Path::new(path).exists() {
                return Err(HandScriptError::NoFile(PathBuf::from(path)));
            }
            let script = Script::load(path)?;
            script.validate(layout.objects.len())?;
            Ok(script)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scenarios::LayoutRules;

    #[test]
    fn names_give_no_script_a_random_one_or_a_missing_file() {
        let layout = Layout::parse("s:10,l:30", &LayoutRules::default()).expect("layout");
        let settings = SceneSettings::default();
        let none =
            hand_script(&crate::packing::Packing, "none", 1, &layout, &settings).expect("none");
        assert!(none.actions.is_empty());
        let a =
            hand_script(&crate::packing::Packing, "random", 3, &layout, &settings).expect("random");
        let b =
            hand_script(&crate::packing::Packing, "random", 3, &layout, &settings).expect("random");
        assert_eq!(a, b, "a seed draws one script");
        let missing = hand_script(
            &crate::packing::Packing,
            "/no/such/script.json",
            1,
            &layout,
            &settings,
        );
        assert!(matches!(missing, Err(HandScriptError::NoFile(_))));
    }
}
