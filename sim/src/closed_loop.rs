//! Closed-loop episodes: each control cycle the camera's percept becomes stimuli on the task's
//! input fields, the architecture takes one Euler step, and the task's read-out of its output
//! fields drives the robot's skills as on the real robot: a target -> the frame nearest it ->
//! pick, then what the task says (packing: place a small frame, carry a large one with the
//! human); no target -> an action not yet at its grasp is withdrawn and the arm goes home. The
//! physics steps in between.

use std::time::Instant;

use controller::{Architecture, ArchitectureSpec, DnfSettings};
use human_model::{HandPhase, Script};
use robot::{Skill, SkillStatus};
use scenarios::oracle::{EpisodeRecord, Packer, Packing, RobotEvent, RobotEventKind, Sample};
use scenarios::Layout;
use serde::{Deserialize, Serialize};

use crate::error::SceneError;
use crate::perception::{Perception, PerceptionSettings};
use crate::scene::{FrameState, Scene};
use crate::scripted::{report, SceneReport};
use crate::settings::{PhysicsSettings, SceneSettings};
use crate::task::{Target, Task};

/// Mixed into the episode's seed for the camera's generator, so its jitter and drops are not
/// drawn from the same stream as the architecture's noise.
const PERCEPTION_SEED_SALT: u64 = 0x5eed_cafe;

/// Slack on the hold time, s: a hold of exactly `target_hold_s` counts despite the clock's
/// rounding (time is steps times the physics step).
const HOLD_SLACK_S: f64 = 1e-9;

/// Which field of the architecture plays which part of the packing task (docs/method.md, Task 2:
/// nf1 small, nf2 large, nf3 hand, nf4 output); other tasks number their ports from 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldRoles {
    /// Field id of small frames.
    pub small: u32,
    /// Field id of large frames.
    pub large: u32,
    /// Field id of the hand.
    pub hand: u32,
    /// Field id of the robot's action.
    pub output: u32,
}

impl Default for FieldRoles {
    fn default() -> Self {
        Self {
            small: 1,
            large: 2,
            hand: 3,
            output: 4,
        }
    }
}

/// Settings of the closed loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    /// Control cycles per simulated second (one Euler step each); a whole number of physics
    /// steps runs per cycle.
    pub control_hz: f64,
    /// Largest distance from the target to the frame it selects, cm (the robot's 3 cm).
    pub target_tolerance_cm: f64,
    /// A target that moves less than this is the same target, cm (the robot's 1 cm).
    pub min_target_change_cm: f64,
    /// How long a new read-out (a target, another target, or none) must hold before the robot
    /// acts on it, s: a bump that flickers for a cycle or two is not a change of mind.
    pub target_hold_s: f64,
    /// How long a frame the robot failed to pick (unreachable where it now lies, say) is left
    /// alone, s: retrying at every cycle would only repeat the failure.
    pub failed_pick_cooldown_s: f64,
    /// Longest simulated episode, s.
    pub max_time_s: f64,
    /// Simulated time after everything has come to an end, s.
    pub settle_s: f64,
    /// Which field is which (the packing task's).
    pub fields: FieldRoles,
    /// The camera.
    pub perception: PerceptionSettings,
}

impl LoopSettings {
    /// Every problem of the settings, with the scene's physics: the camera's, the control rate
    /// and the episode's length (see [`crate::settings::MAX_EPISODE_S`]).
    pub fn problems(&self, physics: &PhysicsSettings) -> Vec<String> {
        let mut problems = self.perception.problems();
        if !(self.control_hz.is_finite() && self.control_hz > 0.0) {
            problems.push(format!(
                "control_hz must be positive, not {}",
                self.control_hz
            ));
            return problems;
        }
        problems.extend(physics.episode_problems(
            "control.max_time_s",
            self.max_time_s,
            self.physics_per_cycle(physics),
        ));
        problems
    }

