//! `neatfield replay`: a recorded episode read back and printed (scenario, genome, duration,
//! messages per topic, decisions, events, outcome), checked by running it again, plotted, or
//! played to a live Foxglove viewer. A file cut by a crash is read up to its last complete
//! message, with a warning saying how much was recovered.

use std::path::PathBuf;

use anyhow::{bail, Result};
use logs::output::{self, Overwrite};
use logs::report::{cut_warning, report_json, report_text};
use logs::{check_recording, Recording};

/// Options of `neatfield replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording (`neatfield episode --record FILE.mcap`). A file cut by a crash is read up
    /// to its last complete message (`neatfield repair` writes it as a finished file).
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,
    /// Print JSON: {"file", "scenario", "genome", "duration_s", "topics", "decisions", "events", "outcome"}.
    #[arg(long)]
    pub json: bool,
    /// Run the episode again from the attached genome and scenario and compare; exit 1 unless
    /// the decisions and the outcome are identical (for a cut file: unless its decisions are
    /// the re-run's first ones; it has no outcome).
    #[arg(long)]
    pub check: bool,
    /// Draw the output field's activation over time (time x position, with its colour scale),
    /// the read-out's target and the robot's actions; PNG or SVG by the extension (an existing
    /// file is replaced).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
    /// --live: play the recording to a Foxglove viewer at real time (or --speed X).
    #[command(flatten)]
    pub live: super::options::LiveOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    // The plot's path is checked first: a typo in it should not wait for a re-run.
    if let Some(plot) = &args.plot {
        figures::replay::Format::of(plot)?;
        output::check(plot, Overwrite::Allowed)?;
    }
    let recording = Recording::open(&args.file)?;
    if let Some(warning) = cut_warning(&recording) {
        eprintln!("{warning}");
    }
    let speed = args.live.speed()?;
    let live = args.live.start()?;
    let report = report_json(&recording)?;
    if args.json && !args.check {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else if !args.check {
        print!("{}", report_text(&report));
    }
    if let Some(plot) = &args.plot {
        figures::replay::heat_map(&recording, plot)?;
        eprintln!("plotted {}", plot.display());
    }
    if let Some(server) = &live {
        let sent = logs::live::play(&recording, server, speed)?;
        eprintln!(
            "live view: played {sent} messages ({} viewer(s) connected)",
            server.clients()
        );
        super::options::hold_live(server);
    }
    if args.check {
        let check = check_recording(&recording)?;
        if args.json {
            let verdict = check.verdict_json(&recording.path);
            println!("{}", serde_json::to_string_pretty(&verdict)?);
        } else {
            println!("{}", check.verdict_text(&recording.path));
        }
        if !check.identical() {
            bail!(
                "the re-run episode differs from {}",
                recording.path.display()
            );
        }
    }
    Ok(())
}
