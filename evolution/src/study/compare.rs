//! Several studies side by side with the paper's numbers, and the tests of whether each differs
//! from the first study and from the paper.

use serde::{Deserialize, Serialize};

use super::hypothesis::{
    fisher_exact, mann_whitney_u, mean_interval, median_interval, p_value, wilson_interval,
    Interval, TestResult,
};
use super::paper;
use super::statistics::{median, Spearman, Stats};
use super::summary::{Count, Summary, TopologyCount};

/// One study's row of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    /// The study's name (its folder's).
    pub name: String,
    /// Finished runs.
    pub finished: usize,
    /// Successful runs of the finished ones.
    pub successes: Count,
    /// Wilson's 95% interval of the success rate.
    pub success_interval: Option<Interval>,
    /// Generations of the successful runs.
    pub generations: Option<Stats>,
    /// 95% t interval of their mean.
    pub generations_mean_interval: Option<Interval>,
    /// Distribution-free 95% interval of their median.
    pub generations_median_interval: Option<Interval>,
    /// Hidden fields of the successful champions.
    pub hidden_fields: Option<Stats>,
    /// Enabled couplings of the successful champions.
    pub enabled_couplings: Option<Stats>,
    /// Successful champions with the minimal architecture.
    pub minimal: Count,
    /// Wilson's 95% interval of the minimal share.
    pub minimal_interval: Option<Interval>,
    /// Successful champions below the minimal architecture (no hidden field, or under 5 couplings).
    pub below_minimal: Count,
    /// Topologies of the successful champions, most frequent first.
    pub topologies: Vec<TopologyCount>,
    /// Spearman r_s between topology size and generations.
    pub spearman: Option<Spearman>,
    /// Median first speciation over the successful runs that split (and how many never did).
    pub first_speciation_median: Option<f64>,
    /// Successful runs that never split into species.
    pub never_speciated: usize,
    /// Median share of the winning species at the end.
    pub winning_share_median: Option<f64>,
    /// Runs not finished yet.
    pub unfinished: usize,
}

impl StudyRow {
    /// The row of the study `name` summarised by `summary`.
    pub fn of(name: &str, summary: &Summary) -> StudyRow {
        let generations: Vec<f64> = summary
            .successful_runs
            .iter()
            .map(|r| r.generations as f64)
            .collect();
        let firsts: Vec<f64> = summary
            .successful_runs
            .iter()
            .filter_map(|r| r.first_speciation.map(|g| g as f64))
            .collect();
        let s = summary.successes.ours;
        let m = summary.minimal_architecture.ours;
        StudyRow {
            name: name.to_string(),
            finished: summary.finished,
            successes: s,
            success_interval: wilson_interval(s.count, s.of),
            generations: summary.generations_to_success.ours.clone(),
            generations_mean_interval: mean_interval(&generations),
            generations_median_interval: median_interval(&generations),
            hidden_fields: summary.hidden_fields.ours.clone(),
            enabled_couplings: summary.enabled_couplings.ours.clone(),
            minimal: m,
            minimal_interval: wilson_interval(m.count, m.of),
            below_minimal: summary.below_minimal.ours,
            topologies: summary.topology_frequencies.clone(),
            spearman: summary.spearman.ours.clone(),
            first_speciation_median: median(&firsts),
            never_speciated: summary.successful_runs.len() - firsts.len(),
            winning_share_median: summary
                .winning_species_share
                .ours
                .as_ref()
                .map(|s| s.median),
            unfinished: summary.unfinished_runs.len(),
        }
    }
}

/// Whether one study differs from another (or from the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairTests {
    /// The study tested.
    pub study: String,
    /// What it is tested against: another study's name, or "paper".
    pub against: String,
    /// Fisher's exact test on the success rates.
    pub success: Option<TestResult>,
    /// Fisher's exact test on the shares of minimal champions among the successful.
    pub minimal: Option<TestResult>,
    /// Fisher's exact test on the shares of champions below the minimal architecture.
    pub below_minimal: Option<TestResult>,
    /// Mann-Whitney U on the generations of the successful runs (none against the paper, which
    /// gives no per-run figures).
    pub generations: Option<TestResult>,
}

/// Everything `experiment --compare` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The studies, in the order given.
    pub studies: Vec<StudyRow>,
    /// Each study against the paper, then each later study against the first.
    pub tests: Vec<PairTests>,
}

