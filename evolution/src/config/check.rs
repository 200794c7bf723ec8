//! The value rules of the evolution configuration, each message naming its key path.

use controller::KernelSpec;

use crate::config::{KernelStepRates, Range};

/// Collects problems while the configuration is walked.
#[derive(Debug, Default)]
pub(crate) struct Checker(Vec<String>);

/// Branch probabilities may differ from 1 by rounding only.
const SUM_TOLERANCE: f64 = 1e-9;

impl Checker {
    pub(crate) fn add(&mut self, key: &str, message: String) {
        self.0.push(format!("{key}: {message}"));
    }

    /// Ok when nothing was found.
    pub(crate) fn finish(self) -> Result<(), Vec<String>> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(self.0)
        }
    }

    /// A finite number; returns whether it is.
    pub(crate) fn finite(&mut self, key: &str, v: f64) -> bool {
        if v.is_finite() {
            return true;
        }
        self.add(key, format!("{v} is not a finite number"));
        false
    }

    /// A finite number >= 0.
    pub(crate) fn non_negative(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.add(key, format!("must not be negative, got {v}"));
        }
    }

    /// A finite number > 0.
    pub(crate) fn positive(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.add(key, format!("must be positive, got {v}"));
        }
    }

    /// A count of at least 1.
    pub(crate) fn positive_count(&mut self, key: &str, v: usize) {
        if v == 0 {
            self.add(key, "must be at least 1, got 0".to_string());
        }
    }

    /// A probability in [0, 1].
    pub(crate) fn probability(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && !(0.0..=1.0).contains(&v) {
            self.add(key, format!("probability {v} is outside [0, 1]"));
        }
    }

    /// Finite ends with min <= max; `positive`: min > 0 too (tau and widths).
    pub(crate) fn range(&mut self, key: &str, r: Range, positive: bool) {
        let ends_finite =
            self.finite(&format!("{key}.min"), r.min) & self.finite(&format!("{key}.max"), r.max);
        if !ends_finite {
            return;
        }
        if r.min > r.max {
            self.add(key, format!("min {} > max {}", r.min, r.max));
        }
        if positive && r.min <= 0.0 {
            self.add(key, format!("min must be positive, got {}", r.min));
        }
    }

    /// A range of magnitudes: as `range`, and min >= 0 (the sign is carried separately).
    pub(crate) fn magnitude_range(&mut self, key: &str, r: Range) {
        self.range(key, r, false);
        if r.min.is_finite() && r.min < 0.0 {
            self.add(
                key,
                format!("min is a magnitude and must not be negative, got {}", r.min),
            );
        }
    }

    /// Probabilities of exclusive branches: each in [0, 1], summing to 1.
    pub(crate) fn branches(&mut self, section: &str, branches: &[(&str, f64)]) {
        for (name, v) in branches {
            self.probability(&format!("{section}.{name}"), *v);
        }
        let sum: f64 = branches.iter().map(|(_, v)| v).sum();
        if sum.is_finite() && (sum - 1.0).abs() > SUM_TOLERANCE {
            let names: Vec<String> = branches
                .iter()
                .map(|(n, _)| format!("{section}.{n}"))
                .collect();
            self.add(
                section,
                format!("{} must sum to 1, got {sum}", names.join(" + ")),
            );
        }
    }

    /// Per-parameter step probabilities.
    pub(crate) fn step_rates(&mut self, key: &str, r: &KernelStepRates) {
        self.probability(&format!("{key}.amplitude"), r.amplitude);
        self.probability(&format!("{key}.width"), r.width);
        self.probability(&format!("{key}.global"), r.global);
    }

    /// A kernel the genome rules accept: finite parameters, positive widths.
    pub(crate) fn kernel(&mut self, key: &str, kernel: &KernelSpec) {
        for (name, v) in kernel.parameters() {
            let path = format!("{key}.{name}");
            if name.starts_with("sigma") {
                self.positive(&path, v);
            } else {
                self.finite(&path, v);
            }
        }
    }
}
