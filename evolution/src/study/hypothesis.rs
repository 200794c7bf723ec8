//! Tests of whether two studies differ, and the intervals of a comparison: Fisher's exact test on
//! two proportions, the Mann-Whitney U test on two samples, Wilson's interval of a proportion and
//! distribution-free intervals of a mean and a median.

use serde::{Deserialize, Serialize};

use super::beta::{ln_gamma, regularized_incomplete_beta, student_t_two_sided};
use super::statistics::{mean, ranks, std_dev};

/// Two-sided 95%: the normal quantile of 0.975.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Relative slack under which two table probabilities count as equal in Fisher's test (R's and
/// SciPy's choice), so a table as likely as the observed one is not lost to rounding.
const FISHER_RELATIVE_TOLERANCE: f64 = 1e-7;

/// Largest sample pair the Mann-Whitney test counts exactly (SciPy's rule: both below 8 and no
/// ties); larger samples use the normal approximation with tie and continuity corrections.
const MANN_WHITNEY_EXACT_BELOW: usize = 8;

/// An interval around an estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// A test's statistic and two-sided p-value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestResult {
    /// The statistic (Fisher: the odds ratio of the table; Mann-Whitney: U of the first sample).
    pub statistic: f64,
    /// Two-sided p-value.
    pub p: f64,
}

fn ln_choose(n: usize, k: usize) -> f64 {
    ln_gamma(n as f64 + 1.0) - ln_gamma(k as f64 + 1.0) - ln_gamma((n - k) as f64 + 1.0)
}

/// Fisher's exact test of `a` of `n` against `b` of `m` (the 2x2 table [[a, n-a], [b, m-b]]),
/// two-sided: the probability, under equal proportions and the table's margins, of every table
/// no more likely than the observed one. `None` when a count exceeds its total.
pub fn fisher_exact(a: usize, n: usize, b: usize, m: usize) -> Option<TestResult> {
    if a > n || b > m {
        return None;
    }
    let successes = a + b;
    let total = n + m;
    // P(first row holds x successes) under the hypergeometric law of the margins.
    let ln_p =
        |x: usize| ln_choose(n, x) + ln_choose(m, successes - x) - ln_choose(total, successes);
    let low = successes.saturating_sub(m);
    let high = successes.min(n);
    let observed = ln_p(a);
    let p: f64 = (low..=high)
        .map(ln_p)
        .filter(|&l| l <= observed + FISHER_RELATIVE_TOLERANCE.ln_1p())
        .map(f64::exp)
        .sum();
    let (c, d) = ((n - a) as f64, (m - b) as f64);
    let odds = (a as f64 * d) / (c * b as f64);
    Some(TestResult {
        statistic: if odds.is_nan() { 1.0 } else { odds },
        p: p.min(1.0),
    })
}

/// The number of ways `k` of `n1 + n2` ranks sum, as U counts: how many arrangements give each U
/// from 0 to n1 n2 (no ties).
fn mann_whitney_counts(n1: usize, n2: usize) -> Vec<f64> {
    // counts[i][j][u]: arrangements of i from the first and j from the second with statistic u;
    // built by whether the largest element comes from the first sample (adding j to U) or not.
    let max_u = n1 * n2;
    let mut table = vec![vec![vec![0.0_f64; max_u + 1]; n2 + 1]; n1 + 1];
    for i in 0..=n1 {
        for j in 0..=n2 {
            if i == 0 || j == 0 {
                table[i][j][0] = 1.0;
                continue;
            }
            for u in 0..=i * j {
                let from_first = if u >= j { table[i - 1][j][u - j] } else { 0.0 };
                let from_second = table[i][j - 1][u];
                table[i][j][u] = from_first + from_second;
            }
        }
    }
    std::mem::take(&mut table[n1][n2])
}

