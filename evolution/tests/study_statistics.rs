//! The tests and intervals of `experiment --compare` against textbook examples and values
//! computed by hand (the SciPy 1.16 figures quoted beside them agree to the digits asserted).

use evolution::study::{
    fisher_exact, mann_whitney_u, mean_interval, median_interval, normal_upper_tail,
    wilson_interval, Comparison, Summary,
};
use serde_json::json;

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}

#[test]
fn fisher_exact_matches_the_tea_tasting_lady_and_hand_sums() {
    // Fisher's own example: 3 of 4 cups right each way; two-sided p = 34/70.
    let t = fisher_exact(3, 4, 1, 4).unwrap();
    assert!(close(t.p, 34.0 / 70.0, 1e-12), "{t:?}");
    assert!(close(t.statistic, 9.0, 1e-12));
    // 1 of 29 minimal champions against the paper's 15 of 97 (SciPy: p = 0.11602402975).
    let t = fisher_exact(1, 29, 15, 97).unwrap();
    assert!(close(t.p, 0.116_024_029_75, 1e-9), "{t:?}");
    // 29 of 30 successes against 97 of 100: no evidence of a difference (p = 1).
    assert!(close(fisher_exact(29, 30, 97, 100).unwrap().p, 1.0, 1e-12));
    // By hand: 0 of 3 against 3 of 3; only the two extreme tables, each 1/20.
    assert!(close(fisher_exact(0, 3, 3, 3).unwrap().p, 0.1, 1e-12));
    assert!(fisher_exact(4, 3, 0, 1).is_none());
}

#[test]
fn mann_whitney_exact_and_normal_cases() {
    // Complete separation of 3 and 3: U = 0, two-sided exact p = 2/20.
    let t = mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]).unwrap();
    assert_eq!(t.statistic, 0.0);
    assert!(close(t.p, 0.1, 1e-12), "{t:?}");
    // 4 against 5 without ties, exact (SciPy: U 15, p = 0.2857142857).
    let t = mann_whitney_u(&[3.0, 5.0, 8.0, 9.0], &[1.0, 2.0, 4.0, 6.0, 7.0]).unwrap();
    assert_eq!(t.statistic, 15.0);
    assert!(close(t.p, 2.0 / 7.0, 1e-12), "{t:?}");
    // With ties: the normal approximation with tie and continuity corrections
    // (SciPy: U 45.5, p = 0.38560142722).
    let x = [31.0, 47.0, 12.0, 60.0, 88.0, 47.0, 20.0, 33.0];
    let y = [18.0, 22.0, 25.0, 25.0, 40.0, 51.0, 90.0, 12.0, 14.0];
    let t = mann_whitney_u(&x, &y).unwrap();
    assert_eq!(t.statistic, 45.5);
    assert!(close(t.p, 0.385_601_427_22, 1e-6), "{t:?}");
    assert!(mann_whitney_u(&[], &y).is_none());
}

#[test]
fn normal_tail_and_intervals() {
    assert!(close(normal_upper_tail(0.0), 0.5, 1e-7));
    assert!(close(normal_upper_tail(1.959_964), 0.025, 1e-7));
    // Wilson's interval of 29 of 30 (SciPy: 0.83329609, 0.99409141) and of 15 of 97.
    let w = wilson_interval(29, 30).unwrap();
    assert!(
        close(w.low, 0.833_296_09, 1e-7) && close(w.high, 0.994_091_41, 1e-7),
        "{w:?}"
    );
    let w = wilson_interval(15, 97).unwrap();
    assert!(
        close(w.low, 0.096_011_22, 1e-7) && close(w.high, 0.239_579_51, 1e-7),
        "{w:?}"
    );
    assert_eq!(wilson_interval(0, 10).unwrap().low, 0.0);
    assert!(wilson_interval(1, 0).is_none());
    // The t interval of a mean: t(0.975, 7) = 2.3646243.
    let x = [31.0, 47.0, 12.0, 60.0, 88.0, 47.0, 20.0, 33.0];
    let m = mean_interval(&x).unwrap();
    assert!(
        close(m.low, 22.077_553, 1e-4) && close(m.high, 62.422_447, 1e-4),
        "{m:?}"
    );
    // Ten values: the median's 95% interval is x(2) to x(9), coverage 1 - 22/1024.
    let ten: Vec<f64> = (1..=10).map(f64::from).collect();
    let i = median_interval(&ten).unwrap();
    assert_eq!((i.low, i.high), (2.0, 9.0));
    // Five values cannot reach 95% (the widest pair covers 1 - 2/32 = 93.75%).
    assert!(median_interval(&ten[..5]).is_none());
}

