//! Controller-less episodes: the hand follows its script, the robot a fixed skill sequence, and
//! the report says what came of it (grasps, frames packed, contacts, time, failure).

use std::time::Instant;

use human_model::Script;
use scenarios::Layout;
use serde::{Deserialize, Serialize};

use crate::error::SceneError;
use crate::events::{SceneEvent, SceneEventKind};
use crate::robot_script::RobotScript;
use crate::scene::Scene;
use crate::settings::SceneSettings;

/// How long a scripted episode may run and when it ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScriptedOptions {
    /// Longest simulated time, s.
    pub max_time_s: f64,
    /// Simulated time after both scripts end, for frames to come to rest, s.
    pub settle_s: f64,
    /// How far (cm) a robot script's position may be from a frame's layout position.
    pub tolerance_cm: f64,
}

impl Default for ScriptedOptions {
    fn default() -> Self {
        Self {
            max_time_s: 40.0,
            settle_s: 1.0,
            tolerance_cm: 3.0,
        }
    }
}

/// What happened in a scripted episode (the `neatfield scene --json` output).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneReport {
    /// Grasps by the robot and by the hand.
    pub grasps: usize,
    /// Times a frame came to rest in the container.
    pub placements: usize,
    /// Layout positions (cm) of the frames in the container at the end.
    pub in_container: Vec<f64>,
    /// Robot-hand contacts begun.
    pub robot_hand_contacts: usize,
    /// Least distance between the hand and the robot, m.
    pub min_robot_hand_distance_m: f64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the simulation, s.
    pub wall_time_s: f64,
    /// Why the episode failed (a physics blow-up or a robot skill that could not be done).
    pub failure: Option<String>,
    /// Grasps by the robot.
    pub robot_grasps: usize,
    /// Grasps by the hand.
    pub hand_grasps: usize,
    /// Physics steps.
    pub steps: u64,
    /// Everything that happened, in order.
    pub events: Vec<SceneEvent>,
}

impl SceneReport {
    /// The robot skills that could not be done, in order: (time s, skill, why). A grip lost in
    /// transfer or a frame dropped while lifting shows here even when the episode goes on.
    pub fn skill_failures(&self) -> Vec<(f64, &str, &str)> {
        self.events
            .iter()
            .filter_map(|e| match &e.kind {
                SceneEventKind::SkillFailed { skill, reason } => {
                    Some((e.t, skill.as_str(), reason.as_str()))
                }
                _ => None,
            })
            .collect()
    }
}

/// Runs one scripted episode in `task`'s scene.
pub fn run_scripted(
    task: &dyn crate::task::Task,
    layout: &Layout,
    hand_script: Script,
    robot_script: &str,
    settings: SceneSettings,
    options: &ScriptedOptions,
) -> Result<SceneReport, SceneError> {
    let problems = settings
        .physics
        .episode_problems("max_time_s", options.max_time_s, 1.0);
    if !problems.is_empty() {
        return Err(SceneError::Settings {
            origin: "scripted episode".to_string(),
            message: problems.join("; "),
        });
    }
    let mut robot = RobotScript::parse(robot_script)?;
    let furnishing = task.furnishing(&settings);
    let mut scene = Scene::new(layout, hand_script, settings, furnishing)?;
    robot.check(&scene, options.tolerance_cm)?;
    let start = Instant::now();
    let mut ended_at: Option<f64> = None;
    while scene.time() < options.max_time_s && scene.failure().is_none() {
        robot.advance(&mut scene, options.tolerance_cm);
        scene.step();
        if robot.is_finished() && scene.hand().is_finished() && !robot_busy(&scene) {
            let at = *ended_at.get_or_insert(scene.time());
            if scene.time() - at >= options.settle_s {
                break;
            }
        } else {
            ended_at = None;
        }
    }
    let wall_time_s = start.elapsed().as_secs_f64();
    Ok(report(&scene, robot.failure(), wall_time_s))
}

/// Whether the robot is still carrying out a skill.
fn robot_busy(scene: &Scene) -> bool {
    matches!(scene.robot().status(), robot::SkillStatus::Running(_))
}

/// The report of a scene as it stands.
pub fn report(scene: &Scene, robot_failure: Option<&str>, wall_time_s: f64) -> SceneReport {
    let events = scene.events().to_vec();
    let count = |f: &dyn Fn(&SceneEventKind) -> bool| events.iter().filter(|e| f(&e.kind)).count();
    let robot_grasps = count(&|k| matches!(k, SceneEventKind::RobotGrasped { .. }));
    let hand_grasps = count(&|k| matches!(k, SceneEventKind::HandGrasped { .. }));
    let placements = count(&|k| matches!(k, SceneEventKind::FrameInContainer { .. }));
    let in_container = scene
        .frames()
        .iter()
        .zip(scene.frame_states())
        .filter(|(_, s)| **s == crate::scene::FrameState::InContainer)
        .map(|(f, _)| f.p_cm)
        .collect();
    let failure = scene
        .failure()
        .map(str::to_string)
        .or_else(|| robot_failure.map(str::to_string));
    SceneReport {
        grasps: robot_grasps + hand_grasps,
        placements,
        in_container,
        robot_hand_contacts: scene.robot_hand_contacts(),
        min_robot_hand_distance_m: scene.min_robot_hand_distance(),
        sim_time_s: scene.time(),
        wall_time_s,
        failure,
        robot_grasps,
        hand_grasps,
        steps: scene.steps(),
        events,
    }
}
