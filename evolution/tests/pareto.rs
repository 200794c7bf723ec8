//! The Pareto machinery on hand-made objective vectors whose fronts and crowding distances are
//! known: dominance, fast non-dominated sorting, crowding distance (ties, duplicates, one
//! point, boundary points at infinity), and the ranking selection compares members by.

use evolution::neat::pareto::{crowding, dominates, fronts, ParetoRanking};
use proptest::prelude::*;

const INF: f64 = f64::INFINITY;

/// Distances equal to `expected`, infinities exactly, finite values to rounding.
fn assert_distances(got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{got:?}");
    for (g, e) in got.iter().zip(expected) {
        if e.is_infinite() {
            assert_eq!(g, e, "{got:?} against {expected:?}");
        } else {
            assert!((g - e).abs() < 1e-12, "{got:?} against {expected:?}");
        }
    }
}

fn points(rows: &[&[f64]]) -> Vec<Vec<f64>> {
    rows.iter().map(|r| r.to_vec()).collect()
}

#[test]
fn dominance_asks_for_no_worse_everywhere_and_better_somewhere() {
    assert!(dominates(&[1.0, 1.0], &[0.0, 1.0]));
    assert!(!dominates(&[0.0, 1.0], &[1.0, 1.0]));
    // Equal vectors: neither dominates.
    assert!(!dominates(&[0.5, 0.5], &[0.5, 0.5]));
    // A trade-off: neither dominates.
    assert!(!dominates(&[1.0, 0.0], &[0.0, 1.0]));
    assert!(!dominates(&[0.0, 1.0], &[1.0, 0.0]));
    // A NaN or a missing objective is the worst value.
    assert!(dominates(&[0.0, 1.0], &[f64::NAN, 1.0]));
    assert!(!dominates(&[f64::NAN, 1.0], &[0.0, 1.0]));
    assert!(dominates(&[0.0], &[]));
    assert!(dominates(&[0.2, 0.1], &[0.2]));
}

#[test]
fn fronts_of_a_known_set() {
    let p = points(&[
        &[1.0, 0.0], // 0: first front (best on f1)
        &[0.0, 1.0], // 1: first front (best on f2)
        &[0.5, 0.5], // 2: first front
        &[0.4, 0.4], // 3: dominated by 2 and 5 only
        &[0.0, 0.0], // 4: dominated by every other point
        &[0.5, 0.5], // 5: a duplicate of 2, on the same front
        &[0.4, 0.1], // 6: dominated by 2, 3 and 5: third front
    ]);
    assert_eq!(
        fronts(&p),
        vec![vec![0, 1, 2, 5], vec![3], vec![6], vec![4]]
    );
    let ranking = ParetoRanking::new(&p);
    assert_eq!(ranking.rank, vec![0, 0, 0, 1, 3, 0, 2]);
    // The score falls linearly with the front: 1, 3/4, 2/4, 1/4.
    let scores: Vec<f64> = (0..p.len()).map(|i| ranking.score(i)).collect();
    assert_eq!(scores, vec![1.0, 1.0, 1.0, 0.75, 0.25, 1.0, 0.5]);
    assert!((0..p.len()).all(|i| ranking.first_front(i) == (ranking.rank[i] == 0)));
}

#[test]
fn no_points_no_fronts_and_one_point_one_front() {
    assert!(fronts(&[]).is_empty());
    assert_eq!(fronts(&points(&[&[0.3, 0.7]])), vec![vec![0]]);
    let ranking = ParetoRanking::new(&points(&[&[0.3, 0.7]]));
    assert_eq!(ranking.crowding, vec![INF]);
    assert_eq!(ranking.score(0), 1.0);
}

#[test]
fn all_equal_points_are_one_front() {
    let p = points(&[&[0.2, 0.2], &[0.2, 0.2], &[0.2, 0.2]]);
    assert_eq!(fronts(&p), vec![vec![0, 1, 2]]);
    // No objective has a range: nothing separates them, and no end is at infinity.
    assert_distances(&crowding(&p, &[0, 1, 2]), &[0.0, 0.0, 0.0]);
}

#[test]
fn a_chain_has_one_point_per_front() {
    let p = points(&[&[0.1, 0.1], &[0.3, 0.3], &[0.2, 0.2]]);
    assert_eq!(fronts(&p), vec![vec![1], vec![2], vec![0]]);
}

#[test]
fn crowding_of_evenly_spaced_points() {
    let p = points(&[&[0.0, 3.0], &[1.0, 2.0], &[2.0, 1.0], &[3.0, 0.0]]);
    // Along each objective the inner points' neighbours are 2 apart in a range of 3.
    assert_distances(
        &crowding(&p, &[0, 1, 2, 3]),
        &[INF, 4.0 / 3.0, 4.0 / 3.0, INF],
    );
}

#[test]
fn crowding_of_unevenly_spaced_points() {
    let p = points(&[&[0.0, 10.0], &[1.0, 9.0], &[4.0, 6.0], &[10.0, 0.0]]);
    // Point 1: (4 - 0) / 10 on f1 and (10 - 6) / 10 on f2; point 2: (10 - 1) / 10 and (9 - 0) / 10.
    assert_distances(&crowding(&p, &[0, 1, 2, 3]), &[INF, 0.8, 1.8, INF]);
    // A front given in another order keeps each point's distance.
    assert_distances(&crowding(&p, &[3, 2, 1, 0]), &[INF, 1.8, 0.8, INF]);
}

