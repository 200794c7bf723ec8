//! Pareto ranking of NSGA-II (Deb et al. 2002): fast non-dominated sorting and crowding
//! distance, every objective maximised. Ties are broken by index, so a ranking depends on the
//! objective vectors and their order alone.
//!
//! A missing objective (a shorter vector) or a NaN counts as the worst value, minus infinity,
//! so a broken evaluation never dominates anything.

use std::cmp::Ordering;

/// Fronts of at most this many points are all boundary: each point's distance is infinite.
const ALL_BOUNDARY: usize = 2;

/// Objective `m` of `point`, the worst value when it is missing or not a number.
fn value(point: &[f64], m: usize) -> f64 {
    match point.get(m) {
        Some(v) if !v.is_nan() => *v,
        _ => f64::NEG_INFINITY,
    }
}

/// How many objectives the points have: the longest vector's length.
fn objective_count(points: &[Vec<f64>]) -> usize {
    points.iter().map(Vec::len).max().unwrap_or(0)
}

/// Whether `a` dominates `b` over `objectives` objectives: at least as good on every one and
/// better on one.
fn dominates_over(a: &[f64], b: &[f64], objectives: usize) -> bool {
    let mut better = false;
    for m in 0..objectives {
        let (x, y) = (value(a, m), value(b, m));
        if x < y {
            return false;
        }
        better |= x > y;
    }
    better
}

/// Whether `a` dominates `b`: at least as good on every objective and better on one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    dominates_over(a, b, a.len().max(b.len()))
}

/// The non-dominated fronts of `points` (fast non-dominated sort): indices, the first front
/// (dominated by no point) first, each front in increasing index order. Every index is in
/// exactly one front.
pub fn fronts(points: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let objectives = objective_count(points);
    let n = points.len();
    // dominated[p]: the points p dominates; count[q]: how many points dominate q.
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for p in 0..n {
        for q in p + 1..n {
            if dominates_over(&points[p], &points[q], objectives) {
                dominated[p].push(q);
                count[q] += 1;
            } else if dominates_over(&points[q], &points[p], objectives) {
                dominated[q].push(p);
                count[p] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&p| count[p] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            for &q in &dominated[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// The crowding distance of each point of `front` (indices into `points`), in the order of
/// `front`: the sum over objectives of the gap between a point's two neighbours along that
/// objective, divided by the front's range on it. The two ends along an objective are at
/// infinity; an objective on which the front has no positive, finite range separates nothing
/// and is skipped; in a front of one or two points every point is at infinity. Equal values are
/// ordered by index, so of duplicates at an end only the first (lower index at the low end,
/// higher at the high end) is at infinity.
pub fn crowding(points: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    if front.len() <= ALL_BOUNDARY {
        return vec![f64::INFINITY; front.len()];
    }
    let objectives = front.iter().map(|&i| points[i].len()).max().unwrap_or(0);
    let mut distance = vec![0.0; front.len()];
    let mut order: Vec<usize> = (0..front.len()).collect();
    for m in 0..objectives {
        let v = |k: usize| value(&points[front[k]], m);
        order.sort_by(|&a, &b| v(a).total_cmp(&v(b)).then(front[a].cmp(&front[b])));
        let (low, high) = (order[0], order[order.len() - 1]);
        let range = v(high) - v(low);
        if !(range.is_finite() && range > 0.0) {
            continue;
        }
        distance[low] = f64::INFINITY;
        distance[high] = f64::INFINITY;
        for w in order.windows(3) {
            let gap = (v(w[2]) - v(w[0])) / range;
            // Only finite gaps add: a point with a missing objective would give NaN.
            if gap.is_finite() {
                distance[w[1]] += gap;
            }
        }
    }
    distance
}

/// Every point's Pareto rank and crowding distance.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoRanking {
    /// The fronts, first first (see [`fronts`]).
    pub fronts: Vec<Vec<usize>>,
    /// Each point's front (0: the first, non-dominated front).
    pub rank: Vec<usize>,
    /// Each point's crowding distance within its front (see [`crowding`]).
    pub crowding: Vec<f64>,
}

impl ParetoRanking {
    /// The ranking of `points`.
    pub fn new(points: &[Vec<f64>]) -> ParetoRanking {
        ParetoRanking::tiered(points, &vec![0; points.len()])
    }

    /// The ranking of `points` in tiers: the fronts of the highest tier first, then those of
    /// the next, and so on; points of different tiers are never compared, and crowding is
    /// measured within a front as in [`ParetoRanking::new`]. A missing tier counts as 0.
    pub fn tiered(points: &[Vec<f64>], tiers: &[u32]) -> ParetoRanking {
        let tier = |i: usize| tiers.get(i).copied().unwrap_or(0);
        let mut levels: Vec<u32> = (0..points.len()).map(tier).collect();
        levels.sort_unstable_by(|a, b| b.cmp(a));
        levels.dedup();
        let mut all_fronts = Vec::new();
        let mut rank = vec![0; points.len()];
        let mut distance = vec![0.0; points.len()];
        for level in levels {
            let members: Vec<usize> = (0..points.len()).filter(|&i| tier(i) == level).collect();
            let subset: Vec<Vec<f64>> = members.iter().map(|&i| points[i].clone()).collect();
            for front in fronts(&subset) {
                let crowd = crowding(&subset, &front);
                let front: Vec<usize> = front.iter().map(|&k| members[k]).collect();
                for (&i, d) in front.iter().zip(crowd) {
                    rank[i] = all_fronts.len();
                    distance[i] = d;
                }
                all_fronts.push(front);
            }
        }
        ParetoRanking {
            fronts: all_fronts,
            rank,
            crowding: distance,
        }
    }

    /// NSGA-II's crowded comparison: `a` before `b` when it is on an earlier front, or on the
    /// same front and less crowded; then the lower index.
    pub fn order(&self, a: usize, b: usize) -> Ordering {
        self.rank[a]
            .cmp(&self.rank[b])
            .then(self.crowding[b].total_cmp(&self.crowding[a]))
            .then(a.cmp(&b))
    }

    /// A score in (0, 1] that falls linearly with the front: 1 on the first front,
    /// 1 / fronts on the last.
    pub fn score(&self, i: usize) -> f64 {
        let fronts = self.fronts.len().max(1);
        (fronts - self.rank[i].min(fronts - 1)) as f64 / fronts as f64
    }

    /// Whether point `i` is on the first front.
    pub fn first_front(&self, i: usize) -> bool {
        self.rank[i] == 0
    }
}
