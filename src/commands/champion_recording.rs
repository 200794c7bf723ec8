//! `evolve --record-champion`: one recorded closed-loop episode of every new best genome, so a
//! run's progress can be watched in Foxglove. Recording never changes the run: the episode is
//! run after the generation's checkpoint, and a recording that fails is a warning.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use controller::DnfSettings;
use evolution::neat::population::Population;
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;

/// Folder of the champions' recordings inside a run folder.
pub const CHAMPIONS_DIR: &str = "champions";

/// Records an episode of each new champion of a run.
pub struct ChampionRecorder {
    scenario: Scenario,
    dir: PathBuf,
    dnf: DnfSettings,
    settings: EmbodiedSettings,
    seed: u64,
}

impl ChampionRecorder {
    /// Records `scenario` (a file or built-in name) into `run_dir/champions/`, with the run's
    /// field settings and its seed as the episode's seed.
    pub fn new(scenario: &str, run_dir: &Path, dnf: DnfSettings, seed: u64) -> Result<Self> {
        let scenario =
            Scenario::resolve(scenario).with_context(|| format!("--record-scenario {scenario}"))?;
        let dir = run_dir.join(CHAMPIONS_DIR);
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self {
            scenario,
            dir,
            dnf,
            settings: EmbodiedSettings::default(),
            seed,
        })
    }

    /// The file of the champion found in `generation`.
    pub fn file(&self, generation: usize) -> PathBuf {
        self.dir.join(format!("gen-{generation:04}.mcap"))
    }

    /// Records the population's champion if this generation found it (a new best genome) and
    /// it has no recording yet (a resumed run does not record a champion twice). Returns the
    /// file written.
    pub fn after_generation(&self, population: &Population) -> Option<PathBuf> {
        let champion = population.champion.as_ref()?;
        if champion.generation != population.generation {
            return None;
        }
        let path = self.file(champion.generation);
        if path.exists() {
            return None;
        }
        let inputs = logs::EpisodeInputs {
            genome: champion.genome.clone(),
            scenario: self.scenario.clone(),
            dnf: self.dnf,
            settings: self.settings.clone(),
            seed: self.seed,
        };
        let recorded = logs::record_scenario(&inputs, &path);
        if let Err(e) = &recorded.result {
            eprintln!(
                "warning: the episode of generation {}'s champion ended in an error: {e}",
                champion.generation
            );
        }
        match recorded.recording {
            Ok(_) => Some(path),
            Err(e) => {
                eprintln!(
                    "warning: no recording of generation {}'s champion: {e}",
                    champion.generation
                );
                None
            }
        }
    }
}
