//! An embodied run's settings kept in its folder (embodied.toml), and the checks that refuse to
//! continue a folder scored by an earlier embodied fitness.

use std::path::Path;

use evolution::run::folder::RunFolder;
use sim::fitness::EmbodiedSettings;

use crate::error::JobsError;

/// The embodied settings of an embodied run, kept in its folder.
pub const EMBODIED_SETTINGS_FILE: &str = "embodied.toml";

/// A key of the settings that older folders lack: such a folder was scored (or confirmed)
/// differently, and is refused rather than continued.
#[derive(Debug, Clone, Copy)]
struct NewestKey {
    /// Its table, and the table inside that, if any.
    section: &'static str,
    sub: Option<&'static str>,
    key: &'static str,
    /// Its dotted name.
    name: &'static str,
    /// How a folder without it was scored.
    without: &'static str,
}

/// The newest keys, in the order they came.
const NEWEST_KEYS: [NewestKey; 4] = [
    NewestKey {
        section: "scene",
        sub: Some("skills"),
        key: "weld_grasp",
        name: "scene.skills.weld_grasp",
        without: "its grasps held by friction alone",
    },
    NewestKey {
        section: "episodes",
        sub: None,
        key: "dynamics",
        name: "episodes.dynamics",
        without: "every episode of its selection ran the multibody arm",
    },
    NewestKey {
        section: "episodes",
        sub: None,
        key: "staged_prefilter",
        name: "episodes.staged_prefilter",
        without: "its pre-filter evaluated every genome whole",
    },
    NewestKey {
        section: "episodes",
        sub: None,
        key: "stage_batch",
        name: "episodes.stage_batch",
        without: "every genome ran its named scenarios as one stage, its random layouts in stages of `stage_size`",
    },
];

/// The embodied settings of a run: the defaults, written to the folder's `embodied.toml` when
/// the run starts and read from it when it resumes, so that a resumed run scores as it started.
/// A folder whose settings predate welded grasps (`scene.skills.weld_grasp`) was scored by
/// another fitness and is refused rather than continued under this one.
pub fn embodied_settings(
    task: &dyn sim::Task,
    folder: &RunFolder,
    resumed: bool,
) -> Result<EmbodiedSettings, JobsError> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    if resumed {
        return read_checked(folder);
    }
    // A new run from `neatfield evolve` has its settings written already (from --embodied).
    if path.exists() {
        return read_embodied_settings(&path);
    }
    let settings = task.default_settings();
    write_embodied_settings(folder, &settings)?;
    Ok(settings)
}

/// The settings of a folder to resume, refused if it lacks one of the [`NEWEST_KEYS`].
fn read_checked(folder: &RunFolder) -> Result<EmbodiedSettings, JobsError> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    let earlier = |newest: NewestKey| JobsError::Earlier {
        folder: folder.dir().to_path_buf(),
        file: EMBODIED_SETTINGS_FILE,
        key: newest.name,
        why: newest.without,
    };
    if !path.exists() {
        return Err(earlier(NEWEST_KEYS[0]));
    }
    let text = std::fs::read_to_string(&path).map_err(|source| JobsError::Read {
        path: path.clone(),
        source,
    })?;
    let invalid = |source| JobsError::EmbodiedSettings {
        path: path.clone(),
        source,
    };
    let table: toml::Table = toml::from_str(&text).map_err(invalid)?;
    let has = |section: &str, sub: Option<&str>, key: &str| {
        let table = table.get(section);
        let table = match sub {
            Some(sub) => table.and_then(|t| t.get(sub)),
            None => table,
        };
        table.and_then(|t| t.get(key)).is_some()
    };
    let missing = NEWEST_KEYS
        .into_iter()
        .find(|k| !has(k.section, k.sub, k.key));
    let settings: EmbodiedSettings = toml::Value::Table(table).try_into().map_err(invalid)?;
    match missing {
        Some(newest) => Err(earlier(newest)),
        None => Ok(settings),
    }
}

/// The embodied settings of a run folder's file.
pub fn read_embodied_settings(path: &Path) -> Result<EmbodiedSettings, JobsError> {
    let text = std::fs::read_to_string(path).map_err(|source| JobsError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|source| JobsError::EmbodiedSettings {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads embodied settings from `path` over `defaults` (a task's): every key the file leaves
/// out keeps the defaults' value. Over packing's defaults this is [`read_embodied_settings`].
pub fn read_embodied_settings_over(
    path: &Path,
    defaults: &EmbodiedSettings,
) -> Result<EmbodiedSettings, JobsError> {
    if *defaults == EmbodiedSettings::default() {
        return read_embodied_settings(path);
    }
    let text = std::fs::read_to_string(path).map_err(|source| JobsError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |source| JobsError::EmbodiedSettings {
        path: path.to_path_buf(),
        source,
    };
    let file: toml::Table = toml::from_str(&text).map_err(bad)?;
    let base = toml::Table::try_from(defaults).map_err(|source| JobsError::TomlWrite {
        what: "the task's embodied settings",
        source,
    })?;
    let merged = merge(base, file);
    toml::Value::Table(merged).try_into().map_err(bad)
}

/// `over`'s keys over `base`'s, tables merged key by key.
fn merge(mut base: toml::Table, over: toml::Table) -> toml::Table {
    for (key, value) in over {
        let merged = match (base.remove(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => toml::Value::Table(merge(b, o)),
            (_, value) => value,
        };
        base.insert(key, merged);
    }
    base
}

/// Keeps an embodied run's settings in its folder.
pub fn write_embodied_settings(
    folder: &RunFolder,
    settings: &EmbodiedSettings,
) -> Result<(), JobsError> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    let text = toml::to_string(settings).map_err(|source| JobsError::TomlWrite {
        what: "the embodied settings",
        source,
    })?;
    std::fs::write(&path, text).map_err(|source| JobsError::Write { path, source })
}

/// The settings a run's new champions are shown in: those kept in an embodied run's folder,
/// else the defaults.
pub fn shown_settings(
    task: &dyn sim::Task,
    folder: &RunFolder,
    fitness: evolution::run::FitnessKind,
) -> Result<EmbodiedSettings, JobsError> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    if fitness.is_embodied() && path.exists() {
        read_embodied_settings(&path)
    } else {
        Ok(task.default_settings())
    }
}
