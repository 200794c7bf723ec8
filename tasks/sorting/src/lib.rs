//! The sorting task (docs/tasks.md, section 6): the packing table and frames with two
//! containers, small frames to the left one and large ones to the right. The human sorts some
//! frames; the robot must take only frames the human is not reaching for, each to its
//! container. The genome has the inputs small, large and hand and two outputs, `to-left` and
//! `to-right`: the robot goes for the bump of the output field that has one and takes the frame
//! to that field's container.

mod look;
mod oracle;
mod readout;
mod scenes;

use controller::Bump;
use human_model::ScriptObject;
use robot::Skill;
use scenarios::oracle::{EpisodeRecord, Judgement, OracleSettings, SummaryColumn};
use scenarios::{FrameKind, Layout, Scenario};
use sim::closed_loop::FieldRoles;
use sim::fitness::EmbodiedSettings;
use sim::task::{ContainerSpec, Furnishing, Target};
use sim::SceneSettings;

pub use oracle::{
    container_of, judge, COLUMNS, HUMAN_SORTED, ROBOT_INHIBITORY, ROBOT_LEFT, ROBOT_RIGHT, TAKE,
    TOOK, WRONG_CONTAINER,
};
pub use readout::read_out;
pub use scenes::{scenario, SCENARIOS};

/// The left container's index: small frames.
pub const LEFT: usize = 0;
/// The right container's index: large frames.
pub const RIGHT: usize = 1;

/// The table's extent across the section, m: wide enough for the right container, the mirror
/// of the left one across y = 0.
const TABLE_Y_RANGE_M: [f64; 2] = [-0.75, 0.75];

/// A large frame's mass here, kg: below the RG2's 2 kg force-fit payload (docs/method.md,
/// Robot 3.6), so the robot lifts one alone.
const LARGE_FRAME_MASS_KG: f64 = 1.5;

/// The sorting task.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sorting;

/// Its shipped genomes.
const GENOMES: [(&str, &str); 1] = [(
    "sorting-minimal",
    include_str!("../genomes/sorting-minimal.json"),
)];

/// Its shipped protocols.
const PROTOCOLS: [(&str, &str); 2] = [
    ("sorting", include_str!("../protocols/sorting.toml")),
    (
        "sorting-layouts",
        include_str!("../protocols/sorting-layouts.toml"),
    ),
];

impl sim::Task for Sorting {
    fn name(&self) -> &'static str {
        "sorting"
    }

    fn about(&self) -> &'static str {
        "sort frames with the human: small ones into the left container, large ones into the right"
    }

    fn inputs(&self) -> &'static [&'static str] {
        &["small", "large", "hand"]
    }

    fn outputs(&self) -> &'static [&'static str] {
        &["to-left", "to-right"]
    }

    fn genomes(&self) -> &'static [(&'static str, &'static str)] {
        &GENOMES
    }

    fn protocols(&self) -> &'static [(&'static str, &'static str)] {
        &PROTOCOLS
    }

    fn default_protocol(&self, embodied: bool) -> &'static str {
        if embodied {
            "sorting-layouts"
        } else {
            "sorting"
        }
    }

    fn scenario_names(&self) -> &'static [&'static str] {
        &SCENARIOS
    }

    fn scenario(&self, name: &str) -> Option<Scenario> {
        scenario(name)
    }

    fn shown_scenario(&self) -> &'static str {
        "sorting-s2l1"
    }

    fn script_objects(&self, layout: &Layout) -> Vec<ScriptObject> {
        // Nothing is carried together: the human takes a large frame alone, like a small one.
        layout
            .objects
            .iter()
            .map(|o| ScriptObject {
                large: false,
                p_cm: o.p,
            })
            .collect()
    }

    fn judge(&self, record: &EpisodeRecord, settings: &OracleSettings) -> Judgement {
        judge(record, settings)
    }

    fn task_complete(&self, judgement: &Judgement, record: &EpisodeRecord) -> bool {
        let c = &judgement.counts;
        c.get(ROBOT_LEFT) + c.get(ROBOT_RIGHT) + c.get(HUMAN_SORTED) == record.kinds.len()
    }

    fn summary_columns(&self) -> &'static [SummaryColumn] {
        &COLUMNS
    }

    fn default_settings(&self) -> EmbodiedSettings {
        let mut settings = EmbodiedSettings::default();
        settings.episodes.scenarios = SCENARIOS.iter().map(|s| s.to_string()).collect();
        let scene = &mut settings.scene;
        scene.table.y_range = TABLE_Y_RANGE_M;
        scene.large_frame.mass = LARGE_FRAME_MASS_KG;
        // The human leaves what it does not sort: the rest is the robot's.
        scene.hand.random_cleanup_wait_s = 0.0;
        settings
    }

    fn problems(&self, settings: &EmbodiedSettings) -> Vec<String> {
        let mut problems = Vec::new();
        if settings.control.fields != FieldRoles::default() {
            problems.push(
                "control.fields names packing's fields; the sorting task's ports are fields 1-5"
                    .to_string(),
            );
        }
        let right = mirrored(&settings.scene.container);
        let [y0, y1] = settings.scene.table.y_range;
        if right.centre_xy[1] - 0.5 * right.inner[1] - right.wall < y0 || y1 < y0 {
            problems.push(format!(
                "scene.table.y_range [{y0}, {y1}] does not hold the right container (its near wall at y {:.3})",
                right.centre_xy[1] - 0.5 * right.inner[1] - right.wall
            ));
        }
        problems
    }

    fn furnishing(&self, scene: &SceneSettings) -> Furnishing {
        Furnishing {
            containers: vec![
                ContainerSpec {
                    settings: scene.container.clone(),
                    accepts: vec![FrameKind::Small],
                },
                ContainerSpec {
                    settings: mirrored(&scene.container),
                    accepts: vec![FrameKind::Large],
                },
            ],
            partnered: Vec::new(),
        }
    }

    fn read_out(
        &self,
        outputs: &[Vec<Bump>],
        previous: Option<Target>,
        min_change_cm: f64,
    ) -> Option<Target> {
        read_out(outputs, previous, min_change_cm)
    }

    fn after_pick(&self, _frame: usize, _kind: FrameKind, destination: usize) -> Skill {
        Skill::Place {
            container: destination,
        }
    }

    fn done(&self, record: &EpisodeRecord) -> (usize, Option<f64>) {
        oracle::sorted(record)
    }
}

/// The left container mirrored across y = 0: the right one, its drop points mirrored too.
pub fn mirrored(left: &sim::settings::ContainerSettings) -> sim::settings::ContainerSettings {
    let flip = |[x, y]: [f64; 2]| [x, -y];
    sim::settings::ContainerSettings {
        centre_xy: flip(left.centre_xy),
        robot_drop_offset: flip(left.robot_drop_offset),
        human_drop_offset: flip(left.human_drop_offset),
        human_solo_drop_offset: flip(left.human_solo_drop_offset),
        ..left.clone()
    }
}
