//! A DNF architecture: its description ([`ArchitectureSpec`]) and its simulation ([`Architecture`]).

use serde::{Deserialize, Serialize};

use crate::bump::{self, Bump};
use crate::convolution::{self, SpectralConvolution};
use crate::error::ControllerError;
use crate::kernel::{Kernel, KernelSpec};
use crate::noise::{NoiseSource, NOISE_BLOCK};
use crate::real::{padded_len, Real, LANES};
use crate::settings::{ConvolutionMethod, DnfSettings};
use crate::sigmoid;
use crate::stimulus::Stimulus;

/// One Amari field: time scale, resting level, output steepness and self-interaction kernel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldSpec {
    /// Identifier used to name the field (genome field id).
    pub id: u32,
    /// Time scale, in the unit of dt.
    pub tau: f64,
    /// Resting level.
    pub h: f64,
    /// Steepness of the sigmoid output.
    pub beta: f64,
    /// Self-interaction kernel.
    pub kernel: KernelSpec,
}

/// A coupling: the source field's output convolved with `kernel` feeds the target field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CouplingSpec {
    /// Index (not id) of the source field in [`ArchitectureSpec::fields`].
    pub source: usize,
    /// Index of the target field.
    pub target: usize,
    /// Coupling kernel.
    pub kernel: KernelSpec,
}

/// The phenotype: fields and the couplings that are active between them.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ArchitectureSpec {
    /// Fields, in simulation order.
    pub fields: Vec<FieldSpec>,
    /// Active couplings.
    pub couplings: Vec<CouplingSpec>,
}

impl ArchitectureSpec {
    /// Checks every field, kernel and coupling index.
    pub fn validate(&self) -> Result<(), ControllerError> {
        for f in &self.fields {
            let bad = |name: &str, value: f64, why: &str| ControllerError::FieldParameter {
                field: f.id,
                name: name.to_string(),
                value,
                why: why.to_string(),
            };
            if !(f.tau.is_finite() && f.tau > 0.0) {
                return Err(bad("tau", f.tau, "must be a positive finite number"));
            }
            if !f.h.is_finite() {
                return Err(bad("h", f.h, "must be finite"));
            }
            if !(f.beta.is_finite() && f.beta > 0.0) {
                return Err(bad("beta", f.beta, "must be a positive finite number"));
            }
            f.kernel.validate(&format!("field {}", f.id))?;
        }
        let count = self.fields.len();
        for (c, coupling) in self.couplings.iter().enumerate() {
            for index in [coupling.source, coupling.target] {
                if index >= count {
                    return Err(ControllerError::CouplingIndex {
                        coupling: c,
                        index,
                        count,
                    });
                }
            }
            coupling.kernel.validate(&format!("coupling {c}"))?;
        }
        Ok(())
    }
}

/// A kernel term of the field equation: `kernel` applied to `source`'s output, added to `target`.
#[derive(Debug, Clone)]
struct Term {
    source: usize,
    target: usize,
    kernel: Kernel,
}

/// A running simulation of an architecture (explicit synchronous Euler, periodic fields).
///
/// Every per-field array is stored flat with a stride of `npad` (the field size rounded up to a
/// SIMD block); lanes past the field size are computed but never read.
#[derive(Debug, Clone)]
pub struct Architecture {
    settings: DnfSettings,
    ids: Vec<u32>,
    n: usize,
    npad: usize,
    ext_len: usize,
    /// dt / tau, h, beta per field.
    rate: Vec<Real>,
    rest: Vec<Real>,
    beta: Vec<Real>,
    terms: Vec<Term>,
    u: Vec<Real>,
    output: Vec<Real>,
    ext: Vec<Real>,
    input: Vec<Real>,
    /// Sum of each field's output after the last step.
    globals: Vec<Real>,
    /// Global-term input of each field for the next step.
    global_input: Vec<Real>,
    stimulus: Vec<Real>,
    stimuli: Vec<Vec<Stimulus>>,
    noise: NoiseSource,
    noise_scale: Real,
    noise_buf: Vec<Real>,
    spectral: Option<SpectralConvolution>,
    steps: u64,
}