impl Comparison {
    /// The comparison of the named studies.
    pub fn of(studies: &[(String, Summary)]) -> Comparison {
        let rows: Vec<StudyRow> = studies.iter().map(|(n, s)| StudyRow::of(n, s)).collect();
        let mut tests = Vec::new();
        for row in &rows {
            tests.push(PairTests {
                study: row.name.clone(),
                against: "paper".to_string(),
                success: fisher_exact(
                    row.successes.count,
                    row.successes.of,
                    paper::SUCCESSES,
                    paper::RUNS,
                ),
                minimal: fisher_exact(
                    row.minimal.count,
                    row.minimal.of,
                    paper::MINIMAL,
                    paper::SUCCESSES,
                ),
                below_minimal: fisher_exact(
                    row.below_minimal.count,
                    row.below_minimal.of,
                    paper::BELOW_MINIMAL,
                    paper::SUCCESSES,
                ),
                generations: None,
            });
        }
        if let Some((first_name, first)) = studies.first() {
            let gens = |s: &Summary| -> Vec<f64> {
                s.successful_runs
                    .iter()
                    .map(|r| r.generations as f64)
                    .collect()
            };
            let (a_rows, a_gens) = (&rows[0], gens(first));
            for ((name, summary), row) in studies.iter().zip(&rows).skip(1) {
                tests.push(PairTests {
                    study: name.clone(),
                    against: first_name.clone(),
                    success: fisher_exact(
                        row.successes.count,
                        row.successes.of,
                        a_rows.successes.count,
                        a_rows.successes.of,
                    ),
                    minimal: fisher_exact(
                        row.minimal.count,
                        row.minimal.of,
                        a_rows.minimal.count,
                        a_rows.minimal.of,
                    ),
                    below_minimal: fisher_exact(
                        row.below_minimal.count,
                        row.below_minimal.of,
                        a_rows.below_minimal.count,
                        a_rows.below_minimal.of,
                    ),
                    generations: mann_whitney_u(&gens(summary), &a_gens),
                });
            }
        }
        Comparison {
            studies: rows,
            tests,
        }
    }

