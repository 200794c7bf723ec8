//! `neatfield evolve`: a NEAT-for-DNF run with the paper's configuration by default.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use evolution::config::{EvolutionConfig, Preset};
use evolution::neat::population::{Evaluator, Fitness, Population};
use evolution::run::evolve::evolve;
use evolution::run::folder::{RunFolder, RunInfo, CHAMPION_FILE, EMBODIED_FILE};
use evolution::run::records::GenerationRecord;
// The protocol of a run is kept in its folder so that a resumed run scores as it started.
use evolution::study::PROTOCOL_FILE;
use evolution::Genome;
use indicatif::{ProgressBar, ProgressStyle};
use scenarios::Protocol;
use sim::evolution_fitness::{
    check_share, EmbodiedCounts, EmbodiedEvaluator, DEFAULT_EMBODIED_SHARE, DEFAULT_PREFILTER,
};
use sim::fitness::EmbodiedSettings;

use super::champion_recording::{ChampionRecorder, ChampionStreamer};
use super::options::{ClusterOptions, EpisodeOptions, SimulationOptions};

/// The embodied settings of an embodied run, kept in its folder (see `embodied_settings`).
const EMBODIED_SETTINGS_FILE: &str = "embodied.toml";

/// Options of `neatfield evolve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Evolution configuration: a built-in preset (paper, embodied, authors-code) or a TOML file
    /// read over the preset of the fitness (evolution/paper.toml, or evolution/embodied.toml with
    /// --fitness embodied): missing keys keep the preset's values.
    #[arg(long, value_name = "NAME|FILE")]
    pub config: Option<PathBuf>,
    /// Seed of the run: the same seed gives the same run on any number of threads.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: u64,
    /// Population size (overrides the configuration).
    #[arg(long)]
    pub population: Option<usize>,
    /// Largest number of generations (overrides the configuration). With --resume it extends
    /// the run: the result is exactly that of a run started with this limit.
    #[arg(long)]
    pub generations: Option<usize>,
    /// Before a run counts as a success, its candidate must also pass N further evaluations with
    /// other noise seeds (overrides stop.confirmation_evaluations; the paper: 0; an embodied
    /// run: 14, each with new random layouts).
    #[arg(long, value_name = "N")]
    pub confirm: Option<usize>,
    /// Evaluation protocol: built-in name (paper, paper-layouts, reference-code) or a protocol
    /// TOML file [default: the configuration's `protocol`, else paper; with --fitness embodied:
    /// paper-layouts].
    #[arg(long, value_name = "NAME|FILE")]
    pub protocol: Option<String>,
    /// Let the protocol's settles stop early (its named faster variant; changes scores slightly).
    #[arg(long)]
    pub settle_early: bool,
    /// What a genome is scored by: the abstract seven-objective evaluation, or closed-loop
    /// episodes (the eight Table 1 scenarios and 32 random layouts drawn for each evaluation)
    /// behind it as a pre-filter.
    #[arg(long, value_enum, default_value = "abstract")]
    pub fitness: FitnessKind,
    /// Embodied fitness: the abstract score every objective must reach before a genome runs
    /// episodes.
    #[arg(long, default_value_t = DEFAULT_PREFILTER)]
    pub prefilter: f64,
    /// Embodied fitness: the largest share of a generation's genomes that runs episodes (those
    /// that pass the pre-filter with the best abstract totals).
    #[arg(long, value_name = "SHARE", default_value_t = DEFAULT_EMBODIED_SHARE)]
    pub embodied_share: f64,
    /// Embodied fitness: a TOML file of embodied settings ([episodes], [weights], [oracle],
    /// [control], [scene]); missing keys keep the defaults. Kept in the run folder as embodied.toml.
    #[arg(long, value_name = "FILE")]
    pub embodied: Option<PathBuf>,
    /// Worker threads for evaluations (default: all cores).
    #[arg(long, value_parser = super::options::parse_threads)]
    pub threads: Option<usize>,
    /// Run folder (default: runs/<timestamp>-seed<N>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Continue the run in DIR from its last checkpoint (its configuration, seed, protocol and
    /// settings are taken from the run folder).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["config", "seed", "population", "confirm", "out", "protocol", "settle_early", "settings", "no_noise", "convolution", "fitness", "prefilter", "embodied_share", "embodied"])]
    pub resume: Option<PathBuf>,
    /// Record a closed-loop episode of every new best genome to DIR/champions/gen-NNNN.mcap
    /// (open them in Foxglove; recording does not change the run).
    #[arg(long)]
    pub record_champion: bool,
    /// The scenario recorded with --record-champion, or streamed with --live: a file or a
    /// built-in name.
    #[arg(long, value_name = "FILE|NAME", default_value = "table1-s2l1")]
    pub record_scenario: String,
    /// Serve a live view (Foxglove WebSocket) on ADDR [default: 127.0.0.1:8765]: after each
    /// generation that finds a new best genome, its episode on --record-scenario is run again
    /// and streamed at real time while the run goes on (the run is not changed).
    #[arg(
        long,
        value_name = "ADDR",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = logs::live::DEFAULT_ADDRESS
    )]
    pub live: Option<logs::LiveAddress>,
    /// Print only the final summary.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub cluster: ClusterOptions,
}