/// A study summary made by hand: `successes` of `of` runs succeeded, with these generations
/// and (hidden fields, couplings) per successful run.
fn summary(of: usize, runs: &[(usize, usize, usize)]) -> Summary {
    let successful: Vec<_> = runs
        .iter()
        .enumerate()
        .map(|(i, &(generations, hidden, couplings))| {
            json!({"run": format!("run-{i:03}"), "seed": i + 1, "generations": generations,
                   "hidden_fields": hidden, "enabled_couplings": couplings,
                   "size": 4 + hidden + couplings, "first_speciation": null,
                   "winning_species_size": 1000, "population": 1000})
        })
        .collect();
    let minimal = runs.iter().filter(|r| r.1 == 1 && r.2 == 5).count();
    let stats = json!({"n": 1, "mean": 1.0, "median": 1.0, "std": null, "min": 1.0, "max": 1.0});
    let generations: Vec<f64> = runs.iter().map(|r| r.0 as f64).collect();
    let g = evolution::study::Stats::of(&generations);
    serde_json::from_value(json!({
        "runs": {"ours": of, "paper": 100}, "finished": of, "threshold": 0.9,
        "successes": {"ours": {"count": runs.len(), "of": of}, "paper": {"count": 97, "of": 100}},
        "generations_to_success": {"ours": g, "paper": stats},
        "hidden_fields": {"ours": null, "paper": stats},
        "enabled_couplings": {"ours": null, "paper": stats},
        "minimal_architecture": {"ours": {"count": minimal, "of": runs.len()}, "paper": {"count": 15, "of": 97}},
        "below_minimal": {"ours": {"count": 0, "of": runs.len()}, "paper": {"count": 0, "of": 97}},
        "most_frequent_topology": {"ours": null, "paper": {"hidden_fields": 1, "enabled_couplings": 5, "runs": 15}},
        "topology_frequencies": [],
        "spearman": {"ours": null, "paper": {"n": 97, "r": 0.73}},
        "first_speciation": {"ours": null, "paper": 9},
        "winning_species_share": {"ours": null, "paper": 0.829},
        "successful_runs": successful,
        "failed_runs": {"ours": [], "paper": "3 runs"},
        "unfinished_runs": []
    }))
    .unwrap()
}

#[test]
fn a_comparison_of_hand_made_studies_gives_the_hand_computed_tests() {
    // A: 3 of 3 succeed in 1, 2, 3 generations, none minimal; B: 3 of 4 in 4, 5, 6, all minimal.
    let a = summary(3, &[(1, 2, 8), (2, 2, 8), (3, 1, 7)]);
    let b = summary(4, &[(4, 1, 5), (5, 1, 5), (6, 1, 5)]);
    let c = Comparison::of(&[("a".to_string(), a), ("b".to_string(), b)]);
    assert_eq!(c.studies.len(), 2);
    // Each study against the paper, then b against a.
    assert_eq!(c.tests.len(), 3);
    let ba = &c.tests[2];
    assert_eq!((ba.study.as_str(), ba.against.as_str()), ("b", "a"));
    // Success 3 of 4 against 3 of 3: the observed table is the least likely, p = 1.
    assert!(close(ba.success.unwrap().p, 1.0, 1e-12));
    // Minimal 3 of 3 against 0 of 3: p = 0.1, as by hand above.
    assert!(close(ba.minimal.unwrap().p, 0.1, 1e-12));
    // Generations 4, 5, 6 against 1, 2, 3: U = 9 (every pair), exact p = 0.1.
    let g = ba.generations.unwrap();
    assert_eq!(g.statistic, 9.0);
    assert!(close(g.p, 0.1, 1e-12));
    // Against the paper: no per-run generations, so no Mann-Whitney test.
    assert!(c.tests[0].generations.is_none());
    let md = c.to_markdown();
    assert!(
        md.contains("| b | a | 1.000 | 0.100 | 1.000 | U 9 (p 0.100) |"),
        "{md}"
    );
    assert!(md.contains("3 of 4 (75.0%)"), "{md}");
}