/// The Mann-Whitney U test of two samples, two-sided. U counts the pairs (x from `x`, y from
/// `y`) with x > y, ties a half. Exact for samples below 8 without ties, else the normal
/// approximation with the tie correction and a continuity correction of 0.5 (as SciPy).
/// `None` when a sample is empty.
pub fn mann_whitney_u(x: &[f64], y: &[f64]) -> Option<TestResult> {
    let (n1, n2) = (x.len(), y.len());
    if n1 == 0 || n2 == 0 {
        return None;
    }
    let all: Vec<f64> = x.iter().chain(y).copied().collect();
    let r = ranks(&all);
    let r1: f64 = r[..n1].iter().sum();
    let u1 = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let product = (n1 * n2) as f64;
    let mean_u = product / 2.0;
    // Tie groups: sizes of runs of equal values.
    let mut sorted = all.clone();
    sorted.sort_by(f64::total_cmp);
    let mut ties = Vec::new();
    let mut i = 0;
    while i < sorted.len() {
        let mut j = i + 1;
        while j < sorted.len() && sorted[j] == sorted[i] {
            j += 1;
        }
        ties.push(j - i);
        i = j;
    }
    let tied = ties.iter().any(|&t| t > 1);
    if n1 < MANN_WHITNEY_EXACT_BELOW && n2 < MANN_WHITNEY_EXACT_BELOW && !tied {
        let counts = mann_whitney_counts(n1, n2);
        let total: f64 = counts.iter().sum();
        // Two-sided: twice the smaller tail, at most 1.
        let u = u1.round() as usize;
        let lower: f64 = counts[..=u].iter().sum::<f64>() / total;
        let upper: f64 = counts[u..].iter().sum::<f64>() / total;
        return Some(TestResult {
            statistic: u1,
            p: (2.0 * lower.min(upper)).min(1.0),
        });
    }
    let n = (n1 + n2) as f64;
    let tie_term: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum::<f64>() / (n * (n - 1.0));
    let variance = product / 12.0 * ((n + 1.0) - tie_term);
    if variance <= 0.0 {
        return Some(TestResult {
            statistic: u1,
            p: 1.0,
        });
    }
    let z = ((u1 - mean_u).abs() - 0.5).max(0.0) / variance.sqrt();
    Some(TestResult {
        statistic: u1,
        p: (2.0 * normal_upper_tail(z)).min(1.0),
    })
}

/// P(Z > z) of the standard normal.
pub fn normal_upper_tail(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// The complementary error function (W. J. Cody's rational Chebyshev form as in Numerical
/// Recipes' erfcc, relative error below 1.2e-7 everywhere).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// Wilson's score interval (95%) of `count` successes of `of`: it stays inside [0, 1] and keeps
/// its coverage near 0 and 1, where a study of near-certain successes lives.
pub fn wilson_interval(count: usize, of: usize) -> Option<Interval> {
    if of == 0 || count > of {
        return None;
    }
    let n = of as f64;
    let p = count as f64 / n;
    let z2 = Z_95 * Z_95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z_95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(Interval {
        low: (centre - half).max(0.0),
        high: (centre + half).min(1.0),
    })
}

/// The two-sided 95% quantile of Student's t with `df` degrees of freedom, by bisection on its
/// tail probability.
pub fn student_t_quantile_95(df: f64) -> f64 {
    let (mut low, mut high) = (0.0_f64, 1e3_f64);
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if student_t_two_sided(mid, df) > 0.05 {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

/// The t interval (95%) of the mean of `values`; `None` below two values.
pub fn mean_interval(values: &[f64]) -> Option<Interval> {
    // std_dev is none below two values.
    let (m, s) = (mean(values)?, std_dev(values)?);
    let half = student_t_quantile_95(values.len() as f64 - 1.0) * s / (values.len() as f64).sqrt();
    Some(Interval {
        low: m - half,
        high: m + half,
    })
}

/// P(X <= k) for X binomial(n, 1/2).
fn binomial_half_cdf(k: usize, n: usize) -> f64 {
    if k >= n {
        return 1.0;
    }
    // P(X <= k) = I_{1/2}(n - k, k + 1).
    regularized_incomplete_beta((n - k) as f64, k as f64 + 1.0, 0.5)
}

/// The distribution-free interval (at least 95%) of the median of `values`: the order
/// statistics x(j) and x(n+1-j) with the largest j whose binomial coverage is still 95%.
/// `None` below six values, where no such pair reaches 95%.
pub fn median_interval(values: &[f64]) -> Option<Interval> {
    let n = values.len();
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    // Coverage of [x(j), x(n+1-j)] (1-based) is 1 - 2 P(X <= j - 1).
    let j = (1..=n / 2)
        .rev()
        .find(|&j| 1.0 - 2.0 * binomial_half_cdf(j - 1, n) >= 0.95)?;
    Some(Interval {
        low: sorted[j - 1],
        high: sorted[n - j],
    })
}

/// A p-value for a table: three decimals, and below 0.001 as such (not as a misleading 0.000).
pub(crate) fn p_value(p: f64) -> String {
    if p < 0.001 {
        "< 0.001".to_string()
    } else {
        format!("{p:.3}")
    }
}
