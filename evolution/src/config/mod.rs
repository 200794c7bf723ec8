//! The experiment configuration: every rate, bound, step and coefficient of NEAT for DNFs, with
//! the paper's values as defaults, read from TOML with every key checked.
//!
//! Defaults follow the paper (see `paper.toml` beside this crate's manifest, which spells them
//! all out). What the authors' code did differently is reachable through [`Quirks`], never the
//! default.

use std::path::Path;

use controller::KernelSpec;
use serde::{Deserialize, Serialize};

mod check;
mod error;
mod selection;

use check::Checker;
pub use error::ConfigError;
pub use selection::{SelectionConfig, SelectionMode};

/// The paper's configuration, written out with a comment per key.
pub const PAPER_TOML: &str = include_str!("../../paper.toml");

/// The configuration of embodied runs: the keys in which it differs from the paper's.
pub const EMBODIED_TOML: &str = include_str!("../../embodied.toml");

/// The authors' code: the keys in which it differs from the paper's text.
pub const AUTHORS_CODE_TOML: &str = include_str!("../../authors-code.toml");

/// A built-in configuration a run starts from; a user's file is read over it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// The paper's configuration (`paper.toml`), for runs scored by the abstract evaluation.
    Paper,
    /// The paper's with the rules of embodied runs (`embodied.toml`).
    Embodied,
    /// The paper's with every documented difference of the authors' code (`authors-code.toml`).
    AuthorsCode,
}

impl Preset {
    /// The preset's file name beside this crate's manifest.
    pub fn file_name(self) -> &'static str {
        match self {
            Preset::Paper => "paper.toml",
            Preset::Embodied => "embodied.toml",
            Preset::AuthorsCode => "authors-code.toml",
        }
    }

    /// Every preset, in the order `--help` lists them.
    pub const ALL: [Preset; 3] = [Preset::Paper, Preset::Embodied, Preset::AuthorsCode];

    /// The name `--config NAME` selects it by: its file name without `.toml`.
    pub fn name(self) -> &'static str {
        self.file_name().trim_end_matches(".toml")
    }

    /// The preset called `name`, if there is one.
    pub fn by_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The preset's TOML text (compiled in).
    pub fn text(self) -> &'static str {
        match self {
            Preset::Paper => PAPER_TOML,
            Preset::Embodied => EMBODIED_TOML,
            Preset::AuthorsCode => AUTHORS_CODE_TOML,
        }
    }

    /// The preset's keys as a TOML table (paper.toml's defaults under it).
    fn table(self) -> toml::Table {
        // Both files are compiled in and parsed by the tests, so this cannot fail at run time.
        toml::from_str(self.text()).unwrap_or_default()
    }
}

/// `over`'s keys replace `base`'s, table by table. A table with a `type` (a kernel) is one
/// value and replaces the one below whole: a Mexican hat takes none of a Gaussian's keys.
fn layer(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(below)), toml::Value::Table(above))
                if !above.contains_key("type") =>
            {
                layer(below, above)
            }
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// Share of each species the authors' selection loop kept (it dropped about 44% instead of 80%).
pub const CODE_SURVIVAL_FRACTION: f64 = 0.56;

/// Below this many coupling genes the authors' code set N = 1 (quirk `distance_counts_couplings_only`).
pub const CODE_SMALL_GENOME_COUPLINGS: usize = 20;