/// Genomes per job of an abstract run through the cluster: a generation of 200 makes 25 jobs
/// of a second or two each.
pub const ABSTRACT_BATCH: usize = 8;

/// The id of the run in `folder` on a cluster: the same whenever the run is resumed.
pub fn cluster_run_id(folder: &RunFolder, seed: u64) -> String {
    let path = std::fs::canonicalize(folder.dir()).unwrap_or_else(|_| folder.dir().to_path_buf());
    cluster::coordinator::run_id(format!("evolve {} {seed}", path.display()).as_bytes())
}

/// What genomes are scored by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FitnessKind {
    /// The seven-objective evaluation.
    Abstract,
    /// Closed-loop episodes, behind the abstract evaluation as a pre-filter.
    Embodied,
}

/// The abstract evaluation of an embodied run, its pre-filter: the paper's seven objectives on
/// four layouts. On the paper's single layout alone, genomes learn its three positions and then
/// miss complementary responses in episodes whose frames are 12 cm apart.
pub const EMBODIED_PROTOCOL: &str = "paper-layouts";

/// The protocol a run uses unless it names one: the paper's, or [`EMBODIED_PROTOCOL`] for an
/// embodied run.
pub fn default_protocol(embodied: bool) -> &'static str {
    if embodied {
        EMBODIED_PROTOCOL
    } else {
        scenarios::protocol::PAPER_PROTOCOL
    }
}

/// UTC date and time as YYYYmmdd-HHMMSS, for default run folder names.
pub fn timestamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rest) = ((secs / 86_400) as i64, secs % 86_400);
    // Howard Hinnant's civil-from-days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// The configuration a run of this fitness starts from: the paper's, or for an embodied run
/// evolution/embodied.toml (the paper's with the rules of runs scored by episodes).
pub fn preset(embodied: bool) -> Preset {
    if embodied {
        Preset::Embodied
    } else {
        Preset::Paper
    }
}

/// The configuration of a new run: `preset` with the file (if any) read over it, then the
/// command-line overrides, checked.
pub fn load_config(
    path: Option<&Path>,
    preset: Preset,
    population: Option<usize>,
    generations: Option<usize>,
    confirm: Option<usize>,
) -> Result<EvolutionConfig> {
    let named = path
        .filter(|p| !p.exists())
        .and_then(|p| p.to_str())
        .and_then(Preset::by_name);
    let mut config = match (named, path) {
        (Some(named), _) => EvolutionConfig::preset(named),
        (None, Some(path)) => EvolutionConfig::load_over(preset, path)?,
        (None, None) => EvolutionConfig::preset(preset),
    };
    if let Some(n) = population {
        config.population.size = n;
    }
    if let Some(n) = generations {
        config.population.generations = n;
    }
    if let Some(n) = confirm {
        config.stop.confirmation_evaluations = n;
    }
    if let Err(problems) = config.validate() {
        bail!("invalid configuration:\n  - {}", problems.join("\n  - "));
    }
    Ok(config)
}

/// A run ready to start or continue in its folder.
pub struct RunSetup {
    /// The run folder.
    pub folder: RunFolder,
    /// Its configuration.
    pub config: EvolutionConfig,
    /// What it is.
    pub info: RunInfo,
    /// The population to continue from (the initial one for a new run).
    pub population: Population,
    /// Whether it continues from a checkpoint (then it scores with the protocol kept in the folder).
    pub resumed: bool,
}

impl RunSetup {
    /// The run in `dir`, to continue from its last checkpoint.
    pub fn resume(dir: &Path) -> Result<Self> {
        let (folder, config, info, population) =
            RunFolder::open(dir).with_context(|| format!("cannot resume {}", dir.display()))?;
        Ok(Self {
            folder,
            config,
            info,
            population,
            resumed: true,
        })
    }