impl Architecture {
    /// Builds the simulation at rest (u = h everywhere, no stimuli) with noise seeded by `seed`.
    pub fn new(
        spec: &ArchitectureSpec,
        settings: DnfSettings,
        seed: u64,
    ) -> Result<Self, ControllerError> {
        settings.validate()?;
        spec.validate()?;
        let n = settings.size;
        let npad = padded_len(n);
        let count = spec.fields.len();
        // Self-kernels first, in field order, then couplings: the order of the reference phenotype.
        let terms: Vec<Term> = spec
            .fields
            .iter()
            .enumerate()
            .map(|(i, f)| Term {
                source: i,
                target: i,
                kernel: Kernel::new(&f.kernel, &settings),
            })
            .chain(spec.couplings.iter().map(|c| Term {
                source: c.source,
                target: c.target,
                kernel: Kernel::new(&c.kernel, &settings),
            }))
            .collect();
        let spectral = match settings.convolution {
            ConvolutionMethod::Direct => None,
            ConvolutionMethod::Fft => {
                let kernels: Vec<(Vec<Real>, usize, usize)> = terms
                    .iter()
                    .map(|t| (t.kernel.circular(n), t.source, t.target))
                    .collect();
                Some(SpectralConvolution::new(n, count, &kernels))
            }
        };
        let ext_len = convolution::extension_len(n, npad);
        let mut arch = Architecture {
            ids: spec.fields.iter().map(|f| f.id).collect(),
            n,
            npad,
            ext_len,
            rate: spec
                .fields
                .iter()
                .map(|f| (settings.dt / f.tau) as Real)
                .collect(),
            rest: spec.fields.iter().map(|f| f.h as Real).collect(),
            beta: spec.fields.iter().map(|f| f.beta as Real).collect(),
            terms,
            u: vec![0.0; count * npad],
            output: vec![0.0; count * npad],
            ext: vec![0.0; count * ext_len],
            input: vec![0.0; count * npad],
            globals: vec![0.0; count],
            global_input: vec![0.0; count],
            stimulus: vec![0.0; count * npad],
            stimuli: vec![Vec::new(); count],
            noise: NoiseSource::new(seed),
            noise_scale: (settings.noise_strength / settings.dt.sqrt()) as Real,
            // Noise is drawn for the real samples only, field after field; a field's padding
            // lanes read its neighbour's samples, which is harmless as those lanes are never read.
            noise_buf: vec![
                0.0;
                (count.saturating_sub(1) * n + npad).div_ceil(NOISE_BLOCK) * NOISE_BLOCK
            ],
            spectral,
            steps: 0,
            settings,
        };
        arch.reset(seed);
        Ok(arch)
    }

    /// Returns to rest: u = h, no kernel input, stimuli kept, noise reseeded with `seed`.
    pub fn reset(&mut self, seed: u64) {
        for f in 0..self.ids.len() {
            self.u[f * self.npad..][..self.npad].fill(self.rest[f]);
        }
        self.input.fill(0.0);
        self.noise = NoiseSource::new(seed);
        self.steps = 0;
    }

    /// The numerical settings.
    pub fn settings(&self) -> &DnfSettings {
        &self.settings
    }

    /// Number of fields.
    pub fn field_count(&self) -> usize {
        self.ids.len()
    }

    /// Field ids in simulation order.
    pub fn field_ids(&self) -> &[u32] {
        &self.ids
    }

    /// Index of the field with `id`.
    pub fn field_index(&self, id: u32) -> Result<usize, ControllerError> {
        self.ids
            .iter()
            .position(|&i| i == id)
            .ok_or(ControllerError::UnknownField(id))
    }

    /// Resting level h of field `index`.
    pub fn resting_level(&self, index: usize) -> f64 {
        self.rest[index] as f64
    }

    /// Euler steps taken since rest.
    pub fn steps_taken(&self) -> u64 {
        self.steps
    }

