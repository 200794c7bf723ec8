//! Read-out of bumps (peaks) of supra-threshold activation.

use serde::{Deserialize, Serialize};

use crate::settings::DnfSettings;

/// One bump: a maximal run of samples above threshold, on the periodic field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bump {
    /// Midpoint of the first and last sample's 1-based coordinates (in (0.5 dx, N dx + 0.5 dx]).
    pub centroid: f64,
    /// Largest activation in the run.
    pub amplitude: f64,
    /// Number of samples in the run minus one, in coordinate units.
    pub width: f64,
}

/// Finds every bump of `u` (its first `settings.size` values). A run that reaches the last sample
/// and continues at the first is one bump: the field is periodic.
pub fn bumps<T: Copy + Into<f64>>(u: &[T], settings: &DnfSettings) -> Vec<Bump> {
    let n = settings.size.min(u.len());
    let above = |i: usize| u[i].into() > settings.bump_threshold;
    if n == 0 {
        return Vec::new();
    }
    // Runs as (first index, length), with indices allowed to pass n when wrapping.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if above(i) {
            let start = i;
            while i < n && above(i) {
                i += 1;
            }
            runs.push((start, i - start));
        } else {
            i += 1;
        }
    }
    if runs.len() > 1 && runs[0].0 == 0 {
        let last = runs.len() - 1;
        if runs[last].0 + runs[last].1 == n {
            // The last run continues through the wrap into the first one.
            let first = runs.remove(0);
            let last = runs.len() - 1;
            runs[last].1 += first.1;
        }
    }
    runs.into_iter()
        .map(|(start, len)| {
            let amplitude = (start..start + len)
                .map(|j| u[j % n].into())
                .fold(f64::NEG_INFINITY, f64::max);
            let first = settings.coordinate(start);
            let last = settings.coordinate(start + len - 1);
            let mut centroid = (first + last) / 2.0;
            if centroid > settings.period() + 0.5 * settings.dx {
                centroid -= settings.period();
            }
            Bump {
                centroid,
                amplitude,
                width: (len - 1) as f64 * settings.dx,
            }
        })
        .collect()
}

/// Largest activation of the field's first `settings.size` values.
pub fn max_activation<T: Copy + Into<f64>>(u: &[T], settings: &DnfSettings) -> f64 {
    u.iter()
        .take(settings.size)
        .map(|&v| v.into())
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(values: &[(usize, f64)]) -> Vec<f64> {
        let mut u = vec![-3.0; 60];
        for &(i, v) in values {
            u[i] = v;
        }
        u
    }

    #[test]
    fn plain_bump() {
        let u = field(&[(8, 1.0), (9, 2.5), (10, 1.0)]);
        let b = bumps(&u, &DnfSettings::default());
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].centroid, 10.0);
        assert_eq!(b[0].amplitude, 2.5);
        assert_eq!(b[0].width, 2.0);
    }

    #[test]
    fn two_bumps() {
        let u = field(&[(9, 1.0), (49, 2.0), (50, 2.0)]);
        let b = bumps(&u, &DnfSettings::default());
        assert_eq!(b.len(), 2);
        assert_eq!((b[0].centroid, b[1].centroid), (10.0, 50.5));
    }

    #[test]
    fn wrapped_bump_is_one_bump() {
        let u = field(&[(58, 1.0), (59, 3.0), (0, 2.0), (1, 1.0)]);
        let b = bumps(&u, &DnfSettings::default());
        assert_eq!(b.len(), 1, "{b:?}");
        // Coordinates 59, 60, 61 (= 1), 62 (= 2): centroid 60.5, width 3.
        assert_eq!(b[0].centroid, 60.5);
        assert_eq!(b[0].width, 3.0);
        assert_eq!(b[0].amplitude, 3.0);
        let u = field(&[(59, 1.0), (0, 2.0), (1, 1.0), (2, 1.0)]);
        let b = bumps(&u, &DnfSettings::default());
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].centroid, 1.5);
    }

    #[test]
    fn no_bump() {
        assert!(bumps(&field(&[]), &DnfSettings::default()).is_empty());
        // At threshold is not above it.
        assert!(bumps(&field(&[(5, 1e-5)]), &DnfSettings::default()).is_empty());
    }

    #[test]
    fn whole_field_above_is_one_bump() {
        let u = vec![1.0; 60];
        let b = bumps(&u, &DnfSettings::default());
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].width, 59.0);
    }
}
