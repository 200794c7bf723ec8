//! Gaussian stimuli on input fields.

use serde::{Deserialize, Serialize};

use crate::real::Real;
use crate::settings::{circular_distance, DnfSettings};

/// Reference stimulus amplitude (used in evolution and on the robot).
pub const DEFAULT_STIMULUS_AMPLITUDE: f64 = 6.0;
/// Reference stimulus width.
pub const DEFAULT_STIMULUS_SIGMA: f64 = 3.0;

/// S(x) = amplitude * exp(-d^2 / (2 sigma^2)), d the circular distance from x to `position`.
/// Not normalised. Positions are 1-based field coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stimulus {
    /// Centre, in 1-based field coordinates.
    pub position: f64,
    /// Peak height (0 = removed).
    pub amplitude: f64,
    /// Width.
    pub sigma: f64,
}

impl Stimulus {
    /// A stimulus with the reference amplitude and width at `position`.
    pub fn at(position: f64) -> Self {
        Stimulus {
            position,
            amplitude: DEFAULT_STIMULUS_AMPLITUDE,
            sigma: DEFAULT_STIMULUS_SIGMA,
        }
    }

    /// Adds this stimulus to `out` (one value per sample of the grid).
    pub fn add_to(&self, out: &mut [Real], settings: &DnfSettings) {
        let period = settings.period();
        for (i, v) in out.iter_mut().take(settings.size).enumerate() {
            let d = circular_distance(settings.coordinate(i), self.position, period);
            *v += (self.amplitude * (-d * d / (2.0 * self.sigma * self.sigma)).exp()) as Real;
        }
    }
}
