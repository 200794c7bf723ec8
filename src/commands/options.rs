//! Options shared by the commands that simulate fields.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use controller::{ConvolutionMethod, DnfSettings};

/// What genomes are scored by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FitnessOption {
    /// The seven-objective evaluation.
    Abstract,
    /// Closed-loop episodes, behind the abstract evaluation as a pre-filter.
    Embodied,
}

impl From<FitnessOption> for jobs::FitnessKind {
    fn from(f: FitnessOption) -> Self {
        match f {
            FitnessOption::Abstract => jobs::FitnessKind::Abstract,
            FitnessOption::Embodied => jobs::FitnessKind::Embodied,
        }
    }
}

/// Numerical settings of the field simulation.
#[derive(Debug, Args)]
pub struct SimulationOptions {
    /// TOML file with DNF settings (size, dx, dt, noise_strength, noise, bump_threshold,
    /// sigmoid_shift, support_sigmas, convolution); missing keys keep the reference defaults.
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Simulate without noise (deterministic whatever the seed).
    #[arg(long)]
    pub no_noise: bool,
    /// Override the convolution method: direct (over the truncated kernel support) or fft
    /// (spectral, with rustfft); see the README's Performance section.
    #[arg(long, value_name = "METHOD", value_parser = settings_name::<ConvolutionMethod>)]
    pub convolution: Option<ConvolutionMethod>,
}

impl SimulationOptions {
    /// Whether any of the options was given.
    pub fn given(&self) -> bool {
        self.settings.is_some() || self.no_noise || self.convolution.is_some()
    }

    /// The effective settings.
    pub fn settings(&self) -> Result<DnfSettings> {
        let mut settings = match &self.settings {
            None => DnfSettings::default(),
            Some(path) => DnfSettings::load(path)?,
        };
        if self.no_noise {
            settings.noise = false;
        }
        if let Some(c) = self.convolution {
            settings.convolution = c;
        }
        settings.validate().context("DNF settings")?;
        Ok(settings)
    }
}

/// The task a command runs (`--task`).
#[derive(Debug, Args)]
pub struct TaskOption {
    /// The task: packing (the paper's, the default) or another registered one (`neatfield
    /// --help` lists them); a command given a genome takes the genome's task.
    #[arg(long, value_name = "NAME", value_parser = parse_task)]
    pub task: Option<&'static dyn sim::Task>,
}

/// A registered task by name.
fn parse_task(name: &str) -> std::result::Result<&'static dyn sim::Task, tasks::UnknownTask> {
    tasks::by_name(name)
}

impl TaskOption {
    /// The task asked for, else the default.
    pub fn task(&self) -> &'static dyn sim::Task {
        self.task.unwrap_or_else(tasks::default_task)
    }

    /// The task of `genome` (the one whose ports it has), refused if `--task` names another.
    pub fn for_genome(&self, genome: &evolution::genome::Genome) -> Result<&'static dyn sim::Task> {
        Ok(tasks::for_genome(self.task, &genome.interface)?)
    }
}

/// The settings of closed-loop episodes (scene, control loop, oracle, fitness weights, episode set).
#[derive(Debug, Args)]
pub struct EpisodeOptions {
    /// TOML file with embodied settings ([scene], [control], [oracle], [weights], [episodes]),
    /// for example a run folder's embodied.toml; missing keys keep the task's defaults.
    #[arg(long = "embodied", value_name = "FILE")]
    pub embodied: Option<PathBuf>,
}

impl EpisodeOptions {
    /// The effective settings for `task`.
    pub fn settings(&self, task: &dyn sim::Task) -> Result<sim::fitness::EmbodiedSettings> {
        match &self.embodied {
            None => Ok(task.default_settings()),
            Some(path) => Ok(jobs::embodied_settings::read_embodied_settings_over(
                path,
                &task.default_settings(),
            )?),
        }
    }
}

