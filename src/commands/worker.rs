//! `neatfield worker`: evaluates the jobs of coordinators (`--nats` on evolve, regress,
//! experiment) pulled from a NATS JetStream work queue, until Ctrl-C.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Result};
use cluster::{BuildDigest, NatsOptions, WorkerOptions};

/// Options of `neatfield worker`.
#[derive(clap::Args)]
pub struct Args {
    /// The NATS server (nats://host:4222, or tls://...; a user:password@ or token@ in it if the
    /// server asks).
    #[arg(long, value_name = "URL")]
    pub nats: String,
    /// Jobs run at once, one per thread [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// The name coordinators show [default: <host>-<process id>].
    #[arg(long)]
    pub name: Option<String>,
    /// The prefix of the streams, subjects and consumers (the coordinators' --nats-prefix).
    #[arg(long, value_name = "NAME", default_value = "neatfield")]
    pub nats_prefix: String,
    /// A NATS credentials file.
    #[arg(long, value_name = "FILE")]
    pub nats_creds: Option<PathBuf>,
    /// Root certificates (PEM) to trust for a tls:// server, beside the system's.
    #[arg(long, value_name = "FILE")]
    pub nats_ca: Option<PathBuf>,
    /// Seconds between status lines.
    #[arg(long, value_name = "SECONDS", default_value_t = 5.0)]
    pub status_every: f64,
    /// Tests only: claim to be a build of this commit, to see jobs refused.
    #[arg(long, hide = true, value_name = "COMMIT")]
    pub claim_commit: Option<String>,
    /// Tests only: right after storing the Nth result, stop without acknowledging its job, as a
    /// worker that dies between the two would.
    #[arg(long, hide = true, value_name = "N")]
    pub vanish_after: Option<u64>,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let threads = match args.threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if !(args.status_every > 0.0 && args.status_every.is_finite()) {
        bail!("--status-every must be a positive number of seconds");
    }
    let name = args
        .name
        .unwrap_or_else(cluster::names::default_worker_name);
    cluster::names::check_token("--name", &name)?;
    let mut build = BuildDigest::current();
    if let Some(commit) = args.claim_commit {
        build.commit = commit;
    }
    let options = WorkerOptions {
        nats: NatsOptions {
            url: args.nats,
            creds: args.nats_creds,
            ca: args.nats_ca,
            prefix: args.nats_prefix,
            timeout: None,
        },
        threads,
        name,
        build,
        status_every: Duration::from_secs_f64(args.status_every),
        vanish_after: args.vanish_after,
    };
    cluster::worker::run_worker(options)?;
    Ok(())
}