    /// Replaces the stimuli of every field named in `stimuli` by those given for it: a field
    /// the architecture lacks, or a position outside a field (which the periodic field would
    /// wrap elsewhere), is refused before any is set.
    pub fn place_stimuli(
        &mut self,
        stimuli: &[crate::FieldStimulus],
    ) -> Result<(), ControllerError> {
        let extent = self.settings().period();
        let mut per_field: std::collections::BTreeMap<usize, Vec<Stimulus>> = Default::default();
        for s in stimuli {
            let position = s.stimulus.position;
            if !(0.0..=extent).contains(&position) {
                return Err(ControllerError::StimulusOutside {
                    field: s.field,
                    position,
                    extent,
                    wraps_to: position.rem_euclid(extent),
                });
            }
            let index = self
                .field_index(s.field)
                .map_err(|_| ControllerError::StimulusField {
                    field: s.field,
                    position,
                    fields: self.ids.clone(),
                })?;
            per_field.entry(index).or_default().push(s.stimulus);
        }
        for (index, stimuli) in &per_field {
            self.set_stimuli(*index, stimuli)?;
        }
        Ok(())
    }

    /// Replaces the stimuli of field `index` (positions in 1-based coordinates).
    pub fn set_stimuli(
        &mut self,
        index: usize,
        stimuli: &[Stimulus],
    ) -> Result<(), ControllerError> {
        let id = *self
            .ids
            .get(index)
            .ok_or(ControllerError::UnknownField(index as u32))?;
        for s in stimuli {
            for (name, value, positive) in [
                ("position", s.position, false),
                ("amplitude", s.amplitude, false),
                ("sigma", s.sigma, true),
            ] {
                if !value.is_finite() || (positive && value <= 0.0) {
                    let why = if positive {
                        "must be a positive finite number"
                    } else {
                        "must be finite"
                    };
                    return Err(ControllerError::StimulusParameter {
                        field: id,
                        name: name.to_string(),
                        value,
                        why: why.to_string(),
                    });
                }
            }
        }
        let row = &mut self.stimulus[index * self.npad..][..self.npad];
        row.fill(0.0);
        for s in stimuli {
            s.add_to(row, &self.settings);
        }
        self.stimuli[index] = stimuli.to_vec();
        Ok(())
    }

    /// The stimuli currently on field `index`.
    pub fn stimuli(&self, index: usize) -> &[Stimulus] {
        &self.stimuli[index]
    }

    /// Activation u of field `index` (its `size` samples).
    pub fn activation(&self, index: usize) -> &[Real] {
        &self.u[index * self.npad..][..self.n]
    }

    /// Sigmoid output g(u) of field `index` after the last step.
    pub fn output(&self, index: usize) -> &[Real] {
        &self.output[index * self.npad..][..self.n]
    }

    /// Bumps of field `index`.
    pub fn bumps(&self, index: usize) -> Vec<Bump> {
        bump::bumps(self.activation(index), &self.settings)
    }

    /// Largest activation of field `index`.
    pub fn max_activation(&self, index: usize) -> f64 {
        bump::max_activation(self.activation(index), &self.settings)
    }

    /// Runs `steps` Euler steps.
    pub fn run(&mut self, steps: usize) {
        self.dispatch(steps, None);
    }

    /// Runs up to `max_steps` steps, stopping early once the largest deterministic drift |du| of a
    /// step (noise excluded) has stayed below `tolerance` for `patience` consecutive steps.
    /// Returns the steps run.
    pub fn run_until_converged(
        &mut self,
        max_steps: usize,
        tolerance: f64,
        patience: usize,
    ) -> usize {
        self.dispatch(max_steps, Some((tolerance as Real, patience)))
    }