    /// Physics steps per control cycle: a whole number, at least 1.
    fn physics_per_cycle(&self, physics: &PhysicsSettings) -> f64 {
        let physics_hz = 1.0 / physics.dt_s;
        (physics_hz / self.control_hz).round().max(1.0)
    }
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            control_hz: 120.0,
            target_tolerance_cm: 3.0,
            min_target_change_cm: 1.0,
            target_hold_s: 0.1,
            failed_pick_cooldown_s: 3.0,
            max_time_s: 60.0,
            settle_s: 1.0,
            fields: FieldRoles::default(),
            perception: PerceptionSettings::default(),
        }
    }
}

/// What the robot is doing on behalf of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Intent {
    /// Nothing (at home or going there).
    Idle,
    /// Going for frame k, not yet holding it.
    Approaching(usize),
    /// Holding frame k, to take it to container d (or carry it with the human); not abandoned.
    Committed(usize, usize),
    /// Backing off after abandoning frame k.
    Withdrawing,
}

/// A closed-loop episode and everything it records.
pub struct Episode<'t> {
    task: &'t dyn Task,
    scene: Scene,
    arch: Architecture,
    perception: Perception,
    settings: LoopSettings,
    /// The architecture's index of each input port's field.
    inputs: Vec<usize>,
    /// ... and of each output port's.
    outputs: Vec<usize>,
    intent: Intent,
    target: Option<Target>,
    /// The frame and destination the read-out has pointed at since `since` (not yet acted on if
    /// recent).
    candidate: Option<(usize, usize)>,
    since: f64,
    /// The read-out the robot acts on: `candidate` once it has held long enough.
    settled: Option<(usize, usize)>,
    /// When each frame's last failed pick happened, s.
    failed_at: Vec<f64>,
    record: EpisodeRecord,
    carriers: Vec<Option<Packer>>,
    physics_per_cycle: usize,
}

/// The outcome of an episode: the oracle's record and the scene's report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeOutcome {
    /// What the oracle judges.
    pub record: EpisodeRecord,
    /// What happened in the scene.
    pub report: SceneReport,
    /// Frames done (packing: packed), as the task counts them.
    pub packed: usize,
    /// Simulated time when the last frame was done, s (None if some were not).
    pub finished_at: Option<f64>,
}