/// Everything an evolution run needs to know besides its seed and its evaluation protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EvolutionConfig {
    /// The evaluation protocol a run uses when the command line names none (unset: the
    /// fitness's default, `paper` or `paper-layouts`). Written first: a TOML key must precede
    /// the tables.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub protocol: Option<String>,
    /// Whether the protocol's settles may stop early once the fields have converged (unset: no,
    /// unless the command line asks for it). No preset sets it: in embodied runs it halved the
    /// pre-filter's cost but delayed the first genome past it (docs/embodied-evolution.md).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub settle_early: bool,
    /// Population size and generation limit.
    pub population: PopulationConfig,
    /// Compatibility distance and species threshold.
    pub speciation: SpeciationConfig,
    /// Selection, elitism, stagnation and plateau rules.
    pub reproduction: ReproductionConfig,
    /// When a run has succeeded.
    pub stop: StopConfig,
    /// Settings of newly created fields that evolution does not mutate.
    pub new_genome: NewGenomeConfig,
    /// Kernel kinds and signs of newly drawn kernels.
    pub new_kernels: NewKernelsConfig,
    /// Ranges for random draws and clamping of every mutable parameter.
    pub bounds: Bounds,
    /// Step sizes (plus or minus) of parametric mutations.
    pub steps: Steps,
    /// Genome-level mutation probabilities.
    pub mutation: MutationRates,
    /// How one field gene mutates.
    pub field_mutation: FieldMutationRates,
    /// How one coupling gene mutates.
    pub coupling_mutation: CouplingMutationRates,
    /// What the add-field mutation inserts.
    pub add_field: AddFieldConfig,
    /// Gene inheritance in crossover.
    pub crossover: CrossoverConfig,
    /// The authors' code's deviations from the paper, each off by default.
    pub quirks: Quirks,
    /// Scalar or Pareto selection (left out of a dump when scalar, the paper's).
    #[serde(skip_serializing_if = "SelectionConfig::is_default")]
    pub selection: SelectionConfig,
}

/// Population size and generation limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PopulationConfig {
    /// Genomes per generation (paper: 1000).
    pub size: usize,
    /// A run stops after this many generations at most (paper: 200).
    pub generations: usize,
}

impl Default for PopulationConfig {
    fn default() -> Self {
        Self {
            size: 1000,
            generations: 200,
        }
    }
}

/// Compatibility distance delta = c_e E / N + c_d D / N + c_k K (paper eq. 5 and 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeciationConfig {
    /// A genome joins a species whose representative is within this distance (paper: 4.0).
    pub threshold: f64,
    /// Weight of excess genes (paper: 1.0).
    pub c_excess: f64,
    /// Weight of disjoint genes (paper: 0.5).
    pub c_disjoint: f64,
    /// Weight of the kernel difference term K (paper: 0.5).
    pub c_kernel: f64,
    /// Weight of amplitude differences inside K (paper: 0.05).
    pub c_amplitude: f64,
    /// Weight of width differences inside K (paper: 0.05).
    pub c_width: f64,
    /// N = 1 when the larger genome has fewer genes than this (paper: 5).
    pub small_genome_genes: usize,
    /// Adapt the threshold each generation toward this many species (0: a fixed threshold,
    /// as in the paper). With a fixed one, genomes whose kernels drift apart can split the
    /// population into species too small to keep an elite.
    pub target_species: usize,
    /// How far the adaptive threshold moves per generation.
    pub threshold_step: f64,
    /// The adaptive threshold never falls below this.
    pub threshold_min: f64,
}

impl Default for SpeciationConfig {
    fn default() -> Self {
        Self {
            threshold: 4.0,
            c_excess: 1.0,
            c_disjoint: 0.5,
            c_kernel: 0.5,
            c_amplitude: 0.05,
            c_width: 0.05,
            small_genome_genes: 5,
            target_species: 0,
            threshold_step: 0.3,
            threshold_min: 0.3,
        }
    }
}

