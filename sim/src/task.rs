//! The task seam: everything neatfield knows of one human-robot job beyond field numerics, NEAT,
//! physics and the robot. A task names its genome's ports, ships its genomes, protocols and
//! scenarios, judges episodes, furnishes the scene, says what the camera feeds the input fields
//! and how the output fields become skills, and how recordings and reports word it
//! (docs/tasks.md). The closed loop, the scene, the runners, the cluster and the recorder take a
//! `&dyn Task`; the registry crate `tasks` lists them by name.

use controller::Bump;
use human_model::{HandSettings, Script, ScriptObject};
use robot::Skill;
use scenarios::oracle::{EpisodeRecord, Judgement, OracleSettings, Response, SummaryColumn};
use scenarios::scenario::ScenarioFileError;
use scenarios::{FrameKind, Layout, LayoutError, LayoutRules, Scenario};

use crate::closed_loop::LoopSettings;
use crate::fitness::EmbodiedSettings;
use crate::perception::{Percept, PerceptionSettings};
use crate::settings::{ContainerSettings, SceneSettings, SectionSettings};

/// The task of a run, file or message that names none.
pub const DEFAULT_TASK: &str = "packing";

/// The colour of containers unless a task says otherwise (RGBA).
pub const CONTAINER_COLOUR: [f64; 4] = [0.45, 0.45, 0.50, 1.0];

/// A container of the scene and the frames it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct ContainerSpec {
    /// Where it stands and how frames are let go into it.
    pub settings: ContainerSettings,
    /// The kinds of frame that belong in it.
    pub accepts: Vec<FrameKind>,
}

/// What a task puts on the table besides the frames, and which frames need two to carry.
#[derive(Debug, Clone, PartialEq)]
pub struct Furnishing {
    /// The containers, inserted in this order after the pedestal.
    pub containers: Vec<ContainerSpec>,
    /// Frame kinds the human and the robot carry together (the robot holds, the human lifts).
    pub partnered: Vec<FrameKind>,
}

impl Furnishing {
    /// The first container that takes `kind` (the first of all if none does).
    pub fn container_for(&self, kind: FrameKind) -> usize {
        self.containers
            .iter()
            .position(|c| c.accepts.contains(&kind))
            .unwrap_or(0)
    }

    /// Whether frames of `kind` are carried by both partners.
    pub fn partnered(&self, kind: FrameKind) -> bool {
        self.partnered.contains(&kind)
    }
}

/// Where the output fields send the robot: a position on the task axis and the container the
/// frame there goes to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// The position, cm.
    pub p_cm: f64,
    /// The container (index into [`Furnishing::containers`]) the frame is taken to.
    pub destination: usize,
}

