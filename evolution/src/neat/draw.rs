//! Random draws within the configured bounds: new fields, self-kernels and coupling kernels.
//!
//! Every draw goes through [`uniform`] and [`chance`], which never panic (whatever the
//! configuration), so an unvalidated configuration degrades instead of aborting a run.

use controller::KernelSpec;
use rand::Rng;

use crate::config::{EvolutionConfig, Range};
use crate::genome::{FieldGene, Role};

/// Whether an event of probability `p` happens (p <= 0: never; p >= 1: always).
pub fn chance(rng: &mut impl Rng, p: f64) -> bool {
    rng.random::<f64>() < p
}

/// A value drawn uniformly within `range` (its lower end when the range is empty).
pub fn uniform(rng: &mut impl Rng, range: Range) -> f64 {
    if range.max > range.min {
        range.min + (range.max - range.min) * rng.random::<f64>()
    } else {
        range.min
    }
}

/// +1 or -1 with equal probability: the direction of a parametric step.
pub fn random_sign(rng: &mut impl Rng) -> f64 {
    if rng.random::<bool>() {
        1.0
    } else {
        -1.0
    }
}

/// A random index below `len`, `None` when there is nothing to choose from.
pub fn pick(rng: &mut impl Rng, len: usize) -> Option<usize> {
    (len > 0).then(|| rng.random_range(0..len))
}

/// A self-kernel: Gaussian with the configured probability, else a Mexican hat; every
/// parameter uniform within its bounds (amplitudes positive, A_glob from its negative bounds).
pub fn self_kernel(config: &EvolutionConfig, rng: &mut impl Rng) -> KernelSpec {
    let gaussian = chance(rng, config.new_kernels.self_gaussian_probability);
    kernel(config, gaussian, 1.0, None, rng)
}

/// A new coupling kernel: kind by the configured probability, random sign of the amplitude,
/// the configured A_glob (0 in the paper), every other parameter uniform within its bounds.
pub fn coupling_kernel(config: &EvolutionConfig, rng: &mut impl Rng) -> KernelSpec {
    let k = &config.new_kernels;
    let gaussian = chance(rng, k.coupling_gaussian_probability);
    let sign = if chance(rng, k.coupling_negative_probability) {
        -1.0
    } else {
        1.0
    };
    kernel(config, gaussian, sign, Some(k.coupling_a_glob), rng)
}

/// A kernel of the given kind; `sign` multiplies the main amplitude, `a_glob` replaces the drawn
/// global coefficient when given.
fn kernel(
    config: &EvolutionConfig,
    gaussian: bool,
    sign: f64,
    a_glob: Option<f64>,
    rng: &mut impl Rng,
) -> KernelSpec {
    let b = &config.bounds;
    if gaussian {
        let g = &b.gaussian;
        let a = sign * uniform(rng, g.amplitude);
        let sigma = uniform(rng, g.sigma);
        let drawn = uniform(rng, g.a_glob);
        KernelSpec::Gaussian {
            a,
            sigma,
            a_glob: a_glob.unwrap_or(drawn),
        }
    } else {
        let m = &b.mexican_hat;
        let a_exc = sign * uniform(rng, m.a_exc);
        let sigma_exc = uniform(rng, m.sigma_exc);
        let a_inh = uniform(rng, m.a_inh);
        let sigma_inh = uniform(rng, m.sigma_inh);
        let drawn = uniform(rng, m.a_glob);
        KernelSpec::MexicanHat {
            a_exc,
            sigma_exc,
            a_inh,
            sigma_inh,
            a_glob: a_glob.unwrap_or(drawn),
        }
    }
}

/// A field with `id` and `role`, tau and h uniform within bounds, a random self-kernel and the
/// configured beta.
pub fn field(id: u32, role: Role, config: &EvolutionConfig, rng: &mut impl Rng) -> FieldGene {
    let tau = uniform(rng, config.bounds.tau);
    let h = uniform(rng, config.bounds.h);
    let kernel = self_kernel(config, rng);
    FieldGene {
        id,
        role,
        tau,
        h,
        beta: config.new_genome.beta,
        kernel,
    }
}
