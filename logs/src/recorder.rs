//! The recorder: one MCAP file per episode, written as the episode runs (an
//! [`EpisodeObserver`]): the episode's thread builds the messages, a [`Writer`] thread encodes
//! and writes them. Log times come from the simulation clock and every message's timestamp is
//! its log time. Finishing writes the verdicts, the outcome and the metadata; a recorder
//! dropped on an error path still finishes its file.
//!
//! The scene topics are written so that the latest message of each, at any instant, is the
//! whole of its part of the scene (what a viewer restores after a seek, or gives a client that
//! connects mid-episode): every `/scene/objects` message holds every frame (and deletes those
//! that fell off), the hand is deleted once it has left the table, `/scene/table` is sent
//! again once a second, and `/scene/fields` draws every field at [`FIELD_VIEW_HZ`].
//!
//! The same messages can feed a live view ([`LiveServer`]), the episode then paced to the
//! wall clock if asked ([`Live::speed`]).

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use foxglove::messages::log::Level;
use foxglove::messages::{FrameTransforms, JointStates, Log, SceneUpdate};
use nalgebra::Point3;
use robot::Pose;
use serde_json::json;
use sim::closed_loop::{Episode, EpisodeObserver};
use sim::fitness::ScenarioResult;
use sim::{FrameState, Scene, SceneError};

use crate::describe;
use crate::error::RecordError;
use crate::inputs::{outcome_json, EpisodeInputs};
use crate::kinematics::{joint_states, joint_values, robot_transforms};
use crate::live::LiveServer;
use crate::messages::{FieldBump, FieldState, FieldStimuli, PerceptionState, RobotDescription};
use crate::scene_view::{self, FieldRow};
use crate::time::{nanos, seconds, timestamp};
use crate::topics::{self, attachments};
use crate::writer::{Outgoing, Writer};

/// The version of the recording format (the topics and the message layouts).
pub const FORMAT_VERSION: &str = "2";

/// The foxglove SDK the recordings are written with.
pub const FOXGLOVE_VERSION: &str = "foxglove-sdk-rust/0.30";

/// A frame or the hand that moved less than this since it was last logged is not logged again, m.
const MOVED_M: f64 = 1e-4;
/// A frame that turned less than this since it was last logged is not logged again, rad.
const MOVED_RAD: f64 = 1e-3;

/// The scene topics are sent again at least this often, ns (1 s): a viewer that clears its
/// scene on a jump, or a client that connects, has it back within a second.
pub const KEYFRAME_NS: u64 = 1_000_000_000;
/// Rate of the `/scene/fields` drawing, Hz (every 4th control cycle at the default 120 Hz; the
/// `/fields/...` topics keep every cycle).
pub const FIELD_VIEW_HZ: f64 = 30.0;

/// A live view fed by a recorder.
#[derive(Debug, Clone)]
pub struct Live {
    /// The server.
    pub server: Arc<LiveServer>,
    /// Simulated seconds per wall-clock second (none: as fast as the episode runs).
    pub speed: Option<f64>,
    /// Set to stop streaming (the episode then runs to its end unpaced and unseen).
    pub cancel: Option<Arc<AtomicBool>>,
}

/// What the hand entity shows.
#[derive(Debug, Clone, Copy, PartialEq)]
enum HandShown {
    Nothing,
    At(Point3<f64>),
    Gone,
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingStats {
    /// The file.
    pub path: PathBuf,
    /// Its size, bytes.
    pub bytes: u64,
    /// Messages logged.
    pub messages: u64,
    /// Simulated time covered, s.
    pub duration_s: f64,
}

impl std::fmt::Display for RecordingStats {
    /// Where the recording is and what it holds, as `neatfield episode` says it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "recorded {} ({:.1} MB, {} messages, {:.2} s)",
            self.path.display(),
            self.bytes as f64 / 1e6,
            self.messages,
            self.duration_s
        )
    }
}

/// Records one episode into one MCAP file.
pub struct Recorder {
    path: PathBuf,
    writer: Writer,
    /// The robot recorded (its model moves `/tf`; its URDF is attached as written).
    robot: std::sync::Arc<robot::Description>,
    /// The URDF `/robot_description` carries: its visual meshes embedded as `data:` URIs.
    display_urdf: std::sync::Arc<str>,
    layout: scenarios::Layout,
    task: &'static dyn sim::Task,
    control: sim::closed_loop::LoopSettings,
    dx: f64,
    scene_events: usize,
    robot_events: usize,
    fields: Vec<(usize, u32)>,
    rows: Vec<FieldRow>,
    started: bool,
    /// Where each frame was last logged (none: not yet, or deleted) and the hand: a scene
    /// message is sent when something moved, and at least once a [`KEYFRAME_NS`].
    shown: Vec<Option<Pose>>,
    dropped: Vec<bool>,
    hand_shown: HandShown,
    last_keyframe: Option<u64>,
    next_field_view: u64,
    live: Option<Live>,
    paced_from: Option<Instant>,
    messages: u64,
    last_ns: u64,
    failed: Option<String>,
}