/// Selection, elitism, stagnation and plateau rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReproductionConfig {
    /// Share of each species (its best) that may parent offspring (paper: 0.2); at least one.
    pub survival_fraction: f64,
    /// A species' champion is copied unchanged when it has more members than this (paper: 5).
    pub elite_min_species_size: usize,
    /// A species' champion that carries a record of evidence (pooled embodied episodes) is
    /// copied unchanged whatever the species' size, so that its record goes on growing
    /// (paper: false; embodied runs: true unless the configuration says otherwise).
    pub elite_with_record: bool,
    /// Besides its champion, up to this many of a species' members whose record of evidence is
    /// flawless are copied unchanged, best first, so that genomes right in every trial so far
    /// go on gathering evidence instead of one good draw each (paper: 0; embodied runs: 3
    /// unless the configuration says otherwise).
    pub clean_elites: usize,
    /// When at least two members of a species score above this fitness, only they parent its
    /// offspring (paper: none; embodied runs: 1, above which lie exactly the genomes that ran
    /// episodes, unless the configuration says otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parent_floor: Option<f64>,
    /// A species not improved for this many generations gets no offspring (paper: 5).
    pub stagnation_generations: usize,
    /// When the best fitness has not improved for this many generations... (paper: 15)
    pub plateau_generations: usize,
    /// ...only this many best species reproduce (paper: 2).
    pub plateau_species: usize,
}

impl Default for ReproductionConfig {
    fn default() -> Self {
        Self {
            survival_fraction: 0.2,
            elite_min_species_size: 5,
            elite_with_record: false,
            clean_elites: 0,
            parent_floor: None,
            stagnation_generations: 5,
            plateau_generations: 15,
            plateau_species: 2,
        }
    }
}

/// Which figure the stop threshold applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum StopRule {
    /// Every objective reaches the threshold (paper).
    #[default]
    EveryObjective,
    /// The total fitness reaches the threshold (the authors' code).
    Total,
}

/// When a run has succeeded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StopConfig {
    /// Success threshold (paper: 0.9).
    pub objective_threshold: f64,
    /// What must reach the threshold.
    pub rule: StopRule,
    /// Extra evaluations, with other noise seeds, a genome meeting the rule must also pass before
    /// the run counts it a success (paper: 0, one noisy evaluation decides).
    pub confirmation_evaluations: usize,
    /// Genomes meeting the rule that a generation puts to confirmation, the champion first and
    /// then the best others, until one is confirmed (paper: 1; embodied runs: 8 unless the
    /// configuration says otherwise).
    pub candidates: usize,
}

impl Default for StopConfig {
    fn default() -> Self {
        Self {
            objective_threshold: 0.9,
            rule: StopRule::EveryObjective,
            confirmation_evaluations: 0,
            candidates: 1,
        }
    }
}

/// Settings of newly created fields that evolution does not mutate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NewGenomeConfig {
    /// Sigmoid steepness of every new field (paper text: 10; the authors' code: 5).
    pub beta: f64,
}

impl Default for NewGenomeConfig {
    fn default() -> Self {
        Self { beta: 10.0 }
    }
}

/// Kinds and signs of newly drawn kernels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NewKernelsConfig {
    /// Probability that a newly drawn self-kernel is a Gaussian, else a Mexican hat (paper: 0.8).
    pub self_gaussian_probability: f64,
    /// Probability that a newly drawn coupling kernel is a Gaussian, else a Mexican hat (0.8: the
    /// paper says "the same kinds" without its own figure).
    pub coupling_gaussian_probability: f64,
    /// Global coefficient of a newly drawn coupling kernel (paper: 0).
    pub coupling_a_glob: f64,
    /// Probability that a newly drawn coupling is inhibitory (negative amplitude; paper: a random sign, 0.5).
    pub coupling_negative_probability: f64,
}

impl Default for NewKernelsConfig {
    fn default() -> Self {
        Self {
            self_gaussian_probability: 0.8,
            coupling_gaussian_probability: 0.8,
            coupling_a_glob: 0.0,
            coupling_negative_probability: 0.5,
        }
    }
}

/// A closed interval [min, max].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Range {
    /// The interval [min, max].
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// `value` moved into the interval (a NaN becomes `min`).
    pub fn clamp(&self, value: f64) -> f64 {
        // f64::clamp panics when min > max or on NaN bounds; this never does.
        value.max(self.min).min(self.max)
    }

    /// Whether `value` lies in the interval.
    pub fn contains(&self, value: f64) -> bool {
        self.min <= value && value <= self.max
    }
}

