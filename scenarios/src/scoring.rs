//! Scoring functions with partial credit, so that evolution has a gradient to climb.

use controller::settings::circular_distance;
use controller::Bump;
use serde::{Deserialize, Serialize};

/// Weights of the terms of a bump score, and the position tolerance.
///
/// Paper: count 0.5, position 0.5, no amplitude or width terms, one sample of tolerance.
/// Authors' code: 0.45, 0.45, 0.05, 0.05, no tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scoring {
    /// Weight of the bump-count term 1 / (1 + |k - n|).
    pub count: f64,
    /// Weight of the position terms, shared among the k target positions.
    pub position: f64,
    /// Weight of the amplitude terms 1 / (1 + |amp - A*|) (used only when a check gives A*).
    pub amplitude: f64,
    /// Weight of the width terms 1 / (1 + |width - W*|) (used only when a check gives W*).
    pub width: f64,
    /// Position error allowed before it counts: e = max(0, |c - p| - tolerance).
    pub tolerance: f64,
}

impl Default for Scoring {
    fn default() -> Self {
        Scoring {
            count: 0.5,
            position: 0.5,
            amplitude: 0.0,
            width: 0.0,
            tolerance: 1.0,
        }
    }
}

/// Targets of the amplitude and width terms, when a check sets them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShapeTargets {
    /// Expected bump amplitude A*.
    pub amplitude: Option<f64>,
    /// Expected bump width W*.
    pub width: Option<f64>,
}

impl Scoring {
    fn error(&self, c: f64, p: f64, period: f64) -> f64 {
        (circular_distance(c, p, period) - self.tolerance).max(0.0)
    }

    fn shape(&self, bump: &Bump, targets: ShapeTargets, share: f64) -> f64 {
        let mut s = 0.0;
        if let Some(a) = targets.amplitude {
            s += share * self.amplitude / (1.0 + (bump.amplitude - a).abs());
        }
        if let Some(w) = targets.width {
            s += share * self.width / (1.0 + (bump.width - w).abs());
        }
        s
    }

    /// Exactly one bump at each of `positions`: 0 with no bump, else
    /// count / (1 + |k - n|) + sum_p (position / k) / (1 + e_p), bumps matched one-to-one to
    /// targets, closest pairs first; a target left without a bump earns nothing for its position.
    pub fn bumps_at(
        &self,
        bumps: &[Bump],
        positions: &[f64],
        targets: ShapeTargets,
        period: f64,
    ) -> f64 {
        if bumps.is_empty() || positions.is_empty() {
            return 0.0;
        }
        let k = positions.len() as f64;
        let mut score = self.count / (1.0 + (k - bumps.len() as f64).abs());
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (t, &p) in positions.iter().enumerate() {
            for (b, bump) in bumps.iter().enumerate() {
                pairs.push((self.error(bump.centroid, p, period), t, b));
            }
        }
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
        let (mut target_used, mut bump_used) =
            (vec![false; positions.len()], vec![false; bumps.len()]);
        for (e, t, b) in pairs {
            if target_used[t] || bump_used[b] {
                continue;
            }
            target_used[t] = true;
            bump_used[b] = true;
            score += self.position / k / (1.0 + e) + self.shape(&bumps[b], targets, 1.0 / k);
        }
        score
    }

    /// Just one bump, at any one of `positions` (the authors' "one bump at 10 or 50"):
    /// count / (1 + |1 - n|) + position / (1 + min over bumps and targets of e).
    pub fn one_of(
        &self,
        bumps: &[Bump],
        positions: &[f64],
        targets: ShapeTargets,
        period: f64,
    ) -> f64 {
        let best = bumps
            .iter()
            .flat_map(|b| {
                positions
                    .iter()
                    .map(move |&p| (self.error(b.centroid, p, period), b))
            })
            .min_by(|x, y| x.0.total_cmp(&y.0));
        match best {
            None => 0.0,
            Some((e, bump)) => {
                self.count / (1.0 + (1.0 - bumps.len() as f64).abs())
                    + self.position / (1.0 + e)
                    + self.shape(bump, targets, 1.0)
            }
        }
    }
}

/// No supra-threshold activation: 1 if max u <= 0, else 1 / (1 + max u).
pub fn no_bump(max_u: f64) -> f64 {
    if max_u <= 0.0 {
        1.0
    } else {
        1.0 / (1.0 + max_u)
    }
}

/// A trough (negative pre-shape) at `position`: half for having no bump (as [`no_bump`]), half for
/// the field's lowest sample lying at the position, 1 / (1 + e) with e the error of the minimum.
pub fn trough_at(
    u: &[f64],
    position: f64,
    coordinate: impl Fn(usize) -> f64,
    tolerance: f64,
    period: f64,
) -> f64 {
    let max_u = u.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lowest = u
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| coordinate(i));
    let Some(lowest) = lowest else { return 0.0 };
    let e = (circular_distance(lowest, position, period) - tolerance).max(0.0);
    0.5 * no_bump(max_u) + 0.5 / (1.0 + e)
}

