//! `neatfield scene`: one scripted episode in the physics scene, without a controller: the hand
//! follows its script, the robot a fixed skill sequence, and the report says what came of it.

use std::path::Path;

use anyhow::{bail, Context, Result};
use human_model::{Script, ScriptObject};
use scenarios::{FrameKind, Layout, LayoutRules};
use sim::{run_scripted, SceneEventKind, SceneReport, SceneSettings, ScriptedOptions};

/// Options of `neatfield scene`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Frames on the table: "s:10,l:30,s:50" (small or large at p cm), or "random" (from --seed).
    #[arg(long, value_name = "LAYOUT|random")]
    pub layout: String,
    /// The human hand's script: a JSON or TOML file, "random" (from --seed and the layout) or "none".
    #[arg(long, value_name = "FILE|random|none", default_value = "none")]
    pub script: String,
    /// Seed of random layouts and scripts.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: u64,
    /// The robot's skills in order: pick:P, place, hold:P, home, withdraw, wait:S (P in cm).
    #[arg(long, value_name = "SKILLS", default_value = "none")]
    pub robot_script: String,
    /// Scene settings (TOML; missing keys keep their defaults).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<String>,
    /// Longest simulated time, s.
    #[arg(long, default_value_t = 40.0)]
    pub max_time: f64,
    /// Print JSON: {"grasps", "placements", "in_container", "robot_hand_contacts", ...}.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if !(args.max_time.is_finite() && args.max_time > 0.0) {
        bail!(
            "--max-time must be a positive number of seconds, not {}",
            args.max_time
        );
    }
    let settings = match &args.settings {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read scene settings {path}"))?;
            SceneSettings::from_toml(&text, path)?
        }
        None => SceneSettings::default(),
    };
    let rules = LayoutRules::default();
    let layout = if args.layout == "random" {
        Layout::random(args.seed, &rules)?
    } else {
        Layout::parse(&args.layout, &rules).with_context(|| format!("--layout {}", args.layout))?
    };
    let script = hand_script(&args.script, args.seed, &layout, &settings)?;
    let options = ScriptedOptions {
        max_time_s: args.max_time,
        ..ScriptedOptions::default()
    };
    let report = run_scripted(&layout, script, &args.robot_script, settings, &options)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&layout, &report);
    }
    Ok(())
}

/// The hand's script from a file, at random, or none.
pub fn hand_script(
    source: &str,
    seed: u64,
    layout: &Layout,
    settings: &SceneSettings,
) -> Result<Script> {
    match source {
        "none" => Ok(Script::none()),
        "random" => {
            let objects: Vec<ScriptObject> = layout
                .objects
                .iter()
                .map(|o| ScriptObject {
                    large: o.kind == FrameKind::Large,
                    p_cm: o.p,
                })
                .collect();
            Ok(Script::random(seed, &objects, &settings.hand))
        }
        path => {
            if !Path::new(path).exists() {
                bail!("--script {path}: no such file (or use `random` or `none`)");
            }
            let script = Script::load(path)?;
            script.validate(layout.objects.len())?;
            Ok(script)
        }
    }
}

/// The report as text: the timeline, then the counts.
fn print_report(layout: &Layout, report: &SceneReport) {
    println!("layout {layout}");
    for event in &report.events {
        let p = |k: &usize| layout.objects.get(*k).map_or(f64::NAN, |o| o.p);
        let line = match &event.kind {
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
        };
        println!("{:>7.3} s  {line}", event.t);
    }
    println!(
        "grasps {} (robot {}, hand {}), placements {}, in the container: {:?}",
        report.grasps,
        report.robot_grasps,
        report.hand_grasps,
        report.placements,
        report.in_container
    );
    println!(
        "robot-hand contacts {}, closest {:.3} m",
        report.robot_hand_contacts, report.min_robot_hand_distance_m
    );
    println!(
        "{:.2} s simulated in {:.3} s ({:.0}x real time, {} steps)",
        report.sim_time_s,
        report.wall_time_s,
        report.sim_time_s / report.wall_time_s.max(1e-9),
        report.steps
    );
    match &report.failure {
        Some(reason) => println!("FAILED: {reason}"),
        None => println!("no failure"),
    }
}