/// Bounds of the initial draw; every mutation step is clamped to them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Bounds {
    /// Field time scale (paper: [5, 50]).
    pub tau: Range,
    /// Field resting level (paper: [-10, -1]).
    pub h: Range,
    /// Gaussian kernels.
    pub gaussian: GaussianBounds,
    /// Mexican-hat kernels.
    pub mexican_hat: MexicanHatBounds,
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            tau: Range::new(5.0, 50.0),
            h: Range::new(-10.0, -1.0),
            gaussian: GaussianBounds::default(),
            mexican_hat: MexicanHatBounds::default(),
        }
    }
}

/// Bounds of Gaussian kernel parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaussianBounds {
    /// Width (paper: [1, 5]).
    pub sigma: Range,
    /// Magnitude of the amplitude; couplings carry a sign on top (paper: [1, 30]).
    pub amplitude: Range,
    /// Global coefficient, stored negative (paper: [-1, 0]).
    pub a_glob: Range,
}

impl Default for GaussianBounds {
    fn default() -> Self {
        Self {
            sigma: Range::new(1.0, 5.0),
            amplitude: Range::new(1.0, 30.0),
            a_glob: Range::new(-1.0, 0.0),
        }
    }
}

/// Bounds of Mexican-hat kernel parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MexicanHatBounds {
    /// Excitatory width (paper: [1, 5]).
    pub sigma_exc: Range,
    /// Inhibitory width (paper: [3, 10]).
    pub sigma_inh: Range,
    /// Magnitude of the excitatory amplitude; couplings carry a sign on top (paper: [5, 20]).
    pub a_exc: Range,
    /// Inhibitory amplitude (paper: [5, 20]).
    pub a_inh: Range,
    /// Global coefficient, stored negative (paper: [-0.2, 0]).
    pub a_glob: Range,
}

impl Default for MexicanHatBounds {
    fn default() -> Self {
        Self {
            sigma_exc: Range::new(1.0, 5.0),
            sigma_inh: Range::new(3.0, 10.0),
            a_exc: Range::new(5.0, 20.0),
            a_inh: Range::new(5.0, 20.0),
            a_glob: Range::new(-0.2, 0.0),
        }
    }
}

/// Step sizes of parametric mutations: a mutated parameter moves by plus or minus its step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Steps {
    /// Field time scale (paper: 1).
    pub tau: f64,
    /// Field resting level (paper: 0.5).
    pub h: f64,
    /// Gaussian kernels.
    pub gaussian: GaussianSteps,
    /// Mexican-hat kernels.
    pub mexican_hat: MexicanHatSteps,
}

impl Default for Steps {
    fn default() -> Self {
        Self {
            tau: 1.0,
            h: 0.5,
            gaussian: GaussianSteps::default(),
            mexican_hat: MexicanHatSteps::default(),
        }
    }
}

/// Step sizes of Gaussian kernel parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaussianSteps {
    /// Width (paper: 0.25).
    pub sigma: f64,
    /// Amplitude magnitude (paper: 1).
    pub amplitude: f64,
    /// Global coefficient (paper: 0.1).
    pub a_glob: f64,
}

impl Default for GaussianSteps {
    fn default() -> Self {
        Self {
            sigma: 0.25,
            amplitude: 1.0,
            a_glob: 0.1,
        }
    }
}

/// Step sizes of Mexican-hat kernel parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MexicanHatSteps {
    /// Excitatory width (paper: 0.25).
    pub sigma_exc: f64,
    /// Inhibitory width (paper: 0.5).
    pub sigma_inh: f64,
    /// Excitatory amplitude magnitude (paper: 1).
    pub a_exc: f64,
    /// Inhibitory amplitude (paper: 1).
    pub a_inh: f64,
    /// Global coefficient (paper: 0.05).
    pub a_glob: f64,
}

