//! What the episode's events and decisions say, as text and messages: the lines of `/events`
//! and the `/decision` message of a control cycle.

use foxglove::messages::log::Level;
use foxglove::messages::Timestamp;
use robot::SkillStatus;
use scenarios::oracle::{Response, RobotEventKind};
use scenarios::Layout;
use sim::closed_loop::Episode;
use sim::fitness::ScenarioResult;
use sim::{Scene, SceneEventKind};

use crate::messages::Decision;

/// "frame 1 (l:30)": a frame by index with its type and layout position.
pub fn frame(scene: &Scene, k: usize) -> String {
    match scene.frames().get(k) {
        Some(f) => format!("frame {k} ({}:{})", f.kind.code(), f.p_cm),
        None => format!("frame {k}"),
    }
}

/// A scene event as a log line: its level and text.
pub fn scene_event(scene: &Scene, t: f64, kind: &SceneEventKind) -> (Level, String) {
    let f = |k: usize| frame(scene, k);
    let (level, text) = match kind {
        SceneEventKind::SkillStarted { skill, object } => (
            Level::Debug,
            format!(
                "robot skill {skill} started{}",
                object.map(|k| format!(" on {}", f(k))).unwrap_or_default()
            ),
        ),
        SceneEventKind::SkillDone { skill } => (Level::Debug, format!("robot skill {skill} done")),
        SceneEventKind::SkillFailed { skill, reason } => (
            Level::Warning,
            format!("robot skill {skill} failed: {reason}"),
        ),
        SceneEventKind::RobotGrasped { object } => {
            (Level::Info, format!("robot grasped {}", f(*object)))
        }
        SceneEventKind::RobotReleased { object } => {
            (Level::Info, format!("robot released {}", f(*object)))
        }
        SceneEventKind::HandGrasped { object } => {
            (Level::Info, format!("hand grasped {}", f(*object)))
        }
        SceneEventKind::HandReleased { object } => {
            (Level::Info, format!("hand released {}", f(*object)))
        }
        // The scene's first container is "the container" (packing has no other).
        SceneEventKind::FrameInContainer { object } => (
            Level::Info,
            match scene.container_of(*object) {
                Some(c) if c > 0 => format!("{} placed in container {}", f(*object), c + 1),
                _ => format!("{} placed in the container", f(*object)),
            },
        ),
        SceneEventKind::FrameDropped { object } => {
            (Level::Warning, format!("{} fell off the table", f(*object)))
        }
        SceneEventKind::RobotHandContact => (
            Level::Warning,
            "contact between the robot and the hand".to_string(),
        ),
        SceneEventKind::BlowUp { reason } => (Level::Error, reason.clone()),
    };
    (level, format!("{t:.3} s: {text}"))
}

/// A controller decision (approach, grasp, withdrawal) as a log line.
pub fn robot_event(
    task: &dyn sim::Task,
    scene: &Scene,
    t: f64,
    kind: &RobotEventKind,
) -> (Level, String) {
    let text = match kind {
        RobotEventKind::Approach { object } => {
            format!("controller: approach {}", frame(scene, *object))
        }
        RobotEventKind::Grasp { object } => {
            let response = scene
                .frames()
                .get(*object)
                .map_or("", |f| task.grasp_note(f.kind));
            format!("controller: grasp {}{response}", frame(scene, *object))
        }
        RobotEventKind::Withdraw { object } => {
            format!("controller: withdrawal from {}", frame(scene, *object))
        }
    };
    (Level::Info, format!("{t:.3} s: {text}"))
}

/// A frame of the layout by index: "frame 1 (l:30)".
fn layout_frame(layout: &Layout, k: usize) -> String {
    match layout.objects.get(k) {
        Some(o) => format!("frame {k} ({}:{})", o.kind.code(), o.p),
        None => format!("frame {k}"),
    }
}

/// An oracle verdict as a log line (logged at the episode's end, naming when it happened).
pub fn verdict(layout: &Layout, r: &Response) -> (Level, String) {
    let object = r
        .object
        .map_or("-".to_string(), |k| layout_frame(layout, k));
    let mark = if r.correct { "ok" } else { "WRONG" };
    let reason = r
        .reason
        .as_ref()
        .map(|s| format!(": {s}"))
        .unwrap_or_default();
    let level = if r.correct {
        Level::Info
    } else {
        Level::Warning
    };
    let (expected, robot) = (&r.expected, &r.robot);
    (
        level,
        format!(
            "{:.3} s: oracle: expected {expected}, robot {robot} on {object}: {mark}{reason}",
            r.t
        ),
    )
}

/// The episode's outcome as a log line, at log time `ns`.
pub fn outcome(r: &ScenarioResult, ns: u64) -> (Level, String) {
    let failure = r.outcome.report.failure.as_ref();
    let text = format!(
        "{:.3} s: outcome: fitness {:.3}, packed {}/{}, wrong {}{}",
        crate::time::seconds(ns),
        r.fitness.total,
        r.outcome.packed,
        r.outcome.record.kinds.len(),
        r.judgement.wrong,
        failure
            .map(|e| format!(", failed: {e}"))
            .unwrap_or_default()
    );
    let level = if r.judgement.wrong == 0 && failure.is_none() {
        Level::Info
    } else {
        Level::Warning
    };
    (level, text)
}

/// The skill stage shown in `/decision`.
fn stage(status: &SkillStatus) -> String {
    match status {
        SkillStatus::Idle => "idle".to_string(),
        SkillStatus::Running(phase) => phase.to_string(),
        SkillStatus::Done => "done".to_string(),
        SkillStatus::Failed(_) => "failed".to_string(),
    }
}

/// The read-out and the robot's response after a control cycle.
pub fn decision(episode: &Episode, stamp: Timestamp) -> Decision {
    let robot = episode.scene().robot();
    let (intent, intent_frame) = episode.intent();
    Decision {
        timestamp: Some(stamp),
        target_cm: episode.target(),
        selected_frame: episode.selected_frame().map(|k| k as u32),
        intent: intent.to_string(),
        intent_frame: intent_frame.map(|k| k as u32),
        skill: robot
            .skill()
            .map(|s| s.name().to_string())
            .unwrap_or_default(),
        stage: stage(robot.status()),
    }
}