    /// The comparison as Markdown: one table of the studies beside the paper, the topology
    /// table, and the tests.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from("# Studies compared\n\n");
        out.push_str(
            "Made by `neatfield experiment --compare`. Intervals are 95%: Wilson's for rates, \
             Student's t for means, order statistics for medians. Tests are two-sided: Fisher's \
             exact test on rates, Mann-Whitney U on generations.\n\n",
        );
        let mut header = String::from("| |");
        let mut rule = String::from("| --- |");
        for row in &self.studies {
            header.push_str(&format!(" {} |", row.name));
            rule.push_str(" --- |");
        }
        header.push_str(" paper (100 runs) |\n");
        rule.push_str(" --- |\n");
        out.push_str(&header);
        out.push_str(&rule);
        let line = |label: &str, cells: Vec<String>, paper: &str| {
            format!("| {label} | {} | {paper} |\n", cells.join(" | "))
        };
        let rows = &self.studies;
        let cells = |f: &dyn Fn(&StudyRow) -> String| rows.iter().map(f).collect::<Vec<_>>();
        out.push_str(&line(
            "finished runs",
            cells(&|r| {
                if r.unfinished > 0 {
                    format!("{} ({} unfinished)", r.finished, r.unfinished)
                } else {
                    r.finished.to_string()
                }
            }),
            &paper::RUNS.to_string(),
        ));
        out.push_str(&line(
            "success rate [95% interval]",
            cells(&|r| rate(r.successes, r.success_interval)),
            &rate(
                Count {
                    count: paper::SUCCESSES,
                    of: paper::RUNS,
                },
                wilson_interval(paper::SUCCESSES, paper::RUNS),
            ),
        ));
        let pg = paper::generations();
        out.push_str(&line(
            "generations to success: mean [95%]",
            cells(&|r| match (&r.generations, r.generations_mean_interval) {
                (Some(g), Some(i)) => format!("{:.1} [{:.1}, {:.1}]", g.mean, i.low, i.high),
                (Some(g), None) => format!("{:.1}", g.mean),
                _ => "-".to_string(),
            }),
            &format!("{:.2}", pg.mean),
        ));
        out.push_str(&line(
            "generations to success: median [95%]",
            cells(&|r| match (&r.generations, r.generations_median_interval) {
                (Some(g), Some(i)) => format!("{} [{}, {}]", g.median, i.low, i.high),
                (Some(g), None) => format!("{}", g.median),
                _ => "-".to_string(),
            }),
            &format!("{}", pg.median),
        ));
        let stats = |s: &Option<Stats>| {
            s.as_ref().map_or("-".to_string(), |s| {
                format!("{:.2} / {} ({} to {})", s.mean, s.median, s.min, s.max)
            })
        };
        let ph = paper::hidden_fields();
        let pc = paper::enabled_couplings();
        out.push_str(&line(
            "hidden fields: mean / median (range)",
            cells(&|r| stats(&r.hidden_fields)),
            &format!("{} / {} ({} to {})", ph.mean, ph.median, ph.min, ph.max),
        ));
        out.push_str(&line(
            "enabled couplings: mean / median (range)",
            cells(&|r| stats(&r.enabled_couplings)),
            &format!("{} / {} ({} to {})", pc.mean, pc.median, pc.min, pc.max),
        ));
        out.push_str(&line(
            "minimal architecture (1 hidden, 5 couplings) [95%]",
            cells(&|r| rate(r.minimal, r.minimal_interval)),
            &rate(
                Count {
                    count: paper::MINIMAL,
                    of: paper::SUCCESSES,
                },
                wilson_interval(paper::MINIMAL, paper::SUCCESSES),
            ),
        ));
        out.push_str(&line(
            "below the minimal architecture",
            cells(&|r| format!("{} of {}", r.below_minimal.count, r.below_minimal.of)),
            &format!("{} of {}", paper::BELOW_MINIMAL, paper::SUCCESSES),
        ));
        out.push_str(&line(
            "most frequent topology (hidden, couplings: runs)",
            cells(&|r| {
                r.topologies.first().map_or("-".to_string(), |t| {
                    format!("{}, {}: {}", t.hidden_fields, t.enabled_couplings, t.runs)
                })
            }),
            &format!("1, 5: {}", paper::MINIMAL),
        ));
        out.push_str(&line(
            "Spearman r_s, size vs generations (p)",
            cells(&|r| {
                r.spearman.as_ref().map_or("-".to_string(), |s| {
                    format!("{:.2} (p {})", s.r, p_value(s.p))
                })
            }),
            &format!("{}", paper::SPEARMAN_R),
        ));
        out.push_str(&line(
            "first speciation, median generation (never split)",
            cells(&|r| {
                let m = r
                    .first_speciation_median
                    .map_or("-".to_string(), |m| format!("{m}"));
                format!("{m} ({})", r.never_speciated)
            }),
            &format!("{} (one traced run)", paper::FIRST_SPECIATION),
        ));
        out.push_str(&line(
            "winning species' share at the end, median",
            cells(&|r| {
                r.winning_share_median
                    .map_or("-".to_string(), |s| format!("{:.1}%", 100.0 * s))
            }),
            &format!(
                "{:.1}% (one traced run)",
                100.0 * paper::WINNING_SPECIES_SIZE as f64 / paper::POPULATION as f64
            ),
        ));
        out.push_str("\n## Topologies of the successful champions\n\n");
        out.push_str("| study | hidden, couplings: runs |\n| --- | --- |\n");
        for r in rows {
            let list: Vec<String> = r
                .topologies
                .iter()
                .map(|t| format!("({}, {}): {}", t.hidden_fields, t.enabled_couplings, t.runs))
                .collect();
            out.push_str(&format!("| {} | {} |\n", r.name, list.join("; ")));
        }
        out.push_str("\n## Do they differ?\n\n");
        out.push_str(
            "| study | against | success rate (Fisher p) | minimal share (Fisher p) | below-minimal share (Fisher p) | generations (Mann-Whitney U, p) |\n| --- | --- | --- | --- | --- | --- |\n",
        );
        let p = |t: &Option<TestResult>| t.map_or("-".to_string(), |t| p_value(t.p));
        for t in &self.tests {
            let g = t.generations.map_or("-".to_string(), |g| {
                format!("U {} (p {})", g.statistic, p_value(g.p))
            });
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {g} |\n",
                t.study,
                t.against,
                p(&t.success),
                p(&t.minimal),
                p(&t.below_minimal)
            ));
        }
        out
    }
}

fn rate(c: Count, interval: Option<Interval>) -> String {
    if c.of == 0 {
        return "-".to_string();
    }
    let pct = 100.0 * c.count as f64 / c.of as f64;
    match interval {
        Some(i) => format!(
            "{} of {} ({pct:.1}%) [{:.1}, {:.1}]",
            c.count,
            c.of,
            100.0 * i.low,
            100.0 * i.high
        ),
        None => format!("{} of {} ({pct:.1}%)", c.count, c.of),
    }
}