impl Default for MexicanHatSteps {
    fn default() -> Self {
        Self {
            sigma_exc: 0.25,
            sigma_inh: 0.5,
            a_exc: 1.0,
            a_inh: 1.0,
            a_glob: 0.05,
        }
    }
}

/// Genome-level mutations: independent trials, applied in this order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MutationRates {
    /// Toggle one random coupling (paper: 0.005).
    pub toggle: f64,
    /// Split one random enabled coupling with a new hidden field (paper: 0.001).
    pub add_field: f64,
    /// Mutate field genes at all (paper: 0.5)...
    pub mutate_fields: f64,
    /// ...then each field gene with this probability (paper: 0.4).
    pub per_field_gene: f64,
    /// Add one coupling between a free pair of fields (paper: 0.15).
    pub add_coupling: f64,
    /// Mutate coupling genes at all (paper: 0.5)...
    pub mutate_couplings: f64,
    /// ...then each coupling gene with this probability (paper: 0.4).
    pub per_coupling_gene: f64,
}

impl Default for MutationRates {
    fn default() -> Self {
        Self {
            toggle: 0.005,
            add_field: 0.001,
            mutate_fields: 0.5,
            per_field_gene: 0.4,
            add_coupling: 0.15,
            mutate_couplings: 0.5,
            per_coupling_gene: 0.4,
        }
    }
}

/// Per-parameter probabilities of a kernel-parameter mutation; one shared random sign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KernelStepRates {
    /// Step the amplitude(s): A, or A_exc and A_inh each (paper: 0.5).
    pub amplitude: f64,
    /// Step the width(s): sigma, or sigma_exc and sigma_inh each (paper: 0.3).
    pub width: f64,
    /// Step the global coefficient (paper: 0.1).
    pub global: f64,
}

impl Default for KernelStepRates {
    fn default() -> Self {
        Self {
            amplitude: 0.5,
            width: 0.3,
            global: 0.1,
        }
    }
}

/// How one field gene mutates: one of three branches (their probabilities sum to 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldMutationRates {
    /// Branch: step self-kernel parameters (paper: 0.7).
    pub kernel: f64,
    /// Branch: field dynamics, tau and h (paper: 0.2).
    pub dynamics: f64,
    /// Branch: redraw a random self-kernel, of either kind (paper: 0.1).
    pub kernel_type: f64,
    /// Parameter probabilities of the kernel branch.
    pub kernel_steps: KernelStepRates,
    /// In the dynamics branch: step tau and h (paper: 0.9)...
    pub dynamics_step: f64,
    /// ...or redraw both within bounds (paper: 0.1).
    pub dynamics_redraw: f64,
    /// When stepping dynamics: step tau with this probability (paper: 0.15).
    pub tau: f64,
    /// When stepping dynamics: step h with this probability (paper: 0.5).
    pub h: f64,
}

impl Default for FieldMutationRates {
    fn default() -> Self {
        Self {
            kernel: 0.7,
            dynamics: 0.2,
            kernel_type: 0.1,
            kernel_steps: KernelStepRates::default(),
            dynamics_step: 0.9,
            dynamics_redraw: 0.1,
            tau: 0.15,
            h: 0.5,
        }
    }
}

/// How one coupling gene mutates: one of three branches (their probabilities sum to 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CouplingMutationRates {
    /// Branch: step kernel parameters; amplitudes step in magnitude and keep their sign (paper: 0.7).
    pub kernel: f64,
    /// Branch: flip the sign of the amplitude (paper: 0.2).
    pub flip_sign: f64,
    /// Branch: redraw the kernel as for a new coupling (paper: 0.1).
    pub redraw: f64,
    /// Parameter probabilities of the kernel branch (paper: as for field genes).
    pub kernel_steps: KernelStepRates,
}

impl Default for CouplingMutationRates {
    fn default() -> Self {
        Self {
            kernel: 0.7,
            flip_sign: 0.2,
            redraw: 0.1,
            kernel_steps: KernelStepRates::default(),
        }
    }
}