/// The robot and its fidelity, overriding `scene.robot` of the settings.
#[derive(Debug, Args)]
pub struct RobotOptions {
    /// The robot: a shipped one (iiwa14-rg2-primitive, iiwa14-rg2-published) or a robot
    /// profile file (docs/robots.md) [default: the settings' scene.robot.model, else
    /// iiwa14-rg2-primitive].
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
    /// How the arm is simulated: multibody (effort-limited motors) or kinematic (links follow
    /// the commanded motion) [default: the scene settings' scene.robot.dynamics (--embodied
    /// FILE, where the command has it), else multibody].
    #[arg(long, value_name = "MODEL", value_parser = settings_name::<sim::ArmDynamics>)]
    pub dynamics: Option<sim::ArmDynamics>,
}

impl RobotOptions {
    /// Applies the options given to the scene settings.
    pub fn apply(&self, scene: &mut sim::SceneSettings) {
        if let Some(robot) = &self.robot {
            scene.robot.model = robot.clone();
        }
        if let Some(d) = self.dynamics {
            scene.robot.dynamics = d;
        }
    }
}

/// The live view: the episode's topics served to a Foxglove viewer while it runs.
#[derive(Debug, Args)]
pub struct LiveOptions {
    /// Serve the live view over the Foxglove WebSocket protocol (in Foxglove: Open connection >
    /// Foxglove WebSocket, ws://127.0.0.1:8765) on ADDR (HOST:PORT or PORT; 0: a free port)
    /// [default: 127.0.0.1:8765; binds other interfaces only when given one].
    #[arg(
        long,
        value_name = "ADDR",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = logs::live::DEFAULT_ADDRESS
    )]
    pub live: Option<logs::LiveAddress>,
    /// With --live: simulated seconds per wall-clock second (0: as fast as it runs) [default: 1].
    #[arg(long, value_name = "X", requires = "live")]
    pub speed: Option<f64>,
}

impl LiveOptions {
    /// The pace asked for: none for as fast as it runs.
    pub fn speed(&self) -> Result<Option<f64>> {
        Ok(logs::live::pace(self.speed)?)
    }

    /// Starts the server if --live was given, saying where it listens (on stderr).
    pub fn start(&self) -> Result<Option<std::sync::Arc<logs::LiveServer>>> {
        self.live.map(start_live).transpose()
    }
}

/// Starts a live view on `address`, saying where it listens (on stderr).
pub fn start_live(address: logs::LiveAddress) -> Result<std::sync::Arc<logs::LiveServer>> {
    let server = logs::LiveServer::start(address)?;
    eprintln!(
        "live view on {} (Foxglove: Open connection > Foxglove WebSocket)",
        server.url()
    );
    Ok(server)
}

/// At the end of a live view: on a terminal, keeps serving the last scene until Enter.
pub fn hold_live(server: &logs::LiveServer) {
    use std::io::IsTerminal;
    if std::io::stdin().is_terminal() {
        eprintln!("the live view keeps the last scene; press Enter to stop serving");
        let mut line = String::new();
        let _ = std::io::stdin().read_line(&mut line);
    }
    server.stop();
}

/// Evaluation through NATS JetStream workers (`neatfield worker`): the command coordinates.
#[derive(Args)]
pub struct ClusterOptions {
    /// Evaluate on NATS JetStream workers through the server at URL (nats://host:4222, or
    /// tls://...; a user:password@ or token@ in it if the server asks): the command publishes
    /// the jobs and goes on as a local run would. Credentials are never printed or written.
    #[arg(long, value_name = "URL")]
    pub nats: Option<String>,
    /// With --nats: threads on which this command runs jobs itself too.
    #[arg(long, value_name = "N", default_value_t = 0, requires = "nats")]
    pub local_threads: usize,
    /// With --nats: end with an error after this many seconds without any result
    /// [default: wait for ever].
    #[arg(long, value_name = "SECONDS", requires = "nats")]
    pub nats_timeout: Option<f64>,
    /// With --nats: the prefix of the streams, subjects and consumers (so that two projects can
    /// share a server); workers must use the same.
    #[arg(long, value_name = "NAME", default_value = "neatfield")]
    pub nats_prefix: String,
    /// With --nats: a NATS credentials file.
    #[arg(long, value_name = "FILE", requires = "nats")]
    pub nats_creds: Option<PathBuf>,
    /// With --nats: root certificates (PEM) to trust for a tls:// server, beside the system's.
    #[arg(long, value_name = "FILE", requires = "nats")]
    pub nats_ca: Option<PathBuf>,
}

