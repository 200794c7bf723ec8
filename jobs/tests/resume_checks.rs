//! An embodied run folder resumes only with settings that have every key of the fitness it was
//! scored by; one without any of the newest keys was scored differently and is refused, its
//! missing key named.

use evolution::config::{EvolutionConfig, Preset};
use evolution::run::folder::{RunFolder, RunInfo};
use evolution::run::FitnessKind;
use jobs::embodied_settings::{embodied_settings, write_embodied_settings, EMBODIED_SETTINGS_FILE};
use jobs::JobsError;
use sim::fitness::EmbodiedSettings;

/// An embodied run folder in a fresh temporary folder, with the default settings kept.
fn folder(name: &str) -> RunFolder {
    let dir = std::env::temp_dir().join(format!("neatfield-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let info = RunInfo {
        task: None,
        seed: 1,
        fitness: FitnessKind::Embodied,
        protocol: "paper-layouts".to_string(),
        settle_early: false,
        settings: Default::default(),
        version: "test".to_string(),
        prefilter: Some(0.75),
        embodied_share: Some(0.1),
    };
    let config = EvolutionConfig::preset(Preset::Embodied);
    let folder = RunFolder::create(&dir, &config, &info).expect("folder");
    write_embodied_settings(&folder, &EmbodiedSettings::default()).expect("settings");
    folder
}

#[test]
fn settings_kept_whole_resume_as_they_were_written() {
    let folder = folder("whole");
    let settings = embodied_settings(&sim::packing::Packing, &folder, true).expect("resumes");
    assert_eq!(settings, EmbodiedSettings::default());
    let _ = std::fs::remove_dir_all(folder.dir());
}

#[test]
fn settings_without_a_newest_key_are_refused_naming_it() {
    for (line, key) in [
        ("weld_grasp", "scene.skills.weld_grasp"),
        ("dynamics = \"kinematic\"", "episodes.dynamics"),
        ("staged_prefilter", "episodes.staged_prefilter"),
        ("stage_batch", "episodes.stage_batch"),
    ] {
        let folder = folder(key);
        let path = folder.path(EMBODIED_SETTINGS_FILE);
        let text = std::fs::read_to_string(&path).expect("read");
        let without: String = text
            .lines()
            .filter(|l| !l.starts_with(line))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_ne!(without, text, "{line} is in the settings");
        std::fs::write(&path, without).expect("write");
        match embodied_settings(&sim::packing::Packing, &folder, true) {
            Err(JobsError::Earlier { key: missing, .. }) => assert_eq!(missing, key),
            other => panic!("{key}: {other:?}"),
        }
        // A new run never checks: it reads what it was given.
        assert!(
            embodied_settings(&sim::packing::Packing, &folder, false).is_ok(),
            "{key}"
        );
        let _ = std::fs::remove_dir_all(folder.dir());
    }
}

#[test]
fn a_folder_without_settings_is_refused_and_a_new_one_gets_the_defaults() {
    let folder = folder("none");
    std::fs::remove_file(folder.path(EMBODIED_SETTINGS_FILE)).expect("remove");
    assert!(matches!(
        embodied_settings(&sim::packing::Packing, &folder, true),
        Err(JobsError::Earlier { .. })
    ));
    assert_eq!(
        embodied_settings(&sim::packing::Packing, &folder, false).expect("defaults"),
        EmbodiedSettings::default()
    );
    assert!(folder.path(EMBODIED_SETTINGS_FILE).exists());
    let _ = std::fs::remove_dir_all(folder.dir());
}