/// What the add-field mutation inserts in place of the coupling i -> j it disables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AddFieldConfig {
    /// Kernel of the new coupling i -> new (paper: Gaussian A 5, sigma 2, A_glob -0.01).
    pub input_kernel: KernelSpec,
    /// Time scale of the new field ("standard parameters": the paper gives no figure; 25 is the
    /// authors' code's standard field constant).
    pub tau: f64,
    /// Resting level of the new field (as for `tau`: the code's standard -5).
    pub h: f64,
    /// Self-kernel of the new field (our choice of "standard": the standard Gaussian).
    pub self_kernel: KernelSpec,
}

/// The paper's standard Gaussian: A 5, sigma 2, A_glob -0.01.
pub const STANDARD_GAUSSIAN: KernelSpec = KernelSpec::Gaussian {
    a: 5.0,
    sigma: 2.0,
    a_glob: -0.01,
};

impl Default for AddFieldConfig {
    fn default() -> Self {
        Self {
            input_kernel: STANDARD_GAUSSIAN,
            tau: 25.0,
            h: -5.0,
            self_kernel: STANDARD_GAUSSIAN,
        }
    }
}

/// What a child inherits for a coupling gene that is disabled in a parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DisabledGenes {
    /// The chosen gene is copied as it is, enabled flag included (the authors' code; the paper
    /// says nothing more).
    #[default]
    CopyChosen,
    /// NEAT's rule: a gene disabled in either parent is disabled in the child with probability
    /// `disable_if_either_disabled`, else enabled.
    NeatRule,
}

/// Gene inheritance in crossover.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrossoverConfig {
    /// What happens to genes disabled in a parent.
    pub disabled_genes: DisabledGenes,
    /// Under `neat_rule`: probability that such a gene stays disabled (NEAT: 0.75).
    pub disable_if_either_disabled: f64,
    /// Parents whose fitness differs by at most this are equally fit (the code: 1e-6).
    pub equal_fitness_tolerance: f64,
    /// Equally fit parents: each disjoint or excess gene of either is inherited with this
    /// probability (paper: 1, "from both"; the code and Stanley's NEAT: 0.5).
    pub equal_fitness_non_matching: f64,
}

impl Default for CrossoverConfig {
    fn default() -> Self {
        Self {
            disabled_genes: DisabledGenes::CopyChosen,
            disable_if_either_disabled: 0.75,
            equal_fitness_tolerance: 1e-6,
            equal_fitness_non_matching: 1.0,
        }
    }
}

/// The authors' code's deviations from the paper; each reproduces one, all off by default.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Quirks {
    /// Coupling amplitude steps act on the signed amplitude, clamped to the magnitude bounds
    /// (which resets any inhibitory coupling to the lower bound).
    pub signed_amplitude_clamp: bool,
    /// The add-field mutation copies field i's parameters instead of standard ones.
    pub add_field_copies_source: bool,
    /// Compatibility: N counts coupling genes only, N = 1 below 20, K over coupling genes only
    /// and divided by N too.
    pub distance_counts_couplings_only: bool,
    /// Species representatives are re-drawn at random after each assignment.
    pub redraw_representatives: bool,
    /// Selection keeps 56% of each species (the code's loop) instead of `survival_fraction`.
    pub survival_fraction_bug: bool,
}

