//! Episodes with a recording: the same episode as `sim::fitness::run_scenario`, observed as it
//! runs; the episode's result is reported whether or not the file could be written.

use std::fs::File;
use std::path::Path;

use sim::closed_loop::{Episode, EpisodeObserver};
use sim::fitness::{judged, run_scenario, ScenarioResult};
use sim::SceneError;

use crate::error::RecordError;
use crate::inputs::EpisodeInputs;
use crate::recorder::{Live, Recorder, RecordingStats};

/// An episode's result and what became of its recording.
#[derive(Debug)]
pub struct RecordedEpisode {
    /// The episode, judged and scored (as `run_scenario` gives it).
    pub result: Result<ScenarioResult, SceneError>,
    /// The recording.
    pub recording: Result<RecordingStats, RecordError>,
}

/// Runs the inputs' episode with `observer` watching every physics step and control cycle.
pub fn run_observed(
    inputs: &EpisodeInputs,
    observer: &mut dyn EpisodeObserver,
) -> Result<ScenarioResult, SceneError> {
    let outcome = new_episode(inputs)?.run_observed(observer)?;
    Ok(judged(
        inputs.task,
        &inputs.scenario.name,
        outcome,
        &inputs.settings,
    ))
}

/// Runs the inputs' episode without a recording (`run_scenario`).
pub fn run_plain(inputs: &EpisodeInputs) -> Result<ScenarioResult, SceneError> {
    run_scenario(
        inputs.task,
        &inputs.genome.architecture(),
        &inputs.dnf,
        &inputs.scenario,
        &inputs.settings,
        inputs.seed,
    )
}

fn new_episode(inputs: &EpisodeInputs) -> Result<Episode<'static>, SceneError> {
    let s = &inputs.settings;
    Episode::new(
        inputs.task,
        &inputs.genome.architecture(),
        &inputs.dnf,
        &inputs.scenario.layout,
        inputs.scenario.script.clone(),
        s.scene.clone(),
        s.control.clone(),
        inputs.seed,
    )
}

/// Runs the episode recording it to `path` (a new file); if the file cannot be created the
/// episode still runs, unrecorded.
pub fn record_scenario(inputs: &EpisodeInputs, path: &Path) -> RecordedEpisode {
    match Recorder::create(path, inputs) {
        Ok(recorder) => run_recorded(inputs, recorder),
        Err(e) => RecordedEpisode {
            result: run_plain(inputs),
            recording: Err(e),
        },
    }
}

/// Runs the episode recording it into an open file (`path` names it in messages).
pub fn record_scenario_to_file(inputs: &EpisodeInputs, file: File, path: &Path) -> RecordedEpisode {
    match Recorder::from_file(file, path, inputs) {
        Ok(recorder) => run_recorded(inputs, recorder),
        Err(e) => RecordedEpisode {
            result: run_plain(inputs),
            recording: Err(e),
        },
    }
}

/// Runs the episode into `recorder` and closes it, whatever the episode's end.
pub fn run_recorded(inputs: &EpisodeInputs, mut recorder: Recorder) -> RecordedEpisode {
    let result = run_observed(inputs, &mut recorder);
    let recording = recorder.finish(inputs, result.as_ref());
    RecordedEpisode { result, recording }
}

/// Runs the episode feeding a live view, recording it to `record` too if given (a new file).
/// Without a file, `recording` holds what was streamed (no path, no bytes).
pub fn run_live(inputs: &EpisodeInputs, live: Live, record: Option<&Path>) -> RecordedEpisode {
    let file = match record {
        Some(path) => match File::create_new(path) {
            Ok(file) => Some((file, path)),
            Err(reason) => {
                return RecordedEpisode {
                    result: run_plain(inputs),
                    recording: Err(RecordError::Create {
                        path: path.to_path_buf(),
                        reason,
                    }),
                }
            }
        },
        None => None,
    };
    run_live_into(inputs, Some(live), file)
}

/// Runs the episode feeding a live view if given, recording it into an open file too if given
/// (`path` names it in messages).
pub fn run_live_into(
    inputs: &EpisodeInputs,
    live: Option<Live>,
    file: Option<(File, &Path)>,
) -> RecordedEpisode {
    match Recorder::start(file, live, inputs) {
        Ok(recorder) => run_recorded(inputs, recorder),
        Err(e) => RecordedEpisode {
            result: run_plain(inputs),
            recording: Err(e),
        },
    }
}