impl Recorder {
    /// Creates `path` (never overwriting a file) and stores the episode's inputs in it.
    pub fn create(path: &Path, inputs: &EpisodeInputs) -> Result<Self, RecordError> {
        let file = File::create_new(path).map_err(|reason| RecordError::Create {
            path: path.to_path_buf(),
            reason,
        })?;
        Self::from_file(file, path, inputs)
    }

    /// Records into an open, seekable file; `path` names it in messages.
    pub fn from_file(file: File, path: &Path, inputs: &EpisodeInputs) -> Result<Self, RecordError> {
        Self::start(Some((file, path)), None, inputs)
    }

    /// Records into a file, or feeds a live view, or both (a new episode on the live server:
    /// viewers drop the previous one's state).
    pub fn start(
        file: Option<(File, &Path)>,
        live: Option<Live>,
        inputs: &EpisodeInputs,
    ) -> Result<Self, RecordError> {
        let path = file
            .as_ref()
            .map(|(_, p)| p.to_path_buf())
            .unwrap_or_default();
        let robot = robot::robots::resolve(&inputs.settings.scene.robot.model).map_err(|e| {
            RecordError::Inputs {
                path: path.clone(),
                message: e.to_string(),
            }
        })?;
        // What `/robot_description` shows: the URDF with its visual meshes embedded.
        let display_urdf = robot.display_urdf().map_err(|e| RecordError::Inputs {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let urdf_name = robot.profile.urdf.file_name().map_or_else(
            || attachments::URDF.to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        if let Some(live) = &live {
            live.server.new_episode();
        }
        let writer = Writer::start(
            file.map(|(f, _)| f),
            live.as_ref().map(|l| l.server.clone()),
        )
        .map_err(|message| RecordError::Write {
            path: path.clone(),
            message,
        })?;
        let mut recorder = Self {
            path,
            writer,
            robot: robot.clone(),
            display_urdf,
            layout: inputs.scenario.layout.clone(),
            task: inputs.task,
            control: inputs.settings.control.clone(),
            dx: inputs.dnf.dx,
            scene_events: 0,
            robot_events: 0,
            fields: Vec::new(),
            rows: Vec::new(),
            started: false,
            shown: Vec::new(),
            dropped: Vec::new(),
            hand_shown: HandShown::Nothing,
            last_keyframe: None,
            next_field_view: 0,
            live,
            paced_from: None,
            messages: 0,
            last_ns: 0,
            failed: None,
        };
        let pretty = |v: &serde_json::Value| serde_json::to_string_pretty(v).unwrap_or_default();
        let files: [(&str, &str, String); 4] = [
            (
                attachments::GENOME,
                "application/json",
                inputs.genome.to_json_pretty(),
            ),
            (
                attachments::SCENARIO,
                "application/json",
                pretty(&inputs.scenario_json()),
            ),
            (
                attachments::SETTINGS,
                "application/json",
                pretty(&inputs.settings_json()),
            ),
            (
                &urdf_name,
                "application/xml",
                recorder.robot.urdf_text.clone(),
            ),
        ];
        for (name, media_type, text) in files {
            recorder.attach(name, media_type, text.into_bytes());
        }
        // Written first, so that a file cut by a crash still says what episode it holds.
        recorder.writer.send(Outgoing::Metadata(
            topics::METADATA_START.to_string(),
            start_metadata(inputs, robot.name()),
        ));
        Ok(recorder)
    }

    fn attach(&mut self, name: &str, media_type: &str, data: Vec<u8>) {
        self.writer.send(Outgoing::Attach(
            name.to_string(),
            media_type.to_string(),
            data,
            self.last_ns,
        ));
    }

    fn send(&mut self, message: Outgoing) {
        self.writer.send(message);
        self.messages += 1;
    }

    fn recording(&self) -> bool {
        self.failed.is_none()
    }

    fn log_event(&mut self, ns: u64, level: Level, name: &str, message: String) {
        let msg = Log {
            timestamp: Some(timestamp(ns)),
            level: level as i32,
            message,
            name: name.to_string(),
            file: String::new(),
            line: 0,
        };
        self.send(Outgoing::Event(ns, msg));
    }

    /// The robot's frames and joints now.
    fn log_robot(&mut self, scene: &Scene, ns: u64) {
        let stamp = timestamp(ns);
        let joints = joint_values(scene.robot(), scene.world());
        let transforms = robot_transforms(&self.robot.model, scene.robot().base(), &joints, stamp);
        self.send(Outgoing::Tf(ns, FrameTransforms { transforms }));
        let states = JointStates {
            timestamp: Some(stamp),
            joints: joint_states(&joints),
        };
        self.send(Outgoing::Joints(ns, states));
    }

    /// New scene events since the last call, at `ns`.
    fn log_scene_events(&mut self, scene: &Scene, ns: u64) {
        let events = scene.events();
        let new: Vec<_> = events
            .iter()
            .skip(self.scene_events)
            .map(|e| describe::scene_event(scene, e.t, &e.kind))
            .collect();
        self.scene_events = events.len();
        for (level, text) in new {
            self.log_event(ns, level, "scene", text);
        }
    }

    fn begin(&mut self, episode: &Episode, ns: u64) {
        let scene = episode.scene();
        let description = RobotDescription {
            data: self.display_urdf.to_string(),
        };
        self.send(Outgoing::Description(ns, description));
        let ids = episode.architecture().field_ids().to_vec();
        self.fields = ids.iter().copied().enumerate().collect();
        self.rows =
            scene_view::field_rows(scene.settings(), self.task, &self.control, self.dx, &ids);
        self.writer.send(Outgoing::OpenFields(ids));
        self.log_robot(scene, ns);
    }

    /// `/scene/fields`: every field drawn now.
    fn log_field_view(&mut self, episode: &Episode, ns: u64) {
        let stamp = timestamp(ns);
        let arch = episode.architecture();
        let entities = self
            .fields
            .iter()
            .zip(&self.rows)
            .map(|(&(i, _), row)| {
                scene_view::field_entity(
                    row,
                    arch.resting_level(i),
                    arch.activation(i),
                    arch.output(i),
                    stamp,
                )
            })
            .collect();
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        self.send(Outgoing::FieldView(ns, update));
    }

    fn log_cycle(&mut self, episode: &Episode, ns: u64) {
        let scene = episode.scene();
        let stamp = timestamp(ns);
        let arch = episode.architecture();
        let mut stimuli = Vec::with_capacity(self.fields.len());
        for &(i, id) in &self.fields {
            let bumps = arch
                .bumps(i)
                .iter()
                .map(|b| FieldBump {
                    centroid: b.centroid,
                    amplitude: b.amplitude,
                    width: b.width,
                })
                .collect();
            let state = FieldState {
                timestamp: Some(stamp),
                name: topics::field_name(id),
                id,
                h: arch.resting_level(i),
                // `Real` is f64 with the controller's `f64` feature; the log keeps f32.
                #[allow(clippy::unnecessary_cast)]
                u: arch.activation(i).iter().map(|&v| v as f32).collect(),
                #[allow(clippy::unnecessary_cast)]
                output: arch.output(i).iter().map(|&v| v as f32).collect(),
                bumps,
            };
            self.writer.send(Outgoing::Field(i, ns, state));
            let on = arch.stimuli(i);
            stimuli.push(FieldStimuli {
                field: topics::field_name(id),
                positions: on.iter().map(|s| s.position).collect(),
                amplitudes: on.iter().map(|s| s.amplitude).collect(),
                sigmas: on.iter().map(|s| s.sigma).collect(),
            });
        }
        self.messages += self.fields.len() as u64;
        let perception = PerceptionState {
            timestamp: Some(stamp),
            fields: stimuli,
        };
        self.send(Outgoing::Perception(ns, perception));
        self.send(Outgoing::Decision(ns, describe::decision(episode, stamp)));
        if ns >= self.next_field_view {
            self.log_field_view(episode, ns);
            let period = (1e9 / FIELD_VIEW_HZ).round() as u64;
            // The next drawing is due a period after this one's due time, less a little so
            // that a control period that divides it exactly lands on it.
            self.next_field_view = (self.next_field_view + period).max(ns + period / 2);
        }
        self.log_scene(scene, ns);
        let robot = &episode.record().robot;
        let new: Vec<_> = robot
            .iter()
            .skip(self.robot_events)
            .map(|e| describe::robot_event(self.task, scene, e.t, &e.kind))
            .collect();
        self.robot_events = robot.len();
        for (level, text) in new {
            self.log_event(ns, level, "controller", text);
        }
        self.log_scene_events(scene, ns);
    }

    /// The scene topics: `/scene/objects` (every frame) when a frame moved or fell off,
    /// `/scene/hand` when the hand moved, came or left, and all of them with `/scene/table` at
    /// least once a [`KEYFRAME_NS`].
    fn log_scene(&mut self, scene: &Scene, ns: u64) {
        let stamp = timestamp(ns);
        let keyframe = self
            .last_keyframe
            .is_none_or(|k| ns >= k.saturating_add(KEYFRAME_NS));
        if keyframe {
            self.last_keyframe = Some(ns);
            let table = SceneUpdate {
                deletions: Vec::new(),
                entities: scene_view::furniture(self.task, scene, stamp),
            };
            self.send(Outgoing::Table(ns, table));
        }
        let world = scene.world();
        let n = scene.frames().len();
        self.shown.resize(n, None);
        self.dropped.resize(n, false);
        let mut changed = keyframe;
        for (k, frame) in scene.frames().iter().enumerate() {
            let dropped = scene.frame_states()[k] == FrameState::Dropped;
            let pose = frame.pose(world);
            let still = self.shown[k].is_some_and(|last| {
                let d = (last.translation.vector - pose.translation.vector).norm();
                d < MOVED_M && last.rotation.angle_to(&pose.rotation) < MOVED_RAD
            });
            changed |= dropped != self.dropped[k] || (!dropped && !still);
        }
        if changed {
            let mut update = SceneUpdate::default();
            for (k, e) in scene_view::frames(self.task, scene, stamp)
                .into_iter()
                .enumerate()
            {
                self.dropped[k] = scene.frame_states()[k] == FrameState::Dropped;
                if self.dropped[k] {
                    self.shown[k] = None;
                    update
                        .deletions
                        .push(scene_view::deletion(&scene_view::frame_id(k), stamp));
                } else {
                    self.shown[k] = Some(scene.frames()[k].pose(world));
                    update.entities.push(e);
                }
            }
            self.send(Outgoing::Objects(ns, update));
        }
        let hand = scene_view::hand_in_workspace(scene).then(|| scene.hand_position());
        let send = match (hand, self.hand_shown) {
            (Some(p), HandShown::At(last)) => keyframe || (last - p).norm() >= MOVED_M,
            (Some(_), _) => true,
            (None, HandShown::Gone) => keyframe,
            (None, _) => true,
        };
        if send {
            let update = match hand {
                Some(p) => {
                    self.hand_shown = HandShown::At(p);
                    SceneUpdate {
                        deletions: Vec::new(),
                        entities: vec![scene_view::hand(scene, stamp)],
                    }
                }
                None => {
                    self.hand_shown = HandShown::Gone;
                    SceneUpdate {
                        deletions: vec![scene_view::deletion(scene_view::HAND_ID, stamp)],
                        entities: Vec::new(),
                    }
                }
            };
            self.send(Outgoing::Hand(ns, update));
        }
    }

    /// Live and paced: waits until the wall clock has caught up with the simulation.
    fn pace(&mut self, ns: u64) {
        let Some(live) = &self.live else {
            return;
        };
        if live
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            self.failed = Some("the live view moved on to a newer episode".to_string());
            return;
        }
        self.writer.flush();
        let Some(speed) = live.speed.filter(|s| s.is_finite() && *s > 0.0) else {
            return;
        };
        let from = *self.paced_from.get_or_insert_with(Instant::now);
        let due = from + Duration::from_secs_f64(seconds(ns) / speed);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
    }

    /// Stops recording after a write error (the episode goes on).
    fn watch(&mut self) {
        if self.failed.is_none() {
            self.failed = self.writer.error();
        }
    }

    /// Ends the recording: the oracle's verdicts and the outcome (or the error the episode
    /// ended with) and the `episode` metadata, then the file's summary; returns what it holds.
    pub fn finish(
        mut self,
        inputs: &EpisodeInputs,
        result: Result<&ScenarioResult, &SceneError>,
    ) -> Result<RecordingStats, RecordError> {
        self.watch();
        if self.recording() {
            let ns = self.last_ns;
            match result {
                Ok(r) => {
                    for response in &r.judgement.responses {
                        let (level, text) = describe::verdict(&self.layout, response);
                        self.log_event(ns, level, "oracle", text);
                    }
                    let (level, text) = describe::outcome(r, ns);
                    self.log_event(ns, level, "oracle", text);
                    let outcome =
                        serde_json::to_string_pretty(&outcome_json(r)).unwrap_or_default();
                    self.attach(
                        attachments::OUTCOME,
                        "application/json",
                        outcome.into_bytes(),
                    );
                }
                Err(e) => self.log_event(
                    ns,
                    Level::Error,
                    "episode",
                    format!("episode ended with an error: {e}"),
                ),
            }
            let metadata = metadata(inputs, result, ns, self.robot.name());
            self.writer.send(Outgoing::Metadata(
                topics::METADATA_EPISODE.to_string(),
                metadata,
            ));
        }
        let closed = self.writer.close();
        match (self.failed.take(), closed) {
            (Some(message), _) | (None, Err(message)) => Err(RecordError::Write {
                path: self.path.clone(),
                message,
            }),
            (None, Ok(bytes)) => Ok(RecordingStats {
                path: self.path.clone(),
                bytes,
                messages: self.messages,
                duration_s: seconds(self.last_ns),
            }),
        }
    }
}

impl EpisodeObserver for Recorder {
    fn physics_step(&mut self, scene: &Scene) {
        if !self.recording() {
            return;
        }
        let ns = nanos(scene.time()).max(self.last_ns);
        self.last_ns = ns;
        self.log_robot(scene, ns);
        self.log_scene_events(scene, ns);
    }

    fn control_cycle(&mut self, episode: &Episode) {
        if !self.recording() {
            return;
        }
        let ns = nanos(episode.scene().time()).max(self.last_ns);
        self.last_ns = ns;
        if !self.started {
            self.started = true;
            self.begin(episode, ns);
        }
        self.log_cycle(episode, ns);
        self.watch();
        self.pace(ns);
    }
}

/// The `episode_start` metadata: what the episode is, known before it runs.
fn start_metadata(inputs: &EpisodeInputs, robot: &str) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("seed", inputs.seed.to_string());
    put("scenario", inputs.scenario.name.clone());
    put("layout", inputs.scenario.layout.to_string());
    put("max_time_s", inputs.settings.control.max_time_s.to_string());
    put("control_hz", inputs.settings.control.control_hz.to_string());
    put("format", FORMAT_VERSION.to_string());
    put("robot", robot.to_string());
    m
}

/// The `episode` metadata: seed, scenario, fitness, outcome, versions.
fn metadata(
    inputs: &EpisodeInputs,
    result: Result<&ScenarioResult, &SceneError>,
    ns: u64,
    robot: &str,
) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("seed", inputs.seed.to_string());
    put("scenario", inputs.scenario.name.clone());
    // Packing's recordings name no task (as before tasks); `packed` counts any task's done frames.
    if inputs.task.name() != sim::DEFAULT_TASK {
        put("task", inputs.task.name().to_string());
    }
    put("layout", inputs.scenario.layout.to_string());
    put("genome_fields", inputs.genome.fields.len().to_string());
    put(
        "genome_couplings",
        inputs.genome.enabled_count().to_string(),
    );
    put("duration_s", format!("{:.3}", seconds(ns)));
    match result {
        Ok(r) => {
            put("fitness", format!("{:.6}", r.fitness.total));
            put("fitness_components", json!(r.fitness).to_string());
            put(
                "packed",
                format!("{}/{}", r.outcome.packed, r.outcome.record.kinds.len()),
            );
            put("responses", r.judgement.responses.len().to_string());
            put("wrong", r.judgement.wrong.to_string());
            // The fluency metrics (docs/fluency.md) as JSON, absent when not measurable.
            if let Some(fluency) = &r.fluency {
                put("fluency", json!(fluency).to_string());
            }
            let outcome = match (&r.outcome.report.failure, r.judgement.wrong) {
                (Some(f), _) => format!("failed: {f}"),
                (None, 0) => "correct".to_string(),
                (None, n) => format!("{n} wrong response(s)"),
            };
            put("outcome", outcome);
        }
        Err(e) => put("outcome", format!("error: {e}")),
    }
    put(
        "versions",
        format!(
            "neatfield {}; format {FORMAT_VERSION}; {FOXGLOVE_VERSION}; {}",
            env!("CARGO_PKG_VERSION"),
            mcap::LIBRARY_IDENTIFIER
        ),
    );
    put("format", FORMAT_VERSION.to_string());
    put("robot", robot.to_string());
    m
}
