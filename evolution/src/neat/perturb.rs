//! Parametric mutation of one field gene or one coupling gene.
//!
//! A kernel-parameter step moves every parameter it picks by its configured step, all in one
//! random direction, then clamps it to its bounds. Amplitudes step in magnitude and keep their
//! sign, so an inhibitory coupling stays inhibitory (unless quirk `signed_amplitude_clamp`).

use controller::KernelSpec;
use rand::Rng;

use crate::config::{EvolutionConfig, KernelStepRates, Range};
use crate::genome::{CouplingGene, FieldGene};
use crate::neat::draw::{self, chance, random_sign};

/// Mutates one field gene: steps its self-kernel, or its dynamics (step or redraw tau and h), or
/// redraws its self-kernel, by the configured branch probabilities.
pub fn mutate_field_gene(field: &mut FieldGene, config: &EvolutionConfig, rng: &mut impl Rng) {
    let f = &config.field_mutation;
    let branch = rng.random::<f64>();
    if branch < f.kernel {
        step_kernel(&mut field.kernel, &f.kernel_steps, config, false, rng);
    } else if branch < f.kernel + f.dynamics {
        let b = &config.bounds;
        if rng.random::<f64>() < f.dynamics_step {
            let sign = random_sign(rng);
            if chance(rng, f.tau) {
                field.tau = b.tau.clamp(field.tau + sign * config.steps.tau);
            }
            if chance(rng, f.h) {
                field.h = b.h.clamp(field.h + sign * config.steps.h);
            }
        } else {
            field.tau = draw::uniform(rng, b.tau);
            field.h = draw::uniform(rng, b.h);
        }
    } else {
        field.kernel = draw::self_kernel(config, rng);
    }
}

/// Mutates one coupling gene: steps its kernel parameters, flips the sign of its amplitude, or
/// redraws its kernel as for a new coupling, by the configured branch probabilities.
pub fn mutate_coupling_gene(
    coupling: &mut CouplingGene,
    config: &EvolutionConfig,
    rng: &mut impl Rng,
) {
    let m = &config.coupling_mutation;
    let branch = rng.random::<f64>();
    if branch < m.kernel {
        let signed = config.quirks.signed_amplitude_clamp;
        step_kernel(&mut coupling.kernel, &m.kernel_steps, config, signed, rng);
    } else if branch < m.kernel + m.flip_sign {
        flip_sign(&mut coupling.kernel);
    } else {
        coupling.kernel = draw::coupling_kernel(config, rng);
    }
}

/// Turns an excitatory coupling kernel inhibitory and back: negates A, or A_exc.
pub fn flip_sign(kernel: &mut KernelSpec) {
    match kernel {
        KernelSpec::Gaussian { a, .. } => *a = -*a,
        KernelSpec::MexicanHat { a_exc, .. } => *a_exc = -*a_exc,
    }
}

/// Steps the parameters of `kernel` that `rates` pick (amplitude: A, or A_exc and A_inh each;
/// width: sigma, or sigma_exc and sigma_inh each; global: A_glob), all in one random direction.
/// `signed`: the authors' code's amplitude step (quirk `signed_amplitude_clamp`).
pub fn step_kernel(
    kernel: &mut KernelSpec,
    rates: &KernelStepRates,
    config: &EvolutionConfig,
    signed: bool,
    rng: &mut impl Rng,
) {
    let sign = random_sign(rng);
    let (b, s) = (&config.bounds, &config.steps);
    match kernel {
        KernelSpec::Gaussian { a, sigma, a_glob } => {
            let (b, s) = (&b.gaussian, &s.gaussian);
            if chance(rng, rates.amplitude) {
                *a = step_amplitude(*a, sign * s.amplitude, b.amplitude, signed);
            }
            if chance(rng, rates.width) {
                *sigma = b.sigma.clamp(*sigma + sign * s.sigma);
            }
            if chance(rng, rates.global) {
                *a_glob = b.a_glob.clamp(*a_glob + sign * s.a_glob);
            }
        }
        KernelSpec::MexicanHat {
            a_exc,
            sigma_exc,
            a_inh,
            sigma_inh,
            a_glob,
        } => {
            let (b, s) = (&b.mexican_hat, &s.mexican_hat);
            if chance(rng, rates.amplitude) {
                *a_exc = step_amplitude(*a_exc, sign * s.a_exc, b.a_exc, signed);
            }
            if chance(rng, rates.amplitude) {
                // A_inh is a magnitude in every genome; the quirk concerned the signed A_exc.
                *a_inh = step_amplitude(*a_inh, sign * s.a_inh, b.a_inh, false);
            }
            if chance(rng, rates.width) {
                *sigma_exc = b.sigma_exc.clamp(*sigma_exc + sign * s.sigma_exc);
            }
            if chance(rng, rates.width) {
                *sigma_inh = b.sigma_inh.clamp(*sigma_inh + sign * s.sigma_inh);
            }
            if chance(rng, rates.global) {
                *a_glob = b.a_glob.clamp(*a_glob + sign * s.a_glob);
            }
        }
    }
}

/// A signed amplitude after a step of `delta`, its magnitude clamped to `magnitude`.
///
/// Paper: the step applies to the magnitude and the sign is kept. `signed` (the code): the step
/// applies to the signed value, which is clamped to the magnitude bounds and then given the old
/// sign, so an inhibitory amplitude collapses to minus the lower bound (-1 with the paper's bounds).
fn step_amplitude(amplitude: f64, delta: f64, magnitude: Range, signed: bool) -> f64 {
    let sign = if amplitude < 0.0 { -1.0 } else { 1.0 };
    if signed {
        sign * magnitude.clamp(amplitude + delta)
    } else {
        sign * magnitude.clamp(amplitude.abs() + delta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitude_steps_keep_the_sign() {
        let r = Range::new(1.0, 30.0);
        assert_eq!(step_amplitude(-5.0, 1.0, r, false), -6.0);
        assert_eq!(step_amplitude(-5.0, -1.0, r, false), -4.0);
        assert_eq!(step_amplitude(-1.0, -1.0, r, false), -1.0);
        assert_eq!(step_amplitude(30.0, 1.0, r, false), 30.0);
        // The code's step resets an inhibitory amplitude to -1.
        assert_eq!(step_amplitude(-5.0, 1.0, r, true), -1.0);
        assert_eq!(step_amplitude(5.0, 1.0, r, true), 6.0);
    }

    #[test]
    fn flipping_twice_restores_the_kernel() {
        let mut k = KernelSpec::MexicanHat {
            a_exc: 7.0,
            sigma_exc: 2.0,
            a_inh: 5.0,
            sigma_inh: 4.0,
            a_glob: -0.1,
        };
        let before = k;
        flip_sign(&mut k);
        assert_eq!(k.amplitude(), -7.0);
        flip_sign(&mut k);
        assert_eq!(k, before);
    }
}
