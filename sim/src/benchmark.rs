//! The reference episode the speed figures are measured on: the arm, the gripper, three frames
//! and the hand, 20 simulated seconds, with a joint carry and two pick-and-place actions.

use std::time::Instant;

use human_model::{Action, Script};
use scenarios::{Layout, LayoutRules};

use crate::error::SceneError;
use crate::scripted::{run_scripted, SceneReport, ScriptedOptions};
use crate::settings::{ArmDynamics, SceneSettings};

/// Simulated length of the reference episode, s.
pub const BENCHMARK_SECONDS: f64 = 20.0;

/// Layout, hand script and robot script of the reference episode.
pub fn benchmark_episode() -> (Layout, Script, &'static str) {
    let layout = Layout::parse("s:10,l:30,s:50", &LayoutRules::default())
        .unwrap_or_else(|e| unreachable!("the reference layout is valid: {e}"));
    // A hover, then the joint carry of the large frame; the robot packs the small ones.
    let mut script = Script::packing(&[1]);
    script.actions.insert(
        0,
        Action::Hover {
            p_cm: 20.0,
            duration_s: None,
            offset_m: [0.0; 3],
        },
    );
    (
        layout,
        script,
        "pick:30,hold:30,pick:10,place,pick:50,place",
    )
}

/// Runs the reference episode for exactly [`BENCHMARK_SECONDS`] on this thread.
pub fn run_benchmark_episode(settings: &SceneSettings) -> Result<SceneReport, SceneError> {
    let (layout, script, robot) = benchmark_episode();
    let options = ScriptedOptions {
        max_time_s: BENCHMARK_SECONDS,
        // Never end early: the figure is for a full 20 s.
        settle_s: 2.0 * BENCHMARK_SECONDS,
        ..ScriptedOptions::default()
    };
    run_scripted(
        &crate::packing::Packing,
        &layout,
        script,
        robot,
        settings.clone(),
        &options,
    )
}

/// Speed of the reference episode: physics steps per second, time per step and real-time factor.
#[derive(Debug, Clone, Copy)]
pub struct EpisodeSpeed {
    /// Physics steps per wall-clock second.
    pub steps_per_second: f64,
    /// Wall-clock time per physics step, s.
    pub seconds_per_step: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
}

impl EpisodeSpeed {
    /// The line `neatfield bench --scene` prints for the robot in `fidelity`.
    pub fn line(&self, fidelity: ArmDynamics) -> String {
        format!(
            "  {fidelity:<9} {:.0} physics steps/s, {:.1} us/step, {:.1}x real time on one thread",
            self.steps_per_second,
            1e6 * self.seconds_per_step,
            self.real_time_factor
        )
    }
}

/// The heading of `neatfield bench --scene`: the episode, the physics rate, and `runs`.
pub fn heading(settings: &SceneSettings, runs: usize) -> String {
    format!(
        "reference episode ({BENCHMARK_SECONDS} s: robot {}, three frames, hand; {:.0} Hz x {} substeps), fastest of {runs}:",
        settings.robot.model,
        1.0 / settings.physics.dt_s,
        settings.physics.solver_iterations
    )
}

/// Measures the reference episode `runs` times and keeps the fastest run (the least disturbed).
pub fn measure_benchmark_episode(
    settings: &SceneSettings,
    runs: usize,
) -> Result<EpisodeSpeed, SceneError> {
    let once = || -> Result<EpisodeSpeed, SceneError> {
        let start = Instant::now();
        let report = run_benchmark_episode(settings)?;
        let wall = start.elapsed().as_secs_f64();
        Ok(EpisodeSpeed {
            steps_per_second: report.steps as f64 / wall,
            seconds_per_step: wall / report.steps as f64,
            real_time_factor: report.sim_time_s / wall,
        })
    };
    // At least one run, so there is always a figure.
    let mut best = once()?;
    for _ in 1..runs {
        let speed = once()?;
        if speed.real_time_factor > best.real_time_factor {
            best = speed;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_speed_line_gives_microseconds_per_step() {
        let speed = EpisodeSpeed {
            steps_per_second: 4000.0,
            seconds_per_step: 0.00025,
            real_time_factor: 2.0,
        };
        assert_eq!(
            speed.line(ArmDynamics::Kinematic),
            "  kinematic 4000 physics steps/s, 250.0 us/step, 2.0x real time on one thread"
        );
        let heading = heading(&SceneSettings::default(), 5);
        assert!(
            heading.starts_with("reference episode (20 s: "),
            "{heading}"
        );
        assert!(heading.ends_with("fastest of 5:"), "{heading}");
    }
}
