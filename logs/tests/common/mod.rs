//! Helpers shared by the recording tests: a scratch folder per test binary and the deployed
//! genome's episode inputs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use evolution::Genome;
use logs::EpisodeInputs;
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;

/// A fresh folder for this test binary's files (under target/tmp, emptied at each run); `name`
/// is the binary's, so binaries running at once keep apart.
pub fn scratch(name: &str) -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch folder");
        dir
    })
}

/// The deployed genome on `scenario` with the default settings and noise seed `seed`.
pub fn fig5_inputs(scenario: &str, seed: u64) -> EpisodeInputs {
    let text = scenarios::genomes::builtin("paper-fig5").expect("built-in genome");
    EpisodeInputs {
        task: &sim::packing::Packing,
        genome: Genome::from_json_str(text, "paper-fig5").expect("genome"),
        scenario: Scenario::resolve(scenario).expect("scenario"),
        dnf: controller::DnfSettings::default(),
        settings: EmbodiedSettings::default(),
        seed,
    }
}