    /// Raises the run's generation limit to `limit` and keeps it in the folder's config.toml,
    /// so the run goes on as one started with that limit would have (the limit decides nothing
    /// else). A run that succeeded, or already ran `limit` generations, is refused.
    pub fn extend_to(&mut self, limit: usize) -> Result<()> {
        let done = self.population.generation + 1;
        let dir = self.folder.dir().display();
        if self.population.succeeded(&self.config) {
            bail!("{dir}: the run succeeded after {done} generations; there is nothing to extend");
        }
        if limit < done {
            bail!("{dir}: the run has already run {done} generations; --generations {limit} cannot shorten it");
        }
        self.config.population.generations = limit;
        self.folder.write_config(&self.config)?;
        Ok(())
    }
}

/// How a run in a folder ended.
pub struct RunEnd {
    /// The run folder.
    pub folder: RunFolder,
    /// Its configuration.
    pub config: EvolutionConfig,
    /// The final population.
    pub population: Population,
    /// Seconds the generations of this call took.
    pub elapsed_s: f64,
    /// Whether genomes were scored by episodes.
    pub embodied: bool,
}

/// Runs (or continues) the run of `setup` to its end on `threads` worker threads (0: all cores),
/// or with `cluster`, its evaluations on the cluster's workers. `on_start` hears the protocol name and the thread count once everything is ready;
/// `on_generation` hears each generation's record, a one-line report of it and the population
/// (after its checkpoint).
pub fn run_in_folder(
    setup: RunSetup,
    threads: usize,
    cluster: Option<&cluster::Coordinator>,
    on_start: impl FnOnce(&str, usize),
    mut on_generation: impl FnMut(&GenerationRecord, &str, &Population) + Send,
) -> Result<RunEnd> {
    let RunSetup {
        folder,
        config,
        info,
        mut population,
        resumed,
    } = setup;
    // A resumed run evaluates exactly as it started: the protocol is the copy kept in the run
    // folder, settle-early and the settings come from run.json.
    let kept = folder.path(PROTOCOL_FILE);
    let mut protocol = if resumed && kept.exists() {
        Protocol::load(&kept)?
    } else {
        Protocol::resolve(&info.protocol)?
    };
    if !resumed {
        let text = toml::to_string(&protocol).context("cannot write the protocol")?;
        std::fs::write(&kept, text).with_context(|| format!("cannot write {}", kept.display()))?;
    }
    protocol.settle_early.enabled |= info.settle_early;
    let settings = info.settings;
    let episode_settings = match info.fitness.as_str() {
        "abstract" => None,
        "embodied" => Some(embodied_settings(&folder, resumed)?),
        other => bail!("run.json: unknown fitness `{other}` (abstract or embodied)"),
    };
    let prefilter = info.prefilter.unwrap_or(DEFAULT_PREFILTER);
    // Workers stop a staged pre-filter where this process would.
    let floor = episode_settings
        .as_ref()
        .and_then(|e| e.episodes.staged_prefilter.then_some(prefilter));
    let cluster_evaluator = cluster.map(|c| {
        cluster::ClusterEvaluator::new(c, protocol.clone(), settings, ABSTRACT_BATCH)
            .with_floor(floor)
    });
    let embodied = match episode_settings {
        None => None,
        Some(episode_settings) => {
            let evaluator =
                EmbodiedEvaluator::new(protocol.clone(), settings, episode_settings, prefilter)?;
            let evaluator = match info.embodied_share {
                Some(share) => evaluator.with_max_share(share)?,
                None => evaluator,
            };
            Some(match (cluster, &cluster_evaluator) {
                (Some(c), Some(remote)) => evaluator.with_runner(c, Some(remote as &dyn Evaluator)),
                _ => evaluator,
            })
        }
    };
    let abstract_evaluator = |genome: &Genome, seed: u64| -> Fitness {
        cluster::work::abstract_fitness(genome, &protocol, &settings, seed, None)
    };
    if let Some(c) = cluster {
        c.set_generation(population.generation as u64);
    }
    let evaluator: &dyn Evaluator = match (&embodied, &cluster_evaluator) {
        (Some(e), _) => e,
        (None, Some(c)) => c,
        (None, None) => &abstract_evaluator,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start worker threads")?;
    on_start(&protocol.name, pool.current_num_threads());
    let start = Instant::now();
    pool.install(|| {
        evolve(
            &mut population,
            &config,
            evaluator,
            Some(&folder),
            |record, population| {
                let rate = config.population.size as f64 / record.wall_time_s.max(1e-9);
                let mut line = format!(
                    "best {:.4} mean {:.4} species {:>3} hidden {} couplings {:>2} {:.0} eval/s",
                    record.best_fitness,
                    record.mean_fitness,
                    record.species,
                    record.champion_hidden_fields,
                    record.champion_enabled_couplings,
                    rate
                );
                if let Some(e) = &embodied {
                    let counts = e.take_counts();
                    // The champion's pooled record shows how far the run is from its stop rule,
                    // which asks for a credible record, not one lucky evaluation.
                    let champion = population
                        .champion
                        .as_ref()
                        .and_then(|c| c.fitness.evidence.map(|e| (e, c.confirmed)));
                    let mut entry = serde_json::json!({
                        "generation": record.generation,
                        "genomes": counts.genomes,
                        "embodied": counts.embodied,
                        "saved": counts.saved,
                        "beyond_share": counts.beyond_share,
                        "episodes": counts.episodes,
                        "confirmation_episodes": counts.confirmation_episodes,
                        "abstract_s": counts.abstract_s,
                        "episodes_s": counts.episodes_s,
                        "confirmations_s": counts.confirmations_s,
                    });
                    if let Some((evidence, confirmed)) = champion {
                        entry["champion_episodes"] = evidence.trials.into();
                        entry["champion_right"] = evidence.successes.into();
                        entry["champion_confirmed"] = confirmed.into();
                    }
                    if let Err(error) = folder.append_line(EMBODIED_FILE, &entry) {
                        eprintln!("warning: {error}");
                    }
                    line.push_str(&format!(
                        ", {} genomes ran {} episodes",
                        counts.embodied, counts.episodes
                    ));
                    if let Some((evidence, _)) = champion {
                        line.push_str(&format!(
                            "; champion right in {} of {} episodes",
                            evidence.successes, evidence.trials
                        ));
                    }
                }
                if let Some(c) = cluster {
                    c.set_generation(record.generation as u64 + 1);
                }
                on_generation(record, &line, population);
            },
        )
    })?;
    Ok(RunEnd {
        folder,
        config,
        population,
        elapsed_s: start.elapsed().as_secs_f64(),
        embodied: embodied.is_some(),
    })
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    // The live view's port is taken first: a busy one must fail before a run folder is made.
    let live = args.live.map(super::options::start_live).transpose()?;
    let setup = match &args.resume {
        Some(dir) => {
            let mut setup = RunSetup::resume(dir)?;
            if let Some(limit) = args.generations {
                setup.extend_to(limit)?;
            }
            setup
        }
        None => {
            let embodied = args.fitness == FitnessKind::Embodied;
            if !embodied && args.embodied.is_some() {
                bail!("--embodied sets the settings of closed-loop episodes: it needs --fitness embodied");
            }
            let episodes = EpisodeOptions {
                embodied: args.embodied.clone(),
            }
            .settings()?;
            if let (Some(_), Some(file)) = (episodes.episodes.confirmations, &args.embodied) {
                bail!(
                    "{}: episodes.confirmations is no longer an episode setting: the evolution \
                     configuration's stop.confirmation_evaluations (--config, or --confirm N) sets it",
                    file.display()
                );
            }
            let config = load_config(
                args.config.as_deref(),
                preset(embodied),
                args.population,
                args.generations,
                args.confirm,
            )?;
            if embodied && !(0.0..=1.0).contains(&args.prefilter) {
                bail!("--prefilter must be in [0, 1], not {}", args.prefilter);
            }
            if embodied {
                check_share(args.embodied_share).context("--embodied-share")?;
            }
            let info = RunInfo {
                seed: args.seed,
                fitness: if embodied { "embodied" } else { "abstract" }.to_string(),
                prefilter: embodied.then_some(args.prefilter),
                embodied_share: embodied.then_some(args.embodied_share),
                protocol: args
                    .protocol
                    .clone()
                    .or_else(|| config.protocol.clone())
                    .unwrap_or_else(|| default_protocol(embodied).to_string()),
                settle_early: args.settle_early,
                settings: args.simulation.settings()?,
                version: env!("CARGO_PKG_VERSION").to_string(),
            };
            let dir = args.out.clone().unwrap_or_else(|| {
                PathBuf::from(format!("runs/{}-seed{}", timestamp(), args.seed))
            });
            let folder = RunFolder::create(&dir, &config, &info)?;
            if embodied {
                write_embodied_settings(&folder, &episodes)?;
            }
            let population = Population::new(&config, args.seed);
            RunSetup {
                folder,
                config,
                info,
                population,
                resumed: false,
            }
        }
    };
    // A new champion is shown in the episodes of the run's own settings.
    let shown_settings = match setup.info.fitness.as_str() {
        "embodied" if setup.folder.path(EMBODIED_SETTINGS_FILE).exists() => {
            read_embodied_settings(&setup.folder.path(EMBODIED_SETTINGS_FILE))?
        }
        _ => EmbodiedSettings::default(),
    };
    let recorder = if args.record_champion {
        Some(ChampionRecorder::new(
            &args.record_scenario,
            setup.folder.dir(),
            setup.info.settings,
            shown_settings.clone(),
            setup.info.seed,
        )?)
    } else {
        None
    };
    let mut streamer = match live {
        Some(server) => Some(ChampionStreamer::new(
            &args.record_scenario,
            server,
            setup.info.settings,
            shown_settings,
            setup.info.seed,
        )?),
        None => None,
    };
    let interactive = std::io::stderr().is_terminal() && !args.quiet;
    let quiet = args.quiet;
    let heading = format!(
        "run {} (seed {}, population {}, up to {} generations",
        setup.folder.dir().display(),
        setup.info.seed,
        setup.config.population.size,
        setup.config.population.generations,
    );
    let (generations, first) = (
        setup.config.population.generations,
        setup.population.generation,
    );
    // Made once the run is ready, so that an error before it leaves no bar on the screen.
    let bar: std::sync::OnceLock<ProgressBar> = std::sync::OnceLock::new();
    let coordinator = args
        .cluster
        .coordinator(cluster_run_id(&setup.folder, setup.info.seed), quiet)?;
    let end = run_in_folder(
        setup,
        args.threads.unwrap_or(0),
        coordinator.as_ref(),
        |protocol, threads| {
            if interactive {
                let b = ProgressBar::new(generations as u64);
                b.set_style(
                    ProgressStyle::with_template(
                        "{bar:30} gen {pos}/{len} {msg} [{elapsed_precise}]",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                b.set_position(first as u64);
                let _ = bar.set(b);
            }
            if !quiet {
                eprintln!("{heading}, protocol `{protocol}`, {threads} threads)");
            }
        },
        |record, line, population| {
            match bar.get() {
                Some(bar) => {
                    bar.set_position(record.generation as u64 + 1);
                    bar.set_message(line.to_string());
                }
                None if !quiet => eprintln!("generation {:>3}: {line}", record.generation),
                None => {}
            }
            if let Some(streamer) = streamer.as_mut() {
                streamer.after_generation(population);
            }
            if let Some(file) = recorder
                .as_ref()
                .and_then(|r| r.after_generation(population))
            {
                if !quiet {
                    let message = format!("recorded the new champion: {}", file.display());
                    match bar.get() {
                        Some(bar) => bar.println(message),
                        None => eprintln!("{message}"),
                    }
                }
            }
        },
    )?;
    if let Some(bar) = bar.get() {
        bar.finish_and_clear();
    }
    if let Some(streamer) = streamer.as_mut() {
        streamer.finish();
    }
    if let Some(c) = coordinator {
        let dropped = c.finish()?;
        if !quiet && dropped.duplicates + dropped.stale > 0 {
            eprintln!(
                "cluster: {} repeated and {} stale result(s) dropped",
                dropped.duplicates, dropped.stale
            );
        }
    }
    let RunEnd {
        folder,
        config,
        population,
        elapsed_s,
        embodied,
    } = end;
    let success = population.succeeded(&config);
    let champion = population
        .champion
        .as_ref()
        .context("the run produced no champion")?;
    // A resumed run reports its whole wall time, not only this call's.
    let total_s: f64 = evolution::study::read_generations(folder.dir())
        .map(|records| records.iter().map(|r| r.wall_time_s).sum())
        .unwrap_or(elapsed_s);
    let elapsed = if total_s > elapsed_s + 0.05 {
        format!("{elapsed_s:.1} s now, {total_s:.1} s in all")
    } else {
        format!("{elapsed_s:.1} s")
    };
    println!(
        "{} after {} generations ({} evaluations, {elapsed}): champion of generation {} with {} hidden fields and {} enabled couplings, total {:.4}, objectives [{}]",
        if success { "success" } else { "no success" },
        population.generation + 1,
        population.evaluations,
        champion.generation,
        champion.genome.hidden_count(),
        champion.genome.enabled_count(),
        champion.fitness.total,
        champion.fitness.objectives.iter().map(|o| format!("{o:.3}")).collect::<Vec<_>>().join(", ")
    );
    if embodied {
        let totals = embodied_totals(&folder.path(EMBODIED_FILE));
        println!(
            "episodes: {} run for {} genomes ({} of them confirmations); {} of {} genomes ({:.1}%) ran none ({} of them passed the pre-filter but were beyond the generation's share)",
            totals.episodes,
            totals.embodied,
            totals.confirmation_episodes,
            totals.saved,
            totals.genomes,
            100.0 * totals.saved as f64 / totals.genomes.max(1) as f64,
            totals.beyond_share
        );
    }
    println!("champion: {}", folder.path(CHAMPION_FILE).display());
    Ok(())
}

/// The embodied settings of a run: the defaults, written to the folder's `embodied.toml` when
/// the run starts and read from it when it resumes, so that a resumed run scores as it started.
/// A folder whose settings predate welded grasps (`scene.skills.weld_grasp`) was scored by
/// another fitness and is refused rather than continued under this one.
fn embodied_settings(folder: &RunFolder, resumed: bool) -> Result<EmbodiedSettings> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    if resumed {
        let earlier = |key: &str, why: &str| {
            anyhow!(
                "{} was made by an earlier neatfield whose embodied fitness differs (no {key} in \
                 {}: {why}): resume it with that version, or start a new run",
                folder.path(".").display(),
                EMBODIED_SETTINGS_FILE
            )
        };
        let no_weld = || {
            earlier(
                "scene.skills.weld_grasp",
                "its grasps held by friction alone",
            )
        };
        if !path.exists() {
            return Err(no_weld());
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let invalid = || format!("{}: not valid embodied settings", path.display());
        let table: toml::Table = toml::from_str(&text).with_context(invalid)?;
        // The newest keys of the settings: a folder without one was scored (or confirmed)
        // differently.
        let has = |section: &str, sub: Option<&str>, key: &str| {
            let table = table.get(section);
            let table = match sub {
                Some(sub) => table.and_then(|t| t.get(sub)),
                None => table,
            };
            table.and_then(|t| t.get(key)).is_some()
        };
        let welded = has("scene", Some("skills"), "weld_grasp");
        let fidelity = has("episodes", None, "dynamics");
        let staged = has("episodes", None, "staged_prefilter");
        let settings: EmbodiedSettings =
            toml::Value::Table(table).try_into().with_context(invalid)?;
        if !welded {
            return Err(no_weld());
        }
        if !fidelity {
            return Err(earlier(
                "episodes.dynamics",
                "every episode of its selection ran the multibody arm",
            ));
        }
        if !staged {
            return Err(earlier(
                "episodes.staged_prefilter",
                "its pre-filter evaluated every genome whole",
            ));
        }
        return Ok(settings);
    }
    // A new run from `neatfield evolve` has its settings written already (from --embodied).
    if path.exists() {
        return read_embodied_settings(&path);
    }
    let settings = EmbodiedSettings::default();
    write_embodied_settings(folder, &settings)?;
    Ok(settings)
}

/// The embodied settings of a run folder's file.
fn read_embodied_settings(path: &std::path::Path) -> Result<EmbodiedSettings> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    toml::from_str(&text)
        .with_context(|| format!("{}: not valid embodied settings", path.display()))
}

/// Keeps an embodied run's settings in its folder.
fn write_embodied_settings(folder: &RunFolder, settings: &EmbodiedSettings) -> Result<()> {
    let path = folder.path(EMBODIED_SETTINGS_FILE);
    let text = toml::to_string(settings).context("cannot write the embodied settings")?;
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The counts of every generation in an embodied run's `embodied.jsonl`, summed.
fn embodied_totals(path: &std::path::Path) -> EmbodiedCounts {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut totals = EmbodiedCounts::default();
    for value in text
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
    {
        let get = |k: &str| value.get(k).and_then(|v| v.as_u64()).unwrap_or(0) as usize;
        totals.genomes += get("genomes");
        totals.embodied += get("embodied");
        totals.saved += get("saved");
        totals.beyond_share += get("beyond_share");
        totals.episodes += get("episodes");
        totals.confirmation_episodes += get("confirmation_episodes");
    }
    totals
}
