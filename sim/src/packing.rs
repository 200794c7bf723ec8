//! The packaging task of the paper behind the task seam: a human and the robot put window frames
//! into one container; the robot carries each large frame with the human (cooperative), takes
//! small frames the human is not taking (complementary) and holds back from the last one
//! (inhibition). Its rules are `scenarios`' oracle, its scenarios Table 1's.

use controller::Bump;
use human_model::ScriptObject;
use robot::Skill;
use scenarios::oracle::{
    judge, packing_complete, robot_did, EpisodeRecord, Judgement, OracleSettings, Response,
    SummaryColumn, HUMAN_SMALL, PACKING_COLUMNS, ROBOT_COMPLEMENTARY, ROBOT_COOPERATIVE,
    ROBOT_INHIBITORY,
};
use scenarios::protocol::{PACKING_PROTOCOLS, PAPER_PROTOCOL};
use scenarios::{FrameKind, Layout, Scenario};

use crate::closed_loop::LoopSettings;
use crate::fitness::EmbodiedSettings;
use crate::settings::SceneSettings;
use crate::task::{ContainerSpec, Furnishing, Target, Task, TaskLook, DEFAULT_TASK};

/// The embodied runs' pre-filter: the paper's phases on four layouts.
pub const PACKING_PREFILTER: &str = "paper-layouts";

/// Colour of small frames (RGBA).
pub const SMALL_COLOUR: [f64; 4] = [0.20, 0.45, 0.90, 1.0];
/// Colour of large frames.
pub const LARGE_COLOUR: [f64; 4] = [0.95, 0.55, 0.10, 1.0];
/// Colour of the hand field.
pub const HAND_COLOUR: [f64; 4] = [0.90, 0.72, 0.60, 1.0];
/// Colour of an output field.
pub const OUTPUT_COLOUR: [f64; 4] = [0.15, 0.70, 0.30, 1.0];

/// The packing task.
#[derive(Debug, Clone, Copy, Default)]
pub struct Packing;

/// Exactly one bump of the one output field: its centroid, kept if it moved less than the
/// minimum change; the destination is the one container.
pub fn one_bump_target(bumps: &[Bump], previous: Option<f64>, min_change_cm: f64) -> Option<f64> {
    match (bumps, previous) {
        ([bump], Some(previous)) if (bump.centroid - previous).abs() < min_change_cm => {
            Some(previous)
        }
        ([bump], _) => Some(bump.centroid),
        _ => None,
    }
}

impl TaskLook for Packing {
    fn frame_colour(&self, kind: FrameKind) -> [f64; 4] {
        match kind {
            FrameKind::Small => SMALL_COLOUR,
            FrameKind::Large => LARGE_COLOUR,
        }
    }

    fn port_look(&self, port: usize) -> (&'static str, [f64; 4]) {
        match port {
            0 => ("small", SMALL_COLOUR),
            1 => ("large", LARGE_COLOUR),
            2 => ("hand", HAND_COLOUR),
            _ => ("output", OUTPUT_COLOUR),
        }
    }

    fn grasp_note(&self, kind: FrameKind) -> &'static str {
        match kind {
            FrameKind::Large => " (cooperative)",
            FrameKind::Small => " (complementary)",
        }
    }

    fn done_word(&self) -> &'static str {
        "packed"
    }

    fn response_words(&self, response: &Response, frame: &str) -> String {
        robot_did(response, frame)
    }

    fn counts_line(&self, j: &Judgement) -> String {
        let c = &j.counts;
        format!(
            "robot cooperative {}, robot complementary {}, human small {}, robot inhibitory {}; wrong {}",
            c.get(ROBOT_COOPERATIVE),
            c.get(ROBOT_COMPLEMENTARY),
            c.get(HUMAN_SMALL),
            c.get(ROBOT_INHIBITORY),
            j.wrong
        )
    }
}

impl Task for Packing {
    fn name(&self) -> &'static str {
        DEFAULT_TASK
    }

    fn about(&self) -> &'static str {
        "the paper's packaging task: carry large frames with the human, take the small ones it does not"
    }

    fn inputs(&self) -> &'static [&'static str] {
        &["small objects", "large objects", "human hand"]
    }

    fn outputs(&self) -> &'static [&'static str] {
        &["robot action"]
    }

    fn genomes(&self) -> &'static [(&'static str, &'static str)] {
        &scenarios::genomes::PACKING_GENOMES
    }

    fn protocols(&self) -> &'static [(&'static str, &'static str)] {
        &PACKING_PROTOCOLS
    }

    fn default_protocol(&self, embodied: bool) -> &'static str {
        if embodied {
            PACKING_PREFILTER
        } else {
            PAPER_PROTOCOL
        }
    }

    fn scenario_names(&self) -> &'static [&'static str] {
        &scenarios::scenario::BUILTIN
    }

    fn scenario(&self, name: &str) -> Option<Scenario> {
        Scenario::builtin(name)
    }

    fn shown_scenario(&self) -> &'static str {
        "table1-s2l1"
    }

    fn script_objects(&self, layout: &Layout) -> Vec<ScriptObject> {
        scenarios::scenario::script_objects(layout)
    }

    fn judge(&self, record: &EpisodeRecord, settings: &OracleSettings) -> Judgement {
        judge(record, settings)
    }

    fn task_complete(&self, judgement: &Judgement, record: &EpisodeRecord) -> bool {
        packing_complete(judgement, &record.kinds)
    }

    fn summary_columns(&self) -> &'static [SummaryColumn] {
        &PACKING_COLUMNS
    }

    fn default_settings(&self) -> EmbodiedSettings {
        EmbodiedSettings::default()
    }

    fn furnishing(&self, scene: &SceneSettings) -> Furnishing {
        Furnishing {
            containers: vec![ContainerSpec {
                settings: scene.container.clone(),
                accepts: vec![FrameKind::Small, FrameKind::Large],
            }],
            partnered: vec![FrameKind::Large],
        }
    }

    fn port_role(&self, port: usize) -> String {
        match port {
            0 => "the small-frame field",
            1 => "the large-frame field",
            2 => "the hand field",
            3 => "the output field",
            _ => "a hidden field",
        }
        .to_string()
    }

    fn port_fields(&self, control: &LoopSettings) -> Vec<u32> {
        let f = &control.fields;
        vec![f.small, f.large, f.hand, f.output]
    }

    fn read_out(
        &self,
        outputs: &[Vec<Bump>],
        previous: Option<Target>,
        min_change_cm: f64,
    ) -> Option<Target> {
        let bumps = outputs.first().map_or(&[][..], |b| b.as_slice());
        one_bump_target(bumps, previous.map(|t| t.p_cm), min_change_cm).map(|p_cm| Target {
            p_cm,
            destination: 0,
        })
    }

    fn after_pick(&self, frame: usize, kind: FrameKind, destination: usize) -> Skill {
        match kind {
            FrameKind::Large => Skill::HoldWith(frame),
            FrameKind::Small => Skill::Place {
                container: destination,
            },
        }
    }
}

impl Packing {
    /// The packing scene for `layout` with the hand following `script`.
    pub fn scene(
        layout: &Layout,
        script: human_model::Script,
        settings: SceneSettings,
    ) -> Result<crate::Scene, crate::SceneError> {
        let furnishing = Packing.furnishing(&settings);
        crate::Scene::new(layout, script, settings, furnishing)
    }
}