impl EvolutionConfig {
    /// Parses and validates TOML text; `origin` (a file name) prefixes every message.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        Self::from_toml_over(Preset::Paper, text, origin)
    }

    /// Reads, parses and validates a TOML file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        Self::load_over(Preset::Paper, path)
    }

    /// A built-in configuration.
    pub fn preset(preset: Preset) -> Self {
        // Compiled in and checked by the tests; the default only guards a broken build.
        Self::from_toml_over(preset, "", preset.file_name()).unwrap_or_default()
    }

    /// Parses and validates TOML text read over `preset`: a key the text leaves out keeps the
    /// preset's value. `origin` (a file name) prefixes every message.
    pub fn from_toml_over(preset: Preset, text: &str, origin: &str) -> Result<Self, ConfigError> {
        let parse_error = |e: toml::de::Error| ConfigError::Parse {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        };
        // Read alone first, so that a wrong key or type is reported at the text's line and column.
        toml::from_str::<EvolutionConfig>(text).map_err(parse_error)?;
        let own: toml::Table = toml::from_str(text).map_err(parse_error)?;
        let mut table = preset.table();
        layer(&mut table, own);
        let config: EvolutionConfig = toml::Value::Table(table).try_into().map_err(parse_error)?;
        config.validate().map_err(|problems| ConfigError::Invalid {
            origin: origin.to_string(),
            problems,
        })?;
        Ok(config)
    }

    /// Reads, parses and validates a TOML file over `preset`.
    pub fn load_over(preset: Preset, path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| ConfigError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Self::from_toml_over(preset, &text, &path.display().to_string())
    }

    /// The configuration as TOML, every key written (it parses back to an equal value).
    pub fn to_toml(&self) -> String {
        // Only plain structs, enums of unit variants, finite-or-not floats and integers below
        // 2^63 go in, which the serializer always accepts.
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# not serializable: {e}\n"))
    }

    /// The share of each species that may parent offspring, after quirks.
    pub fn survival_fraction(&self) -> f64 {
        if self.quirks.survival_fraction_bug {
            CODE_SURVIVAL_FRACTION
        } else {
            self.reproduction.survival_fraction
        }
    }

    /// Checks every value; each message names its key path, e.g. "bounds.tau: min 50 > max 5".
    pub fn validate(&self) -> Result<(), Vec<String>> {
        let mut c = Checker::default();
        if self
            .protocol
            .as_deref()
            .is_some_and(|p| p.trim().is_empty())
        {
            c.add(
                "protocol",
                "must name a protocol or a protocol file".to_string(),
            );
        }
        let p = &self.population;
        c.positive_count("population.size", p.size);
        c.positive_count("population.generations", p.generations);

        let s = &self.speciation;
        c.non_negative("speciation.threshold", s.threshold);
        c.non_negative("speciation.threshold_step", s.threshold_step);
        c.non_negative("speciation.threshold_min", s.threshold_min);
        for (key, v) in [
            ("c_excess", s.c_excess),
            ("c_disjoint", s.c_disjoint),
            ("c_kernel", s.c_kernel),
            ("c_amplitude", s.c_amplitude),
            ("c_width", s.c_width),
        ] {
            c.non_negative(&format!("speciation.{key}"), v);
        }

        let r = &self.reproduction;
        c.probability("reproduction.survival_fraction", r.survival_fraction);
        c.positive_count(
            "reproduction.stagnation_generations",
            r.stagnation_generations,
        );
        c.positive_count("reproduction.plateau_generations", r.plateau_generations);
        c.positive_count("reproduction.plateau_species", r.plateau_species);
        if let Some(floor) = r.parent_floor {
            c.finite("reproduction.parent_floor", floor);
        }

        c.finite("stop.objective_threshold", self.stop.objective_threshold);
        c.positive_count("stop.candidates", self.stop.candidates);
        if self.stop.confirmation_evaluations > 100 {
            c.add(
                "stop.confirmation_evaluations",
                format!("{} is more than 100", self.stop.confirmation_evaluations),
            );
        }
        c.positive("new_genome.beta", self.new_genome.beta);

        let k = &self.new_kernels;
        c.probability(
            "new_kernels.self_gaussian_probability",
            k.self_gaussian_probability,
        );
        c.probability(
            "new_kernels.coupling_gaussian_probability",
            k.coupling_gaussian_probability,
        );
        c.finite("new_kernels.coupling_a_glob", k.coupling_a_glob);
        c.probability(
            "new_kernels.coupling_negative_probability",
            k.coupling_negative_probability,
        );

        self.check_bounds(&mut c);
        self.check_steps(&mut c);
        self.check_rates(&mut c);

        let a = &self.add_field;
        c.kernel("add_field.input_kernel", &a.input_kernel);
        c.positive("add_field.tau", a.tau);
        c.finite("add_field.h", a.h);
        c.kernel("add_field.self_kernel", &a.self_kernel);

        let x = &self.crossover;
        c.probability(
            "crossover.disable_if_either_disabled",
            x.disable_if_either_disabled,
        );
        c.non_negative(
            "crossover.equal_fitness_tolerance",
            x.equal_fitness_tolerance,
        );
        c.probability(
            "crossover.equal_fitness_non_matching",
            x.equal_fitness_non_matching,
        );
        c.finish()
    }

    fn check_bounds(&self, c: &mut Checker) {
        let b = &self.bounds;
        // Genome validation requires tau and every sigma positive, so their bounds must be.
        c.range("bounds.tau", b.tau, true);
        c.range("bounds.h", b.h, false);
        c.range("bounds.gaussian.sigma", b.gaussian.sigma, true);
        c.magnitude_range("bounds.gaussian.amplitude", b.gaussian.amplitude);
        c.range("bounds.gaussian.a_glob", b.gaussian.a_glob, false);
        let m = &b.mexican_hat;
        c.range("bounds.mexican_hat.sigma_exc", m.sigma_exc, true);
        c.range("bounds.mexican_hat.sigma_inh", m.sigma_inh, true);
        c.magnitude_range("bounds.mexican_hat.a_exc", m.a_exc);
        c.magnitude_range("bounds.mexican_hat.a_inh", m.a_inh);
        c.range("bounds.mexican_hat.a_glob", m.a_glob, false);
    }

    fn check_steps(&self, c: &mut Checker) {
        let s = &self.steps;
        c.non_negative("steps.tau", s.tau);
        c.non_negative("steps.h", s.h);
        c.non_negative("steps.gaussian.sigma", s.gaussian.sigma);
        c.non_negative("steps.gaussian.amplitude", s.gaussian.amplitude);
        c.non_negative("steps.gaussian.a_glob", s.gaussian.a_glob);
        let m = &s.mexican_hat;
        c.non_negative("steps.mexican_hat.sigma_exc", m.sigma_exc);
        c.non_negative("steps.mexican_hat.sigma_inh", m.sigma_inh);
        c.non_negative("steps.mexican_hat.a_exc", m.a_exc);
        c.non_negative("steps.mexican_hat.a_inh", m.a_inh);
        c.non_negative("steps.mexican_hat.a_glob", m.a_glob);
    }

    fn check_rates(&self, c: &mut Checker) {
        let m = &self.mutation;
        for (key, v) in [
            ("toggle", m.toggle),
            ("add_field", m.add_field),
            ("mutate_fields", m.mutate_fields),
            ("per_field_gene", m.per_field_gene),
            ("add_coupling", m.add_coupling),
            ("mutate_couplings", m.mutate_couplings),
            ("per_coupling_gene", m.per_coupling_gene),
        ] {
            c.probability(&format!("mutation.{key}"), v);
        }

        let f = &self.field_mutation;
        c.branches(
            "field_mutation",
            &[
                ("kernel", f.kernel),
                ("dynamics", f.dynamics),
                ("kernel_type", f.kernel_type),
            ],
        );
        c.step_rates("field_mutation.kernel_steps", &f.kernel_steps);
        c.branches(
            "field_mutation",
            &[
                ("dynamics_step", f.dynamics_step),
                ("dynamics_redraw", f.dynamics_redraw),
            ],
        );
        c.probability("field_mutation.tau", f.tau);
        c.probability("field_mutation.h", f.h);

        let g = &self.coupling_mutation;
        c.branches(
            "coupling_mutation",
            &[
                ("kernel", g.kernel),
                ("flip_sign", g.flip_sign),
                ("redraw", g.redraw),
            ],
        );
        c.step_rates("coupling_mutation.kernel_steps", &g.kernel_steps);
    }
}