#[test]
fn one_or_two_points_are_all_boundary() {
    let p = points(&[&[0.5, 0.5], &[0.5, 0.5]]);
    assert_distances(&crowding(&p, &[0]), &[INF]);
    // Even duplicates: a front of two is its two ends.
    assert_distances(&crowding(&p, &[0, 1]), &[INF, INF]);
    assert!(crowding(&p, &[]).is_empty());
}

#[test]
fn of_duplicates_at_an_end_only_the_first_by_index_is_at_infinity() {
    let p = points(&[&[1.0, 0.0], &[1.0, 0.0], &[1.0, 0.0], &[0.0, 1.0]]);
    // f1 ascending: 3, 0, 1, 2 (ties by index): 3 and 2 are its ends, 0 gets (1 - 0) / 1,
    // 1 gets (1 - 1) / 1. f2 ascending: 0, 1, 2, 3: 0 and 3 are its ends, 1 gets 0.
    assert_distances(&crowding(&p, &[0, 1, 2, 3]), &[INF, 0.0, INF, INF]);
}

#[test]
fn interior_duplicates_share_the_gap() {
    let p = points(&[&[1.0, 0.0], &[0.5, 0.5], &[0.5, 0.5], &[0.0, 1.0]]);
    assert_distances(&crowding(&p, &[0, 1, 2, 3]), &[INF, 1.0, 1.0, INF]);
}

#[test]
fn an_objective_without_range_separates_nothing() {
    let p = points(&[&[0.0, 5.0], &[1.0, 5.0], &[2.0, 5.0]]);
    // f2 is constant: skipped (its ends are not at infinity); f1 gives the middle (2 - 0) / 2.
    assert_distances(&crowding(&p, &[0, 1, 2]), &[INF, 1.0, INF]);
}

#[test]
fn the_crowded_comparison_orders_by_front_then_distance_then_index() {
    let p = points(&[
        &[0.0, 10.0],
        &[1.0, 9.0],
        &[4.0, 6.0],
        &[10.0, 0.0],
        &[0.5, 0.5],
    ]);
    let ranking = ParetoRanking::new(&p);
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| ranking.order(a, b));
    // 0 and 3 at infinity (the lower index first), then 2 (1.8), 1 (0.8), then front 2.
    assert_eq!(order, vec![0, 3, 2, 1, 4]);
}

#[test]
fn a_higher_tier_ranks_first_even_when_dominated() {
    // 0 and 1 are in tier 1 though 2 and 3 dominate them; within tier 1, 0 dominates 1.
    let p = points(&[
        &[0.2, 0.2],
        &[0.1, 0.1],
        &[0.9, 0.3],
        &[0.3, 0.9],
        &[0.5, 0.5],
    ]);
    let ranking = ParetoRanking::tiered(&p, &[1, 1, 0, 0, 0]);
    assert_eq!(ranking.fronts, vec![vec![0], vec![1], vec![2, 3, 4]]);
    assert_eq!(ranking.rank, vec![0, 1, 2, 2, 2]);
    // Crowding is measured within tier 0's front alone: 4 sits between 2 and 3.
    assert_distances(&ranking.crowding[2..], &[INF, INF, 2.0]);
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| ranking.order(a, b));
    assert_eq!(order, vec![0, 1, 2, 3, 4]);
}

#[test]
fn one_tier_ranks_as_no_tiers() {
    let p = points(&[
        &[0.0, 10.0],
        &[1.0, 9.0],
        &[4.0, 6.0],
        &[10.0, 0.0],
        &[0.5, 0.5],
    ]);
    assert_eq!(ParetoRanking::tiered(&p, &[3; 5]), ParetoRanking::new(&p));
    // Tiers of different lengths: a missing tier counts as 0.
    assert_eq!(ParetoRanking::tiered(&p, &[]), ParetoRanking::new(&p));
}

proptest! {
    /// Every point is in exactly one front, no point is dominated by one of its own front or a
    /// later one, and every point after the first front is dominated by one of the front before.
    #[test]
    fn fronts_are_a_layered_partition(
        rows in proptest::collection::vec(proptest::collection::vec(0u8..4, 3), 0..40),
    ) {
        let p: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| r.iter().map(|&v| f64::from(v)).collect())
            .collect();
        let f = fronts(&p);
        let mut seen: Vec<usize> = f.iter().flatten().copied().collect();
        seen.sort_unstable();
        prop_assert_eq!(seen, (0..p.len()).collect::<Vec<_>>());
        for (k, front) in f.iter().enumerate() {
            prop_assert!(front.windows(2).all(|w| w[0] < w[1]));
            for &i in front {
                for later in &f[k..] {
                    prop_assert!(later.iter().all(|&j| !dominates(&p[j], &p[i])));
                }
                if k > 0 {
                    prop_assert!(f[k - 1].iter().any(|&j| dominates(&p[j], &p[i])));
                }
            }
            let d = crowding(&p, front);
            prop_assert!(d.iter().all(|x| !x.is_nan() && *x >= 0.0));
        }
    }
}
