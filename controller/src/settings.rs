//! Numerical settings of a DNF simulation, with the reference implementation's defaults.

use serde::{Deserialize, Serialize};

use crate::error::ControllerError;

/// How kernels are convolved with field outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ConvolutionMethod {
    /// Direct periodic convolution over each kernel's truncated support (measured faster for N = 60).
    #[default]
    Direct,
    /// Spectral convolution with rustfft (one forward transform per source field, one inverse per target).
    Fft,
}

/// The fewest samples a field may have: a bump needs a neighbour.
pub const MIN_SIZE: usize = 2;

/// The most samples a field may have: the task's fields have 60, and each step's cost grows
/// with the samples, so 100,000 is room for any field while a size of billions is refused.
pub const MAX_SIZE: usize = 100_000;

/// Grid, time step, noise and read-out settings shared by every field of an architecture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DnfSettings {
    /// Samples per field (reference: 60, one sample = 1 cm of table).
    pub size: usize,
    /// Spacing of samples in field coordinates; sample i sits at (i + 1) * dx.
    pub dx: f64,
    /// Euler time step, in the unit of tau (reference: 5).
    pub dt: f64,
    /// Noise strength q; the noise term is q / sqrt(dt) * N(0, 1) per sample and step (reference: 0.015).
    pub noise_strength: f64,
    /// Whether noise is simulated at all (off only for deterministic checks).
    pub noise: bool,
    /// A bump is a run of samples with activation above this level (reference: 1e-5).
    pub bump_threshold: f64,
    /// Shift x0 of the sigmoid output g(u) = 1 / (1 + exp(-beta (u - x0))) (reference: 0).
    pub sigmoid_shift: f64,
    /// Kernels are truncated at ceil(support_sigmas * sigma) samples each side (reference: 5).
    pub support_sigmas: f64,
    /// How convolutions are computed.
    pub convolution: ConvolutionMethod,
}

impl Default for DnfSettings {
    fn default() -> Self {
        Self {
            size: 60,
            dx: 1.0,
            dt: 5.0,
            noise_strength: 0.015,
            noise: true,
            bump_threshold: 1e-5,
            sigmoid_shift: 0.0,
            support_sigmas: 5.0,
            convolution: ConvolutionMethod::Direct,
        }
    }
}

impl DnfSettings {
    /// Reads settings from TOML text, as a `--settings` file holds them (missing keys keep
    /// their defaults), and checks them; `origin` names the text in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ControllerError> {
        let file_error = |message: String| ControllerError::SettingsFile {
            origin: origin.to_string(),
            message,
        };
        let settings: Self =
            toml::from_str(text).map_err(|e| file_error(e.to_string().trim_end().to_string()))?;
        settings.validate().map_err(|e| file_error(e.to_string()))?;
        Ok(settings)
    }

    /// Checks that every setting is usable, naming the first one that is not.
    pub fn validate(&self) -> Result<(), ControllerError> {
        let bad = |name: &str, value: f64, why: &str| {
            Err(ControllerError::Setting {
                name: name.to_string(),
                value,
                why: why.to_string(),
            })
        };
        if !(MIN_SIZE..=MAX_SIZE).contains(&self.size) {
            return bad(
                "size",
                self.size as f64,
                &format!("must be between {MIN_SIZE} and {MAX_SIZE} samples"),
            );
        }
        if !(self.dx.is_finite() && self.dx > 0.0) {
            return bad("dx", self.dx, "must be a positive finite number");
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "must be a positive finite number");
        }
        if !(self.noise_strength.is_finite() && self.noise_strength >= 0.0) {
            return bad(
                "noise_strength",
                self.noise_strength,
                "must be finite and not negative",
            );
        }
        if !self.bump_threshold.is_finite() {
            return bad("bump_threshold", self.bump_threshold, "must be finite");
        }
        if !self.sigmoid_shift.is_finite() {
            return bad("sigmoid_shift", self.sigmoid_shift, "must be finite");
        }
        if !(self.support_sigmas.is_finite() && self.support_sigmas > 0.0) {
            return bad(
                "support_sigmas",
                self.support_sigmas,
                "must be a positive finite number",
            );
        }
        Ok(())
    }

    /// 1-based field coordinate of sample index `i`.
    pub fn coordinate(&self, i: usize) -> f64 {
        (i + 1) as f64 * self.dx
    }

    /// Length of the periodic field in coordinate units.
    pub fn period(&self) -> f64 {
        self.size as f64 * self.dx
    }
}

/// Distance between two positions on a periodic field of length `period` (the shorter way round).
pub fn circular_distance(a: f64, b: f64, period: f64) -> f64 {
    let d = (a - b).rem_euclid(period);
    d.min(period - d)
}
