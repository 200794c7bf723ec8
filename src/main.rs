//! `neatfield`: evolve, evaluate and inspect Dynamic Neural Field controllers.

mod commands;

use clap::{Parser, Subcommand};

/// Evolves Dynamic Neural Field controllers with NEAT for human-robot joint action.
#[derive(Parser)]
#[command(name = "neatfield", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evolve DNF architectures with NEAT (the paper's configuration by default).
    Evolve(commands::evolve::Args),
    /// Many independent runs (resumable), then summary.json, summary.md and the figures.
    Experiment(commands::experiment::Args),
    /// Draw the figures of a run folder or an experiment folder again (PNG and SVG).
    Plot(commands::plot::Args),
    /// Score a genome with the seven-objective evaluation (or another protocol).
    Evaluate(commands::evaluate::Args),
    /// Run a genome's architecture from rest under fixed stimuli and print every field.
    Simulate(commands::simulate::Args),
    /// Print a genome's topology and parameters, or Graphviz DOT of its architecture.
    Inspect(commands::inspect::Args),
    /// Convert the authors' dnf-composer JSON into the neatfield genome format.
    Import(commands::import::Args),
    /// Measure evaluations per second on one thread and on all cores.
    Bench(commands::bench::Args),
    /// Run one scripted episode in the physics scene (no controller) and report what happened.
    Scene(commands::scene::Args),
    /// Run one closed-loop episode of a genome's controller and judge every robot response.
    #[command(after_long_help = commands::legend::EPISODE)]
    Episode(commands::episode::Args),
    /// Judge a genome's controller on many random layouts; exit 1 if any response is wrong.
    #[command(after_long_help = commands::legend::REGRESS)]
    Regress(commands::regress::Args),
    /// Read a recorded episode (MCAP) back: print it, check it by running it again, or plot it.
    Replay(commands::replay::Args),
    /// Write a recording cut by a crash as a finished MCAP file (summary and index) to open in
    /// viewers that need them: `neatfield repair CUT.mcap -o FIXED.mcap`.
    #[command(visible_alias = "recover")]
    Repair(commands::repair::Args),
    /// Evaluate the jobs of coordinators (`--nats` on evolve, regress, experiment) from NATS.
    Worker(commands::worker::Args),
}

/// A reader that stops early (`neatfield inspect g.json | head`) ends the program quietly, as it
/// ends any Unix tool, instead of making the next `println!` panic on a closed pipe. Rust
/// ignores SIGPIPE by default; this puts the default action back.
#[cfg(unix)]
fn end_quietly_on_a_closed_pipe() {
    // SAFETY: called first thing in main, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Prints clap's message, with a hint where a mistake is a known one, and exits as clap would.
fn exit_on_parse_error(error: clap::Error) -> ! {
    if error.kind() == clap::error::ErrorKind::UnknownArgument {
        let args: Vec<String> = std::env::args().collect();
        // `--live 9000`: the address of an option with an optional value must follow `=`.
        if let Some(pair) = args
            .windows(2)
            .find(|w| w[0] == "--live" && !w[1].starts_with('-'))
        {
            eprint!("{}", error.render());
            eprintln!(
                "\nhint: --live takes its address after `=`: --live={} (alone, --live serves {})",
                pair[1],
                logs::live::DEFAULT_ADDRESS
            );
            std::process::exit(2);
        }
    }
    error.exit()
}

fn main() {
    #[cfg(unix)]
    end_quietly_on_a_closed_pipe();
    let cli = Cli::try_parse().unwrap_or_else(|error| exit_on_parse_error(error));
    let result = match cli.command {
        Command::Evolve(args) => commands::evolve::run(args),
        Command::Experiment(args) => commands::experiment::run(args),
        Command::Plot(args) => commands::plot::run(args),
        Command::Inspect(args) => commands::inspect::run(args),
        Command::Evaluate(args) => commands::evaluate::run(args),
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Import(args) => commands::import::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Scene(args) => commands::scene::run(args),
        Command::Episode(args) => commands::episode::run(args),
        Command::Regress(args) => commands::regress::run(args),
        Command::Replay(args) => commands::replay::run(args),
        Command::Repair(args) => commands::repair::run(args),
        Command::Worker(args) => commands::worker::run(args),
    };
    if let Err(error) = result {
        // Each cause said once: the libraries' errors spell out their cause and return it too.
        eprintln!("error: {}", jobs::said_once(error.as_ref()));
        std::process::exit(1);
    }
}
