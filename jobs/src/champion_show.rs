//! A run's new champions shown while it goes on: each recorded into the run folder
//! (`--record-champion`), streamed to a live view (`--live`), or both, in the episodes of the
//! run's own settings and on one scenario. Showing never changes the run.

use std::path::PathBuf;
use std::sync::Arc;

use evolution::neat::population::Population;
use logs::champions::{ChampionRecorder, ChampionStreamer};
use logs::LiveServer;

use crate::embodied_settings::shown_settings;
use crate::{JobsError, RunSetup};

/// What shows a run's champions.
pub struct ChampionShow {
    recorder: Option<ChampionRecorder>,
    streamer: Option<ChampionStreamer>,
}

impl ChampionShow {
    /// Shows `setup`'s champions on `scenario` (a name or file of the run's task; `None`: the
    /// task's shown scenario): recorded if `record`, streamed if `live` is given.
    pub fn new(
        setup: &RunSetup,
        record: bool,
        scenario: Option<&str>,
        live: Option<Arc<LiveServer>>,
    ) -> Result<Self, JobsError> {
        let task = tasks::named(setup.info.task.as_deref())?;
        let shown = shown_settings(task, &setup.folder, setup.info.fitness)?;
        let name = scenario.unwrap_or_else(|| task.shown_scenario());
        let resolve = || {
            task.resolve_scenario(name)
                .map_err(|source| JobsError::ShownScenario {
                    name: name.to_string(),
                    source,
                })
        };
        let recorder = match record {
            true => Some(ChampionRecorder::new(
                task,
                resolve()?,
                setup.folder.dir(),
                setup.info.settings,
                shown.clone(),
                setup.info.seed,
            )?),
            false => None,
        };
        let streamer = match live {
            Some(server) => Some(ChampionStreamer::new(
                task,
                resolve()?,
                server,
                setup.info.settings,
                shown,
                setup.info.seed,
            )),
            None => None,
        };
        Ok(Self { recorder, streamer })
    }

    /// After a generation: streams and records its champion if it is new; returns the file
    /// recorded.
    pub fn after_generation(&mut self, population: &Population) -> Option<PathBuf> {
        if let Some(streamer) = self.streamer.as_mut() {
            streamer.after_generation(population);
        }
        self.recorder
            .as_ref()
            .and_then(|r| r.after_generation(population))
    }

    /// The run is over: the live view stops.
    pub fn finish(&mut self) {
        if let Some(streamer) = self.streamer.as_mut() {
            streamer.finish();
        }
    }
}