    fn dispatch(&mut self, steps: usize, convergence: Option<(Real, usize)>) -> usize {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { self.run_avx2(steps, convergence) };
        }
        self.run_loop(steps, convergence)
    }

    /// The same loop compiled with AVX2 enabled. No FMA: results are bit-identical to the
    /// portable build, so runs reproduce across x86-64 machines.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn run_avx2(&mut self, steps: usize, convergence: Option<(Real, usize)>) -> usize {
        self.run_loop(steps, convergence)
    }

    #[inline(always)]
    fn run_loop(&mut self, steps: usize, convergence: Option<(Real, usize)>) -> usize {
        // The reference grid gets a copy with every length a constant, so the short per-field
        // loops are fully unrolled; any other size runs the same code with runtime lengths.
        if self.n == 60 {
            self.run_sized::<60>(steps, convergence)
        } else {
            self.run_sized::<0>(steps, convergence)
        }
    }

    #[inline(always)]
    fn run_sized<const N: usize>(
        &mut self,
        steps: usize,
        convergence: Option<(Real, usize)>,
    ) -> usize {
        match convergence {
            None => {
                for _ in 0..steps {
                    self.step_inner::<false, N>();
                }
                steps
            }
            Some((tolerance, patience)) => {
                let mut calm = 0;
                for taken in 1..=steps {
                    let du = self.step_inner::<true, N>();
                    calm = if du < tolerance { calm + 1 } else { 0 };
                    if calm >= patience {
                        return taken;
                    }
                }
                steps
            }
        }
    }

    /// One synchronous Euler step. Every kernel and noise term used here was computed from the
    /// previous step's outputs; on the first step they are all zero. Returns max |du| if `TRACK`.
    /// `N` is the field size if it is known at compile time, 0 if not.
    #[inline(always)]
    fn step_inner<const TRACK: bool, const N: usize>(&mut self) -> Real {
        let (n, npad, ext_len) = if N == 0 {
            (self.n, self.npad, self.ext_len)
        } else {
            debug_assert_eq!((N, padded_len(N)), (self.n, self.npad));
            let npad = padded_len(N);
            (N, npad, convolution::extension_len(N, npad))
        };
        let fields = self.ids.len();
        let noisy = self.steps > 0 && self.settings.noise && self.noise_scale != 0.0;
        if noisy {
            self.noise
                .fill_scaled(&mut self.noise_buf, self.noise_scale);
        }
        let shift = self.settings.sigmoid_shift as Real;
        let mut max_du: Real = 0.0;
        // Each field in one pass: Euler update, output, its sum and its periodic extension.
        for f in 0..fields {
            let (rate, h) = (self.rate[f], self.rest[f]);
            let range = f * npad..(f + 1) * npad;
            let u = &mut self.u[range.clone()];
            let s = &self.stimulus[range.clone()];
            let k = &self.input[range.clone()];
            if noisy {
                let xi = &self.noise_buf[f * n..f * n + npad];
                for i in 0..npad {
                    let du = rate * (-u[i] + h + s[i] + k[i] + xi[i]);
                    if TRACK && i < n {
                        // Convergence is judged on the deterministic drift: the noise alone keeps
                        // |du| near q sqrt(dt) / tau forever.
                        max_du = max_du.max((rate * (-u[i] + h + s[i] + k[i])).abs());
                    }
                    u[i] += du;
                }
            } else {
                for i in 0..npad {
                    let du = rate * (-u[i] + h + s[i] + k[i]);
                    u[i] += du;
                    if TRACK && i < n {
                        max_du = max_du.max(du.abs());
                    }
                }
            }
            let out = &mut self.output[range];
            sigmoid::apply(u, self.beta[f], shift, out);
            let out = &out[..n];
            self.globals[f] = lane_sum(out);
            convolution::extend_periodic(out, &mut self.ext[f * ext_len..][..ext_len]);
        }
        self.input.fill(0.0);
        match self.spectral.as_mut() {
            None => {
                for t in &self.terms {
                    let ext = &self.ext[t.source * ext_len..][..ext_len];
                    let out = &mut self.input[t.target * npad..][..npad];
                    convolution::convolve_direct(t.kernel.taps(), t.kernel.r0(), ext, n, out);
                }
            }
            Some(spectral) => spectral.convolve(&self.output, &mut self.input, npad),
        }
        // Global terms: one pass over the kernels, summed per target in kernel order.
        self.global_input.fill(0.0);
        for t in &self.terms {
            self.global_input[t.target] += t.kernel.global() * self.globals[t.source];
        }
        for (row, &global) in self.input.chunks_exact_mut(npad).zip(&self.global_input) {
            if global != 0.0 {
                row.iter_mut().for_each(|v| *v += global);
            }
        }
        self.steps += 1;
        max_du
    }
}

/// Sum of `values` in a fixed order that vectorises: LANES interleaved partial sums, then their total.
#[inline(always)]
fn lane_sum(values: &[Real]) -> Real {
    let mut partial = [0.0 as Real; LANES];
    let mut chunks = values.chunks_exact(LANES);
    for chunk in &mut chunks {
        for (p, &v) in partial.iter_mut().zip(chunk) {
            *p += v;
        }
    }
    for (p, &v) in partial.iter_mut().zip(chunks.remainder()) {
        *p += v;
    }
    partial.iter().sum()
}