/// How the recorder, the reports and the figures word and colour a task.
pub trait TaskLook: Sync {
    /// The colour of a frame of `kind` (RGBA, 0..1).
    fn frame_colour(&self, kind: FrameKind) -> [f64; 4];
    /// The entity id and colour of container `index` in recordings.
    fn container_look(&self, index: usize) -> (String, [f64; 4]) {
        let id = match index {
            0 => "container".to_string(),
            k => format!("container-{k}"),
        };
        (id, CONTAINER_COLOUR)
    }
    /// The part name and colour of port `port` (inputs first, then outputs) in field views.
    fn port_look(&self, port: usize) -> (&'static str, [f64; 4]);
    /// What a grasp of a frame of `kind` is, after the frame in event lines (" (cooperative)").
    fn grasp_note(&self, kind: FrameKind) -> &'static str;
    /// What a done frame is called in counts and metadata ("packed").
    fn done_word(&self) -> &'static str;
    /// What the robot did in one response; `frame` names the frame it acted on.
    fn response_words(&self, response: &Response, frame: &str) -> String;
    /// The tallies of one judged episode in a line.
    fn counts_line(&self, judgement: &Judgement) -> String;
}

/// One human-robot task (see the module's documentation).
pub trait Task: TaskLook + Sync + Send {
    /// Its name: `--task`, run folders, recordings and the wire.
    fn name(&self) -> &'static str;
    /// What it is, in a line (`--task`'s help).
    fn about(&self) -> &'static str;
    /// The input ports' names, in field order from id 1: the frames' channels, then the hand.
    fn inputs(&self) -> &'static [&'static str];
    /// The output ports' names, their fields numbered after the inputs.
    fn outputs(&self) -> &'static [&'static str];
    /// The genomes it ships (name, genome-format JSON text).
    fn genomes(&self) -> &'static [(&'static str, &'static str)];
    /// The protocols it ships (name, TOML text).
    fn protocols(&self) -> &'static [(&'static str, &'static str)];
    /// The protocol of an abstract run, or the pre-filter of an embodied one.
    fn default_protocol(&self, embodied: bool) -> &'static str;
    /// Its built-in scenario names, in order.
    fn scenario_names(&self) -> &'static [&'static str];
    /// A built-in scenario.
    fn scenario(&self, name: &str) -> Option<Scenario>;
    /// The scenario a run's new champions are shown in.
    fn shown_scenario(&self) -> &'static str;
    /// The frames of `layout` as random human scripts see them.
    fn script_objects(&self, layout: &Layout) -> Vec<ScriptObject>;
    /// The oracle: every response of an episode judged.
    fn judge(&self, record: &EpisodeRecord, settings: &OracleSettings) -> Judgement;
    /// Whether an episode did the whole task (its Table-1-like identity).
    fn task_complete(&self, judgement: &Judgement, record: &EpisodeRecord) -> bool;
    /// The columns of its summary of many episodes (tally key, header).
    fn summary_columns(&self) -> &'static [SummaryColumn];
    /// The settings its episodes run with when none are given.
    fn default_settings(&self) -> EmbodiedSettings;
    /// What is wrong with `settings` for this task (none by default).
    fn problems(&self, _settings: &EmbodiedSettings) -> Vec<String> {
        Vec::new()
    }
    /// Its containers and partnered kinds in a scene with `scene`'s settings.
    fn furnishing(&self, scene: &SceneSettings) -> Furnishing;
    /// The field id of each port, inputs then outputs (by default 1, 2, ... in port order).
    fn port_fields(&self, _control: &LoopSettings) -> Vec<u32> {
        (1..=(self.inputs().len() + self.outputs().len()) as u32).collect()
    }
    /// The stimuli of each input port from what the camera sees (by default: small frames,
    /// large frames, the hand).
    fn stimuli(
        &self,
        percept: &Percept,
        camera: &PerceptionSettings,
        section: &SectionSettings,
    ) -> Vec<Vec<controller::Stimulus>> {
        percept.stimuli(camera, section).to_vec()
    }
    /// Where the output fields' bumps (one list per output port) send the robot, given where
    /// they sent it last; a target that moved less than `min_change_cm` is the same target.
    fn read_out(
        &self,
        outputs: &[Vec<Bump>],
        previous: Option<Target>,
        min_change_cm: f64,
    ) -> Option<Target>;
    /// What port `port` (inputs first, then outputs) is, in a figure's words ("the hand field").
    fn port_role(&self, port: usize) -> String {
        let names = self.inputs().iter().chain(self.outputs());
        match names.clone().nth(port) {
            Some(name) => format!("the {name} field"),
            None => "a hidden field".to_string(),
        }
    }

    /// The skill after the robot has picked `frame` of `kind` for `destination`.
    fn after_pick(&self, frame: usize, kind: FrameKind, destination: usize) -> Skill;

    /// How many frames an episode got done, and when the last of all of them was (None unless
    /// all were): by default every frame that came to rest in a container.
    fn done(&self, record: &EpisodeRecord) -> (usize, Option<f64>) {
        let done = record.packed.len();
        let finished_at = (done == record.kinds.len())
            .then(|| record.packed.iter().map(|p| p.t).fold(0.0, f64::max));
        (done, finished_at)
    }

    /// A random layout with a random human from `seed` (the regression layouts, `random-N`).
    fn random_scenario(
        &self,
        seed: u64,
        rules: &LayoutRules,
        hand: &HandSettings,
    ) -> Result<Scenario, LayoutError> {
        let layout = Layout::random(seed, rules)?;
        let script = Script::random(
            seed.wrapping_mul(scenarios::scenario::RANDOM_SCRIPT_SEED_MULTIPLIER) ^ 1,
            &self.script_objects(&layout),
            hand,
        );
        Ok(Scenario {
            name: format!("random-{seed}"),
            layout,
            script,
        })
    }

    /// A built-in scenario by name, `random-N` (as `regress` draws it with the task's default
    /// hand), or a scenario file (JSON or TOML).
    fn resolve_scenario(&self, name_or_path: &str) -> Result<Scenario, ScenarioFileError> {
        let hand = self.default_settings().scene.hand;
        Scenario::resolve_with(
            name_or_path,
            &|name| self.scenario(name),
            &|seed| self.random_scenario(seed, &LayoutRules::default(), &hand),
            self.scenario_names(),
            &|layout| self.script_objects(layout),
        )
    }

    /// A shipped protocol by name, or a protocol file.
    fn resolve_protocol(
        &self,
        name_or_path: &str,
    ) -> Result<scenarios::Protocol, scenarios::ScenarioError> {
        scenarios::Protocol::resolve_in(self.protocols(), name_or_path)
    }
}

impl std::fmt::Debug for dyn Task + '_ {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "task `{}`", self.name())
    }
}