impl std::fmt::Debug for ClusterOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClusterOptions")
            .field("nats", &self.nats.as_deref().map(cluster::connect::redact))
            .field("local_threads", &self.local_threads)
            .field("nats_timeout", &self.nats_timeout)
            .field("nats_prefix", &self.nats_prefix)
            .field("nats_creds", &self.nats_creds.as_ref().map(|_| "<file>"))
            .field("nats_ca", &self.nats_ca)
            .finish()
    }
}

impl ClusterOptions {
    /// The server options, with --nats.
    pub fn nats_options(&self) -> Result<Option<cluster::NatsOptions>> {
        let Some(url) = &self.nats else {
            return Ok(None);
        };
        let timeout = cluster::connect::timeout(self.nats_timeout)?;
        Ok(Some(cluster::NatsOptions {
            url: url.clone(),
            creds: self.nats_creds.clone(),
            ca: self.nats_ca.clone(),
            prefix: self.nats_prefix.clone(),
            timeout,
        }))
    }

    /// The options of a coordinator for run `run` (an id that tells it apart from other
    /// runs), with --nats.
    pub fn coordinator_options(
        &self,
        run: String,
        quiet: bool,
    ) -> Result<Option<cluster::CoordinatorOptions>> {
        Ok(self
            .nats_options()?
            .map(|nats| cluster::CoordinatorOptions {
                nats,
                run,
                local_threads: self.local_threads,
                quiet,
            }))
    }

    /// A coordinator for run `run` (an id that tells it apart from other runs), with --nats.
    pub fn coordinator(&self, run: String, quiet: bool) -> Result<Option<cluster::Coordinator>> {
        let Some(options) = self.coordinator_options(run, quiet)? else {
            return Ok(None);
        };
        let shown = options.nats.shown_url();
        let coordinator = cluster::Coordinator::connect(options)?;
        if !quiet {
            eprintln!(
                "coordinating run {} (attempt {}) through {shown}, {} local thread(s)",
                coordinator.run_id(),
                coordinator.attempt(),
                self.local_threads
            );
        }
        Ok(Some(coordinator))
    }
}

/// A value by its name in the settings files (`fft`, `kinematic`); a wrong one is told the
/// names there are.
fn settings_name<T: serde::de::DeserializeOwned>(text: &str) -> anyhow::Result<T> {
    use serde::de::IntoDeserializer;
    let name: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        text.into_deserializer();
    Ok(T::deserialize(name)?)
}

/// A seed: a whole number from 0 to 2^64 - 1 (a negative one is named as such, not taken for an
/// option).
pub fn parse_seed(text: &str) -> anyhow::Result<u64> {
    text.trim().parse::<u64>().map_err(|_| {
        anyhow::anyhow!(
            "`{text}` is not a seed: a seed is a whole number from 0 to {}",
            u64::MAX
        )
    })
}

/// A thread count of at least 1 (leave the option out to use every core).
pub fn parse_threads(text: &str) -> anyhow::Result<usize> {
    match text.trim().parse::<usize>() {
        Ok(0) => {
            anyhow::bail!("0 threads: give at least 1, or leave --threads out to use every core")
        }
        Ok(n) => Ok(n),
        Err(_) => anyhow::bail!("`{text}` is not a thread count (a whole number, at least 1)"),
    }
}
