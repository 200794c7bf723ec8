//! `neatfield scene`: one scripted episode in the physics scene, without a controller: the hand
//! follows its script, the robot a fixed skill sequence, and the report says what came of it.

use std::path::Path;

use anyhow::{bail, Context, Result};
use scenarios::{Layout, LayoutRules};
use sim::{run_scripted, SceneSettings, ScriptedOptions};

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
    #[command(flatten)]
    pub task: super::options::TaskOption,
    #[command(flatten)]
    pub robot: super::options::RobotOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if !(args.max_time.is_finite() && args.max_time > 0.0) {
        bail!(
            "--max-time must be a positive number of seconds, not {}",
            args.max_time
        );
    }
    let task = args.task.task();
    let mut settings = match &args.settings {
        Some(path) => SceneSettings::load(Path::new(path))?,
        None => task.default_settings().scene,
    };
    args.robot.apply(&mut settings);
    let layout = layout(&args.layout, args.seed)?;
    let script = hand_script(task, &args.script, args.seed, &layout, &settings)?;
    let options = ScriptedOptions {
        max_time_s: args.max_time,
        ..ScriptedOptions::default()
    };
    let report = run_scripted(
        task,
        &layout,
        script,
        &args.robot_script,
        settings,
        &options,
    )?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", sim::scene_text::scene_text(&layout, &report));
    }
    Ok(())
}

/// The `--layout` given: frames as text, or `random` (drawn from `seed`).
pub fn layout(text: &str, seed: u64) -> Result<Layout> {
    let rules = LayoutRules::default();
    if text == "random" {
        Ok(Layout::random(seed, &rules)?)
    } else {
        Layout::parse(text, &rules).with_context(|| format!("--layout {text}"))
    }
}

/// The `--script` given, with the option named when its file is missing.
pub fn hand_script(
    task: &dyn sim::Task,
    source: &str,
    seed: u64,
    layout: &Layout,
    settings: &SceneSettings,
) -> Result<human_model::Script> {
    sim::hand_script(task, source, seed, layout, settings).map_err(|e| match e {
        sim::HandScriptError::NoFile(_) => {
            anyhow::Error::new(e).context(format!("--script {source}"))
        }
        e => e.into(),
    })
}