/// Back near rest: 1 / (1 + max |u - h|).
pub fn at_rest(u: &[f64], h: f64) -> f64 {
    let deviation = u.iter().map(|v| (v - h).abs()).fold(0.0, f64::max);
    1.0 / (1.0 + deviation)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bump(c: f64) -> Bump {
        Bump {
            centroid: c,
            amplitude: 4.0,
            width: 4.0,
        }
    }

    const P: f64 = 60.0;

    #[test]
    fn one_bump_exact_and_off_by_tolerance_scores_one() {
        let s = Scoring::default();
        let none = ShapeTargets::default();
        assert_eq!(s.bumps_at(&[bump(30.0)], &[30.0], none, P), 1.0);
        assert_eq!(s.bumps_at(&[bump(31.0)], &[30.0], none, P), 1.0);
        // 3 samples off: e = 2 -> 0.5 + 0.5 / 3.
        assert!((s.bumps_at(&[bump(33.0)], &[30.0], none, P) - (0.5 + 0.5 / 3.0)).abs() < 1e-12);
        // Two bumps where one is wanted: 0.5 / 2 + 0.5.
        assert!((s.bumps_at(&[bump(30.0), bump(10.0)], &[30.0], none, P) - 0.75).abs() < 1e-12);
        assert_eq!(s.bumps_at(&[], &[30.0], none, P), 0.0);
    }

    #[test]
    fn position_error_is_periodic() {
        let s = Scoring::default();
        assert_eq!(
            s.bumps_at(&[bump(60.0)], &[1.0], ShapeTargets::default(), P),
            1.0
        );
        assert_eq!(
            s.bumps_at(&[bump(1.0)], &[60.0], ShapeTargets::default(), P),
            1.0
        );
    }

    #[test]
    fn two_bumps_match_one_to_one() {
        let s = Scoring::default();
        let none = ShapeTargets::default();
        assert_eq!(
            s.bumps_at(&[bump(10.0), bump(50.0)], &[10.0, 50.0], none, P),
            1.0
        );
        // One bump cannot serve both targets: 0.5 / 2 + 0.25 (matched) + 0 (unmatched).
        assert!((s.bumps_at(&[bump(10.0)], &[10.0, 50.0], none, P) - 0.5).abs() < 1e-12);
        // Two bumps both near 10: the second target gets the far one.
        let got = s.bumps_at(&[bump(10.0), bump(12.0)], &[10.0, 50.0], none, P);
        // 12 -> 50 is 22 samples the short way round the periodic field.
        let e: f64 = 22.0 - 1.0;
        assert!((got - (0.5 + 0.25 + 0.25 / (1.0 + e))).abs() < 1e-12);
    }

    #[test]
    fn shape_terms_follow_their_weights() {
        let s = Scoring {
            count: 0.45,
            position: 0.45,
            amplitude: 0.05,
            width: 0.05,
            tolerance: 0.0,
        };
        let t = ShapeTargets {
            amplitude: Some(4.0),
            width: Some(4.0),
        };
        assert!((s.bumps_at(&[bump(30.0)], &[30.0], t, P) - 1.0).abs() < 1e-12);
        let t = ShapeTargets {
            amplitude: Some(6.0),
            width: Some(4.0),
        };
        assert!((s.bumps_at(&[bump(30.0)], &[30.0], t, P) - (0.95 + 0.05 / 3.0)).abs() < 1e-12);
        // Without tolerance one sample off costs.
        assert!(s.bumps_at(&[bump(31.0)], &[30.0], ShapeTargets::default(), P) < 0.9);
    }

    #[test]
    fn one_of_takes_the_nearest_target() {
        let s = Scoring::default();
        let none = ShapeTargets::default();
        assert_eq!(s.one_of(&[bump(50.0)], &[10.0, 50.0], none, P), 1.0);
        assert!((s.one_of(&[bump(10.0), bump(50.0)], &[10.0, 50.0], none, P) - 0.75).abs() < 1e-12);
        assert_eq!(s.one_of(&[], &[10.0, 50.0], none, P), 0.0);
    }

    #[test]
    fn no_bump_rest_and_trough() {
        assert_eq!(no_bump(-3.6), 1.0);
        assert_eq!(no_bump(0.0), 1.0);
        assert!((no_bump(1.0) - 0.5).abs() < 1e-12);
        assert_eq!(at_rest(&[-5.0, -5.0], -5.0), 1.0);
        assert!((at_rest(&[-5.0, -4.0], -5.0) - 0.5).abs() < 1e-12);
        let mut u = vec![-5.0; 60];
        u[29] = -8.0;
        let coord = |i: usize| (i + 1) as f64;
        assert_eq!(trough_at(&u, 30.0, coord, 1.0, P), 1.0);
        assert!(trough_at(&u, 10.0, coord, 1.0, P) < 0.6);
    }
}
