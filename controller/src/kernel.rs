//! Interaction kernels: normalised Gaussians and Mexican hats on a truncated periodic support,
//! plus a global term. Self-kernels and field-to-field couplings use the same two kinds.

use serde::{Deserialize, Serialize};

use crate::error::ControllerError;
use crate::real::Real;
use crate::settings::DnfSettings;

/// A kernel as a genome stores it. Amplitudes carry the sign (negative = inhibitory); `a_glob`
/// is the global term, stored negative for inhibition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum KernelSpec {
    /// w(x) = a * g_sigma(x), plus a_glob * sum(f).
    Gaussian { a: f64, sigma: f64, a_glob: f64 },
    /// w(x) = a_exc * g_sigma_exc(x) - a_inh * g_sigma_inh(x), plus a_glob * sum(f).
    MexicanHat {
        a_exc: f64,
        sigma_exc: f64,
        a_inh: f64,
        sigma_inh: f64,
        a_glob: f64,
    },
}

impl KernelSpec {
    /// The kernel's main (excitatory) amplitude: A of a Gaussian, A_exc of a Mexican hat.
    pub fn amplitude(&self) -> f64 {
        match *self {
            KernelSpec::Gaussian { a, .. } => a,
            KernelSpec::MexicanHat { a_exc, .. } => a_exc,
        }
    }

    /// The kernel's main width: sigma of a Gaussian, sigma_exc of a Mexican hat.
    pub fn width(&self) -> f64 {
        match *self {
            KernelSpec::Gaussian { sigma, .. } => sigma,
            KernelSpec::MexicanHat { sigma_exc, .. } => sigma_exc,
        }
    }

    /// The global (field-wide) coefficient.
    pub fn global(&self) -> f64 {
        match *self {
            KernelSpec::Gaussian { a_glob, .. } | KernelSpec::MexicanHat { a_glob, .. } => a_glob,
        }
    }

    /// Short name of the kernel kind, as in the genome format.
    pub fn kind(&self) -> &'static str {
        match self {
            KernelSpec::Gaussian { .. } => "gaussian",
            KernelSpec::MexicanHat { .. } => "mexican_hat",
        }
    }

    /// Every numeric parameter with its genome-format name.
    pub fn parameters(&self) -> Vec<(&'static str, f64)> {
        match *self {
            KernelSpec::Gaussian { a, sigma, a_glob } => {
                vec![("a", a), ("sigma", sigma), ("a_glob", a_glob)]
            }
            KernelSpec::MexicanHat {
                a_exc,
                sigma_exc,
                a_inh,
                sigma_inh,
                a_glob,
            } => vec![
                ("a_exc", a_exc),
                ("sigma_exc", sigma_exc),
                ("a_inh", a_inh),
                ("sigma_inh", sigma_inh),
                ("a_glob", a_glob),
            ],
        }
    }

    /// Checks that every parameter is finite and every width positive; `owner` names the kernel in errors.
    pub fn validate(&self, owner: &str) -> Result<(), ControllerError> {
        for (name, value) in self.parameters() {
            let why = if !value.is_finite() {
                Some("must be finite")
            } else if name.starts_with("sigma") && value <= 0.0 {
                Some("must be positive")
            } else {
                None
            };
            if let Some(why) = why {
                return Err(ControllerError::KernelParameter {
                    owner: owner.to_string(),
                    name: name.to_string(),
                    value,
                    why: why.to_string(),
                });
            }
        }
        Ok(())
    }
}

/// A kernel sampled on the grid: weights on the integer offsets [-r0, r1] and the global coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    /// taps[k] is the weight at offset x = k - r0.
    taps: Vec<Real>,
    r0: usize,
    global: Real,
}

/// Half-widths [r0, r1] of the truncated support for a kernel of width `sigma`.
///
/// r = ceil(support_sigmas * sigma / dx), clamped so the support never covers a sample twice
/// (r0 <= (N - 1) / 2, r1 <= N / 2: for N = 60, 29 and 30).
pub fn support(sigma: f64, settings: &DnfSettings) -> (usize, usize) {
    let r = (settings.support_sigmas * sigma / settings.dx).ceil();
    let r = if r.is_finite() && r > 0.0 {
        r.min(settings.size as f64) as usize
    } else {
        0
    };
    let n = settings.size;
    (r.min((n - 1) / 2), r.min(n / 2))
}

/// exp(-x^2 / (2 s^2)) on offsets [-r0, r1], normalised to sum 1 over that support.
fn normalised_gaussian(sigma: f64, r0: usize, r1: usize, dx: f64) -> Vec<f64> {
    let mut g: Vec<f64> = (-(r0 as i64)..=r1 as i64)
        .map(|x| {
            let d = x as f64 * dx;
            (-d * d / (2.0 * sigma * sigma)).exp()
        })
        .collect();
    let sum: f64 = g.iter().sum();
    g.iter_mut().for_each(|v| *v /= sum);
    g
}

impl Kernel {
    /// Samples `spec` on the grid of `settings` (the spec must have been validated).
    pub fn new(spec: &KernelSpec, settings: &DnfSettings) -> Self {
        let (weights, r0, global) = match *spec {
            KernelSpec::Gaussian { a, sigma, a_glob } => {
                let (r0, r1) = support(sigma, settings);
                let g = normalised_gaussian(sigma, r0, r1, settings.dx);
                (g.iter().map(|v| a * v).collect::<Vec<f64>>(), r0, a_glob)
            }
            KernelSpec::MexicanHat {
                a_exc,
                sigma_exc,
                a_inh,
                sigma_inh,
                a_glob,
            } => {
                // The support follows the wider of the components that contribute at all.
                let widest = match (a_exc != 0.0, a_inh != 0.0) {
                    (true, false) => sigma_exc,
                    (false, true) => sigma_inh,
                    _ => sigma_exc.max(sigma_inh),
                };
                let (r0, r1) = support(widest, settings);
                let exc = normalised_gaussian(sigma_exc, r0, r1, settings.dx);
                let inh = normalised_gaussian(sigma_inh, r0, r1, settings.dx);
                let w = exc
                    .iter()
                    .zip(&inh)
                    .map(|(e, i)| a_exc * e - a_inh * i)
                    .collect();
                (w, r0, a_glob)
            }
        };
        Kernel {
            taps: weights.iter().map(|&w| w as Real).collect(),
            r0,
            global: global as Real,
        }
    }

    /// Weights on offsets -r0..=r1 (index k is offset k - r0).
    pub fn taps(&self) -> &[Real] {
        &self.taps
    }

    /// Largest negative offset of the support.
    pub fn r0(&self) -> usize {
        self.r0
    }

    /// Largest positive offset of the support.
    pub fn r1(&self) -> usize {
        self.taps.len() - 1 - self.r0
    }

    /// Coefficient of the global term (multiplies the sum of the source's output).
    pub fn global(&self) -> Real {
        self.global
    }

    /// Sum of all weights (A for a Gaussian, A_exc - A_inh for a Mexican hat).
    pub fn sum(&self) -> f64 {
        self.taps.iter().map(|&w| w as f64).sum()
    }

    /// The kernel laid out on the circle: entry m is the weight of offset x with x = m (mod N).
    pub fn circular(&self, n: usize) -> Vec<Real> {
        let mut c = vec![0.0; n];
        for (k, &w) in self.taps.iter().enumerate() {
            let x = k as i64 - self.r0 as i64;
            c[x.rem_euclid(n as i64) as usize] += w;
        }
        c
    }
}
