//! A run's new champions shown: one recorded closed-loop episode of every new best genome, so a
//! run's progress can be watched in Foxglove. Recording never changes the run: the episode is
//! run after the generation's checkpoint, and a recording that fails is a warning. The same
//! episode can be streamed to a live view at real time instead, on a thread of its own while
//! the run goes on (a newer champion's episode replaces one still streaming).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use controller::DnfSettings;
use evolution::neat::population::{Champion, Population};
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;

use crate::{record_scenario, EpisodeInputs, Live, LiveServer};

/// Folder of the champions' recordings inside a run folder.
pub const CHAMPIONS_DIR: &str = "champions";

/// The folder of the champions' recordings could not be made.
#[derive(Debug, thiserror::Error)]
#[error("cannot create {}", path.display())]
pub struct ChampionsDirError {
    /// The folder.
    pub path: PathBuf,
    /// What the system said.
    #[source]
    pub source: std::io::Error,
}

/// The episode a run's new champions are shown on: a scenario with the run's field and episode
/// settings and its seed as the episode's seed.
struct ChampionEpisode {
    task: &'static dyn sim::Task,
    scenario: Scenario,
    dnf: DnfSettings,
    settings: EmbodiedSettings,
    seed: u64,
}

impl ChampionEpisode {
    /// The champion this generation found (a new best genome), if it found one.
    fn new_champion(population: &Population) -> Option<&Champion> {
        population
            .champion
            .as_ref()
            .filter(|c| c.generation == population.generation)
    }

    /// The episode of `champion`.
    fn inputs(&self, champion: &Champion) -> EpisodeInputs {
        EpisodeInputs {
            task: self.task,
            genome: champion.genome.clone(),
            scenario: self.scenario.clone(),
            dnf: self.dnf,
            settings: self.settings.clone(),
            seed: self.seed,
        }
    }
}

/// Records an episode of each new champion of a run.
pub struct ChampionRecorder {
    episode: ChampionEpisode,
    dir: PathBuf,
}

impl ChampionRecorder {
    /// Records `scenario` into `run_dir/champions/`, with the run's field settings and its
    /// seed as the episode's seed.
    pub fn new(
        task: &'static dyn sim::Task,
        scenario: Scenario,
        run_dir: &Path,
        dnf: DnfSettings,
        settings: EmbodiedSettings,
        seed: u64,
    ) -> Result<Self, ChampionsDirError> {
        let episode = ChampionEpisode {
            task,
            scenario,
            dnf,
            settings,
            seed,
        };
        let dir = run_dir.join(CHAMPIONS_DIR);
        std::fs::create_dir_all(&dir).map_err(|source| ChampionsDirError {
            path: dir.clone(),
            source,
        })?;
        Ok(Self { episode, dir })
    }

    /// The file of the champion found in `generation`.
    pub fn file(&self, generation: usize) -> PathBuf {
        self.dir.join(format!("gen-{generation:04}.mcap"))
    }

    /// Records the population's champion if this generation found it (a new best genome) and
    /// it has no recording yet (a resumed run does not record a champion twice). Returns the
    /// file written.
    pub fn after_generation(&self, population: &Population) -> Option<PathBuf> {
        let champion = ChampionEpisode::new_champion(population)?;
        let path = self.file(champion.generation);
        if path.exists() {
            return None;
        }
        let recorded = record_scenario(&self.episode.inputs(champion), &path);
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

/// Streams an episode of each new champion of a run to a live view.
pub struct ChampionStreamer {
    server: Arc<LiveServer>,
    episode: ChampionEpisode,
    streaming: Option<(JoinHandle<()>, Arc<AtomicBool>)>,
}

impl ChampionStreamer {
    /// Streams `scenario` with the run's field settings and seed.
    pub fn new(
        task: &'static dyn sim::Task,
        scenario: Scenario,
        server: Arc<LiveServer>,
        dnf: DnfSettings,
        settings: EmbodiedSettings,
        seed: u64,
    ) -> Self {
        Self {
            server,
            episode: ChampionEpisode {
                task,
                scenario,
                dnf,
                settings,
                seed,
            },
            streaming: None,
        }
    }

    /// Starts streaming the champion's episode if this generation found it; returns whether.
    pub fn after_generation(&mut self, population: &Population) -> bool {
        let Some(champion) = ChampionEpisode::new_champion(population) else {
            return false;
        };
        self.stop();
        let inputs = self.episode.inputs(champion);
        let cancel = Arc::new(AtomicBool::new(false));
        let live = Live {
            server: self.server.clone(),
            speed: Some(1.0),
            cancel: Some(cancel.clone()),
        };
        let generation = champion.generation;
        let thread = std::thread::Builder::new()
            .name("live-champion".to_string())
            .spawn(move || {
                let run = crate::episode::run_live(&inputs, live, None);
                if let Err(e) = run.result {
                    eprintln!(
                        "warning: the streamed episode of generation {generation}'s champion ended in an error: {e}"
                    );
                }
            });
        match thread {
            Ok(thread) => {
                self.streaming = Some((thread, cancel));
                true
            }
            Err(e) => {
                eprintln!("warning: cannot stream generation {generation}'s champion: {e}");
                false
            }
        }
    }

    /// Stops the episode streaming now, if any.
    fn stop(&mut self) {
        if let Some((thread, cancel)) = self.streaming.take() {
            cancel.store(true, Ordering::Relaxed);
            let _ = thread.join();
        }
    }

    /// The run is over: stops streaming and the server.
    pub fn finish(&mut self) {
        self.stop();
        self.server.stop();
    }
}
