//! The recorder: one MCAP file per episode, written as the episode runs (an
//! [`EpisodeObserver`]): the episode's thread builds the messages, a [`Writer`] thread encodes
//! and writes them. Log times come from the simulation clock and every message's timestamp is
//! its log time. Finishing writes the verdicts, the outcome and the metadata; a recorder
//! dropped on an error path still finishes its file.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use foxglove::messages::log::Level;
use foxglove::messages::{FrameTransforms, JointStates, Log, SceneUpdate};
use nalgebra::Point3;
use robot::description::IIWA14_RG2_URDF;
use robot::{Pose, RobotModel};
use serde_json::json;
use sim::closed_loop::{Episode, EpisodeObserver};
use sim::fitness::ScenarioResult;
use sim::{Scene, SceneError};

use crate::describe;
use crate::error::RecordError;
use crate::inputs::{outcome_json, EpisodeInputs};
use crate::kinematics::{joint_states, joint_values, robot_transforms};
use crate::messages::{FieldBump, FieldState, FieldStimuli, PerceptionState, RobotDescription};
use crate::scene_view;
use crate::time::{nanos, seconds, timestamp};
use crate::topics::{self, attachments};
use crate::writer::{Outgoing, Writer};

/// The version of the recording format (the topics and the message layouts).
pub const FORMAT_VERSION: &str = "1";

/// The foxglove SDK the recordings are written with.
pub const FOXGLOVE_VERSION: &str = "foxglove-sdk-rust/0.30";

/// A frame or the hand that moved less than this since it was last logged is not logged again, m.
const MOVED_M: f64 = 1e-4;
/// A frame that turned less than this since it was last logged is not logged again, rad.
const MOVED_RAD: f64 = 1e-3;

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

/// Records one episode into one MCAP file.
pub struct Recorder {
    path: PathBuf,
    writer: Writer,
    model: RobotModel,
    layout: scenarios::Layout,
    scene_events: usize,
    robot_events: usize,
    fields: Vec<(usize, u32)>,
    started: bool,
    /// Where each frame and the hand were last logged: only what moved is logged again.
    shown: Vec<Option<Pose>>,
    hand_shown: Option<Point3<f64>>,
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
        let path = path.to_path_buf();
        let model = RobotModel::iiwa14_rg2().map_err(|e| RecordError::Inputs {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let writer = Writer::start(file).map_err(|message| RecordError::Write {
            path: path.clone(),
            message,
        })?;
        let mut recorder = Self {
            path,
            writer,
            model,
            layout: inputs.scenario.layout.clone(),
            scene_events: 0,
            robot_events: 0,
            fields: Vec::new(),
            started: false,
            shown: Vec::new(),
            hand_shown: None,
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
                attachments::URDF,
                "application/xml",
                IIWA14_RG2_URDF.to_string(),
            ),
        ];
        for (name, media_type, text) in files {
            recorder.attach(name, media_type, text.into_bytes());
        }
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
        let transforms = robot_transforms(&self.model, scene.robot().base(), &joints, stamp);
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

    fn start(&mut self, episode: &Episode, ns: u64) {
        let scene = episode.scene();
        let stamp = timestamp(ns);
        let description = RobotDescription {
            data: IIWA14_RG2_URDF.to_string(),
        };
        self.send(Outgoing::Description(ns, description));
        let table = SceneUpdate {
            deletions: Vec::new(),
            entities: scene_view::furniture(scene, stamp),
        };
        self.send(Outgoing::Table(ns, table));
        let ids = episode.architecture().field_ids().to_vec();
        self.fields = ids.iter().copied().enumerate().collect();
        self.writer.send(Outgoing::OpenFields(ids));
        self.log_robot(scene, ns);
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
        self.log_moved(scene, ns);
        let robot = &episode.record().robot;
        let new: Vec<_> = robot
            .iter()
            .skip(self.robot_events)
            .map(|e| describe::robot_event(scene, e.t, &e.kind))
            .collect();
        self.robot_events = robot.len();
        for (level, text) in new {
            self.log_event(ns, level, "controller", text);
        }
        self.log_scene_events(scene, ns);
    }

    /// The frames that moved since they were last logged, and the hand if it moved (SceneUpdate
    /// entities stay until replaced, so what rests need not be sent again).
    fn log_moved(&mut self, scene: &Scene, ns: u64) {
        let stamp = timestamp(ns);
        let world = scene.world();
        self.shown.resize(scene.frames().len(), None);
        let mut moved = Vec::new();
        for (k, frame) in scene.frames().iter().enumerate() {
            let pose = frame.pose(world);
            let still = self.shown[k].is_some_and(|last| {
                let d = (last.translation.vector - pose.translation.vector).norm();
                d < MOVED_M && last.rotation.angle_to(&pose.rotation) < MOVED_RAD
            });
            if !still {
                self.shown[k] = Some(pose);
                moved.push(k);
            }
        }
        if !moved.is_empty() {
            let entities = scene_view::frames(scene, stamp)
                .into_iter()
                .enumerate()
                .filter(|(k, _)| moved.contains(k))
                .map(|(_, e)| e)
                .collect();
            let update = SceneUpdate {
                deletions: Vec::new(),
                entities,
            };
            self.send(Outgoing::Objects(ns, update));
        }
        let hand = scene.hand_position();
        if self
            .hand_shown
            .is_none_or(|last| (last - hand).norm() >= MOVED_M)
        {
            self.hand_shown = Some(hand);
            let update = SceneUpdate {
                deletions: Vec::new(),
                entities: vec![scene_view::hand(scene, stamp)],
            };
            self.send(Outgoing::Hand(ns, update));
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
            let metadata = metadata(inputs, result, ns);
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
            self.start(episode, ns);
        }
        self.log_cycle(episode, ns);
        self.watch();
    }
}

/// The `episode` metadata: seed, scenario, fitness, outcome, versions.
fn metadata(
    inputs: &EpisodeInputs,
    result: Result<&ScenarioResult, &SceneError>,
    ns: u64,
) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("seed", inputs.seed.to_string());
    put("scenario", inputs.scenario.name.clone());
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
    m
}