impl<'t> Episode<'t> {
    /// Sets up an episode of `task`: the scene for `layout` with the hand following `script`,
    /// and the architecture at rest with its noise seeded from `seed`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        task: &'t dyn Task,
        spec: &ArchitectureSpec,
        dnf: &DnfSettings,
        layout: &Layout,
        script: Script,
        scene_settings: SceneSettings,
        settings: LoopSettings,
        seed: u64,
    ) -> Result<Self, SceneError> {
        let problems = settings.problems(&scene_settings.physics);
        if !problems.is_empty() {
            return Err(SceneError::Settings {
                origin: "loop settings".to_string(),
                message: problems.join("; "),
            });
        }
        let physics_per_cycle = settings.physics_per_cycle(&scene_settings.physics) as usize;
        let arch = Architecture::new(spec, *dnf, seed)?;
        let mut fields = Vec::new();
        for id in task.port_fields(&settings) {
            fields.push(
                arch.field_index(id)
                    .map_err(|source| SceneError::MissingField { id, source })?,
            );
        }
        let outputs = fields.split_off(task.inputs().len().min(fields.len()));
        let furnishing = task.furnishing(&scene_settings);
        let scene = Scene::new(layout, script, scene_settings, furnishing)?;
        let record = EpisodeRecord {
            kinds: layout.objects.iter().map(|o| o.kind).collect(),
            positions_cm: layout.objects.iter().map(|o| o.p).collect(),
            samples: Vec::new(),
            robot: Vec::new(),
            packed: Vec::new(),
        };
        let perception = Perception::new(settings.perception.clone(), seed ^ PERCEPTION_SEED_SALT);
        Ok(Self {
            carriers: vec![None; layout.objects.len()],
            task,
            scene,
            arch,
            perception,
            settings,
            inputs: fields,
            outputs,
            intent: Intent::Idle,
            target: None,
            candidate: None,
            since: 0.0,
            settled: None,
            failed_at: vec![f64::NEG_INFINITY; layout.objects.len()],
            record,
            physics_per_cycle,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.arch
    }

    /// The output fields' current target, cm.
    pub fn target(&self) -> Option<f64> {
        self.target.map(|t| t.p_cm)
    }

    /// The task.
    pub fn task(&self) -> &'t dyn Task {
        self.task
    }

    /// One control cycle: sense, one Euler step, read out, act, then the physics steps.
    pub fn cycle(&mut self) -> Result<(), SceneError> {
        self.cycle_observed(&mut NoObserver)
    }

    /// The task's read-out of the output fields' bumps.
    fn read_out(&mut self) {
        let bumps: Vec<_> = self.outputs.iter().map(|&f| self.arch.bumps(f)).collect();
        self.target = self
            .task
            .read_out(&bumps, self.target, self.settings.min_target_change_cm);
    }

    /// The frame on the table nearest the target, within the tolerance, and its destination.
    fn target_frame(&self) -> Option<(usize, usize)> {
        let Target {
            p_cm: p,
            destination,
        } = self.target?;
        let lifted = self.perception.settings().lifted_m;
        let now = self.scene.time();
        (0..self.scene.frames().len())
            .filter(|&k| Perception::on_table(&self.scene, k, lifted))
            .filter(|&k| now - self.failed_at[k] >= self.settings.failed_pick_cooldown_s)
            .map(|k| (k, (self.scene.frame_cm(k) - p).abs()))
            .filter(|(_, d)| *d <= self.settings.target_tolerance_cm)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| (k, destination))
    }

    fn event(&mut self, kind: RobotEventKind) {
        self.record.robot.push(RobotEvent {
            t: self.scene.time(),
            kind,
        });
    }

    fn approach(&mut self, k: usize) {
        self.scene.command(Skill::Pick(k));
        self.event(RobotEventKind::Approach { object: k });
        self.intent = Intent::Approaching(k);
    }

    /// The read-out frame and destination, once they have held for the hold time.
    fn settled_target(&mut self) -> Option<(usize, usize)> {
        let now = self.scene.time();
        let raw = self.target_frame();
        if raw != self.candidate {
            self.candidate = raw;
            self.since = now;
        }
        if now - self.since >= self.settings.target_hold_s - HOLD_SLACK_S {
            self.settled = self.candidate;
        }
        self.settled
    }

    /// The robot's side of the read-out, as on the real robot.
    fn act(&mut self) {
        let settled = self.settled_target();
        let target = settled.map(|(k, _)| k);
        let status = self.scene.robot().status().clone();
        let held = self.scene.robot().held();
        match self.intent {
            Intent::Idle | Intent::Withdrawing => {
                if let Some(k) = target {
                    self.approach(k);
                } else if self.intent == Intent::Withdrawing && status == SkillStatus::Done {
                    self.intent = Intent::Idle;
                }
            }
            Intent::Approaching(k) => {
                let body = self.scene.frames()[k].body;
                if held == Some(body) {
                    self.event(RobotEventKind::Grasp { object: k });
                    // The destination is the read-out's at the grasp, and holds to the drop.
                    let destination = settled.filter(|&(j, _)| j == k).map_or_else(
                        || {
                            self.scene
                                .furnishing()
                                .container_for(self.scene.frames()[k].kind)
                        },
                        |(_, d)| d,
                    );
                    self.intent = Intent::Committed(k, destination);
                    return;
                }
                match (target, &status) {
                    (_, SkillStatus::Failed(_)) => {
                        self.failed_at[k] = self.scene.time();
                        // The read-out held on k must not outlive the failure: it would
                        // send the robot straight back to a pick it cannot do.
                        if self.settled.is_some_and(|(j, _)| j == k) {
                            self.settled = None;
                        }
                        self.scene.command(Skill::Withdraw);
                        self.event(RobotEventKind::Withdraw { object: k });
                        self.intent = Intent::Withdrawing;
                    }
                    (Some(j), _) if j == k => {}
                    (Some(j), _) => {
                        // A change of mind: abandoning k is a withdrawal from it.
                        self.event(RobotEventKind::Withdraw { object: k });
                        self.approach(j);
                    }
                    (None, _) => {
                        self.scene.command(Skill::Withdraw);
                        self.event(RobotEventKind::Withdraw { object: k });
                        self.intent = Intent::Withdrawing;
                    }
                }
            }
            Intent::Committed(k, destination) => {
                let kind = self.scene.frames()[k].kind;
                match (self.scene.robot().skill().cloned(), &status) {
                    (Some(Skill::Pick(_)), SkillStatus::Done) => {
                        let next = self.task.after_pick(k, kind, destination);
                        self.scene.command(next);
                    }
                    (Some(Skill::Place { .. } | Skill::HoldWith(_)), SkillStatus::Done)
                    | (_, SkillStatus::Failed(_)) => {
                        self.intent = Intent::Idle;
                        match target {
                            Some(j) => self.approach(j),
                            None => self.scene.command(Skill::Home),
                        }
                    }
                    _ => {}
                }
            }
        }
    }

    /// Notes who carried each frame and records it when it comes to rest in the container.
    fn track_packing(&mut self) {
        for k in 0..self.carriers.len() {
            let by = match self.scene.frame_states()[k] {
                FrameState::HeldByRobot => Some(Packer::Robot),
                FrameState::HeldByHand => Some(Packer::Human),
                FrameState::HeldByBoth => Some(Packer::Both),
                _ => None,
            };
            // Both carriers win over one: a joint carry ends with one side letting go first.
            match (by, self.carriers[k]) {
                (Some(_), Some(Packer::Both)) => {}
                (Some(by), _) => self.carriers[k] = Some(by),
                _ => {}
            }
            let packed = self.scene.frame_states()[k] == FrameState::InContainer;
            let recorded = self.record.packed.iter().any(|p| p.object == k);
            if packed && !recorded {
                self.record.packed.push(Packing {
                    t: self.scene.time(),
                    object: k,
                    by: self.carriers[k].unwrap_or(Packer::Human),
                    container: self.scene.container_of(k).unwrap_or(0),
                });
            }
        }
    }

    fn sample(&mut self) {
        let lifted = self.perception.settings().lifted_m;
        let available = (0..self.scene.frames().len())
            .map(|k| Perception::on_table(&self.scene, k, lifted))
            .collect();
        // The human's target counts while the hand is over the workspace and on the section,
        // where the camera sees it: before that no partner could tell what the human is
        // reaching for (a hand still crossing from the container has not yet claimed the frame
        // it is heading to).
        let hand_cm = self.perception.observe(&self.scene).hand;
        let frame_cm = (0..self.scene.frames().len())
            .map(|k| self.scene.frame_cm(k))
            .collect();
        self.record.samples.push(Sample {
            t: self.scene.time(),
            human_target: self.scene.hand().target().filter(|_| hand_cm.is_some()),
            available,
            robot_busy: matches!(self.intent, Intent::Approaching(_) | Intent::Committed(..)),
            human_active: matches!(
                self.scene.hand().phase(),
                HandPhase::Reaching { .. }
                    | HandPhase::Grasping { .. }
                    | HandPhase::Carrying { .. }
                    | HandPhase::Rising
            ),
            hand_cm,
            frame_cm,
        });
    }

    /// Whether the episode has nothing left to happen: every frame packed or fallen, the hand's
    /// script over and the robot idle.
    fn is_over(&self) -> bool {
        let frames_done = self
            .scene
            .frame_states()
            .iter()
            .all(|s| matches!(s, FrameState::InContainer | FrameState::Dropped));
        let robot_idle = !matches!(self.scene.robot().status(), SkillStatus::Running(_));
        frames_done && self.scene.hand().is_finished() && robot_idle
    }

    /// Runs the episode to its end (or the time limit, or a blow-up).
    pub fn run(self) -> Result<EpisodeOutcome, SceneError> {
        self.run_observed(&mut NoObserver)
    }

    /// The settings of the closed loop.
    pub fn loop_settings(&self) -> &LoopSettings {
        &self.settings
    }

    /// What the oracle will judge, as recorded so far.
    pub fn record(&self) -> &EpisodeRecord {
        &self.record
    }

    /// What the robot is doing for the controller: "idle", "approaching", "committed" or
    /// "withdrawing", with the frame it concerns.
    pub fn intent(&self) -> (&'static str, Option<usize>) {
        match self.intent {
            Intent::Idle => ("idle", None),
            Intent::Approaching(k) => ("approaching", Some(k)),
            Intent::Committed(k, _) => ("committed", Some(k)),
            Intent::Withdrawing => ("withdrawing", None),
        }
    }

    /// The frame the read-out selects once it has held long enough (what the robot acts on).
    pub fn selected_frame(&self) -> Option<usize> {
        self.settled.map(|(k, _)| k)
    }

    /// [`Episode::cycle`] with `observer` told of every physics step (a recorder): the one
    /// cycle, so an observed episode is the episode `run` gives.
    pub fn cycle_observed(&mut self, observer: &mut dyn EpisodeObserver) -> Result<(), SceneError> {
        let percept = self.perception.sense(&self.scene);
        let stimuli = self.task.stimuli(
            &percept,
            self.perception.settings(),
            &self.scene.settings().section,
        );
        for (field, stimuli) in self.inputs.iter().zip(stimuli.iter()) {
            self.arch.set_stimuli(*field, stimuli)?;
        }
        self.arch.run(1);
        self.read_out();
        self.act();
        for _ in 0..self.physics_per_cycle {
            self.scene.step();
            self.track_packing();
            observer.physics_step(&self.scene);
        }
        self.sample();
        Ok(())
    }

    /// [`Episode::run`] with `observer` told of every physics step and every control cycle:
    /// the one loop and end condition, so the outcome is the one `run` gives.
    pub fn run_observed(
        mut self,
        observer: &mut dyn EpisodeObserver,
    ) -> Result<EpisodeOutcome, SceneError> {
        let start = Instant::now();
        let mut over_since: Option<f64> = None;
        observer.control_cycle(&self);
        while self.scene.time() < self.settings.max_time_s && self.scene.failure().is_none() {
            self.cycle_observed(observer)?;
            observer.control_cycle(&self);
            if self.is_over() {
                let since = *over_since.get_or_insert(self.scene.time());
                if self.scene.time() - since >= self.settings.settle_s {
                    break;
                }
            } else {
                over_since = None;
            }
        }
        let report = report(&self.scene, None, start.elapsed().as_secs_f64());
        let (packed, finished_at) = self.task.done(&self.record);
        Ok(EpisodeOutcome {
            record: self.record,
            report,
            packed,
            finished_at,
        })
    }
}

/// The observer of an episode nobody watches.
struct NoObserver;

impl EpisodeObserver for NoObserver {}

/// Watches an episode as it runs ([`Episode::run_observed`]): a recorder, say.
pub trait EpisodeObserver {
    /// After every physics step (and the packing bookkeeping of that step).
    fn physics_step(&mut self, _scene: &Scene) {}
    /// Before the first control cycle and after every control cycle.
    fn control_cycle(&mut self, _episode: &Episode<'_>) {}
}
