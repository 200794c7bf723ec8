//! A scripted episode's report as `neatfield scene` prints it: the timeline, frames named by
//! their layout positions, then the counts, the times and the failure.

use std::fmt::Write;

use scenarios::Layout;

use crate::events::SceneEventKind;
use crate::scripted::SceneReport;

/// One event in words; `p` gives a frame's position in cm.
fn event_text(kind: &SceneEventKind, p: impl Fn(&usize) -> f64) -> String {
    match kind {
        SceneEventKind::SkillStarted { skill, object } => match object {
            Some(k) => format!("robot starts {skill} of the frame at {} cm", p(k)),
            None => format!("robot starts {skill}"),
        },
        SceneEventKind::SkillDone { skill } => format!("robot finished {skill}"),
        SceneEventKind::SkillFailed { skill, reason } => {
            format!("robot {skill} failed: {reason}")
        }
        SceneEventKind::RobotGrasped { object } => {
            format!("gripper holds the frame at {} cm", p(object))
        }
        SceneEventKind::RobotReleased { object } => {
            format!("gripper let go of the frame at {} cm", p(object))
        }
        SceneEventKind::HandGrasped { object } => {
            format!("hand holds the frame at {} cm", p(object))
        }
        SceneEventKind::HandReleased { object } => {
            format!("hand let go of the frame at {} cm", p(object))
        }
        SceneEventKind::FrameInContainer { object } => {
            format!("the frame from {} cm is in the container", p(object))
        }
        SceneEventKind::FrameDropped { object } => {
            format!("the frame from {} cm fell off the table", p(object))
        }
        SceneEventKind::RobotHandContact => "robot and hand touch".to_string(),
        SceneEventKind::BlowUp { reason } => reason.clone(),
    }
}

/// The report as text, each line ending in a newline.
pub fn scene_text(layout: &Layout, report: &SceneReport) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_scene(&mut out, layout, report);
    out
}

fn write_scene(out: &mut String, layout: &Layout, report: &SceneReport) -> std::fmt::Result {
    writeln!(out, "layout {layout}")?;
    let p = |k: &usize| layout.objects.get(*k).map_or(f64::NAN, |o| o.p);
    for event in &report.events {
        writeln!(out, "{:>7.3} s  {}", event.t, event_text(&event.kind, p))?;
    }
    writeln!(
        out,
        "grasps {} (robot {}, hand {}), placements {}, in the container: {:?}",
        report.grasps,
        report.robot_grasps,
        report.hand_grasps,
        report.placements,
        report.in_container
    )?;
    writeln!(
        out,
        "robot-hand contacts {}, closest {:.3} m",
        report.robot_hand_contacts, report.min_robot_hand_distance_m
    )?;
    writeln!(
        out,
        "{:.2} s simulated in {:.3} s ({:.0}x real time, {} steps)",
        report.sim_time_s,
        report.wall_time_s,
        report.sim_time_s / report.wall_time_s.max(1e-9),
        report.steps
    )?;
    match &report.failure {
        Some(reason) => writeln!(out, "FAILED: {reason}"),
        None => writeln!(out, "no failure"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_name_frames_by_position_and_a_frame_outside_the_layout_is_nan() {
        let p = |k: &usize| [10.0, 30.0].get(*k).copied().unwrap_or(f64::NAN);
        assert_eq!(
            event_text(&SceneEventKind::HandGrasped { object: 1 }, p),
            "hand holds the frame at 30 cm"
        );
        assert_eq!(
            event_text(&SceneEventKind::FrameDropped { object: 5 }, p),
            "the frame from NaN cm fell off the table"
        );
        assert_eq!(
            event_text(&SceneEventKind::RobotHandContact, p),
            "robot and hand touch"
        );
    }
}
