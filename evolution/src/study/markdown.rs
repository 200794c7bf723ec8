//! summary.md: the summary as tables, each figure beside the paper's.

use std::fmt::Write;

use super::hypothesis::p_value;
use super::statistics::Stats;
use super::summary::{Count, Summary};

fn number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

fn optional(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), number)
}

fn count(c: &Count) -> String {
    if c.of == 0 {
        return format!("{} of 0", c.count);
    }
    format!(
        "{} of {} ({:.1}%)",
        c.count,
        c.of,
        100.0 * c.count as f64 / c.of as f64
    )
}

/// Rows mean, median, std, min, max of one quantity.
fn stats_rows(out: &mut String, what: &str, ours: &Option<Stats>, paper: &Stats) {
    type Figure = fn(&Stats) -> Option<f64>;
    let rows: [(&str, Figure); 5] = [
        ("mean", |s| Some(s.mean)),
        ("median", |s| Some(s.median)),
        ("std", |s| s.std),
        ("min", |s| Some(s.min)),
        ("max", |s| Some(s.max)),
    ];
    for (name, get) in rows {
        let _ = writeln!(
            out,
            "| {what}: {name} | {} | {} |",
            optional(ours.as_ref().and_then(get)),
            optional(get(paper))
        );
    }
}

impl Summary {
    /// The summary as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        let t = self.threshold;
        let _ = writeln!(out, "# Experiment summary\n");
        let _ = writeln!(
            out,
            "{} run folders, {} finished. Paper: the authors' 100 runs of the published configuration.\n",
            self.runs.ours, self.finished
        );
        out.push_str("| figure | ours | paper |\n| --- | --- | --- |\n");
        let _ = writeln!(out, "| runs | {} | {} |", self.runs.ours, self.runs.paper);
        let _ = writeln!(
            out,
            "| successes (every objective >= {t:.2}) | {} | {} |",
            count(&self.successes.ours),
            count(&self.successes.paper)
        );
        let g = &self.generations_to_success;
        stats_rows(&mut out, "generations to success", &g.ours, &g.paper);
        let h = &self.hidden_fields;
        stats_rows(&mut out, "hidden fields", &h.ours, &h.paper);
        let c = &self.enabled_couplings;
        stats_rows(&mut out, "enabled couplings", &c.ours, &c.paper);
        let _ = writeln!(
            out,
            "| minimal architecture (1 hidden, 5 couplings) | {} | {} |",
            count(&self.minimal_architecture.ours),
            count(&self.minimal_architecture.paper)
        );
        let _ = writeln!(
            out,
            "| below the minimal architecture | {} | {} |",
            count(&self.below_minimal.ours),
            count(&self.below_minimal.paper)
        );
        let topology = |t: &super::summary::TopologyCount| {
            format!(
                "{} hidden, {} couplings ({} runs)",
                t.hidden_fields, t.enabled_couplings, t.runs
            )
        };
        let _ = writeln!(
            out,
            "| most frequent topology | {} | {} |",
            self.most_frequent_topology
                .ours
                .as_ref()
                .map_or_else(|| "-".to_string(), topology),
            topology(&self.most_frequent_topology.paper)
        );
        let s = &self.spearman;
        let _ = writeln!(
            out,
            "| Spearman r_s, topology size vs generations | {} | {:.2} (n = {}) |",
            s.ours.as_ref().map_or_else(
                || "-".to_string(),
                |s| format!("{:.2} (p {}, n = {})", s.r, p_value(s.p), s.n)
            ),
            s.paper.r,
            s.paper.n
        );
        let f = &self.first_speciation;
        let _ = writeln!(
            out,
            "| first speciation (generation): median | {} | {} (traced run) |",
            optional(f.ours.as_ref().map(|s| s.median)),
            f.paper
        );
        let w = &self.winning_species_share;
        let _ = writeln!(
            out,
            "| winning species' share of the population at the end: median | {} | {:.3} (traced run) |",
            w.ours.as_ref().map_or_else(|| "-".to_string(), |s| format!("{:.3}", s.median)),
            w.paper
        );
        let _ = writeln!(
            out,
            "| failed runs | {} | {} |",
            self.failed_runs.ours.len(),
            self.failed_runs.paper
        );
        out.push_str("\n## Topologies of the successful champions\n\n");
        out.push_str("| hidden fields | enabled couplings | runs |\n| --- | --- | --- |\n");
        for t in &self.topology_frequencies {
            let _ = writeln!(
                out,
                "| {} | {} | {} |",
                t.hidden_fields, t.enabled_couplings, t.runs
            );
        }
        out.push_str("\n## Successful runs\n\n");
        out.push_str("| run | seed | generations | hidden fields | enabled couplings | size | first speciation | winning species |\n");
        out.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
        for r in &self.successful_runs {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                r.run,
                r.seed,
                r.generations,
                r.hidden_fields,
                r.enabled_couplings,
                r.size,
                r.first_speciation
                    .map_or_else(|| "-".to_string(), |g| g.to_string()),
                r.winning_species_size
                    .map_or_else(|| "-".to_string(), |s| format!("{s} of {}", r.population)),
            );
        }
        out.push_str("\n## Failed runs\n\n");
        let _ = writeln!(out, "Paper: {}.\n", self.failed_runs.paper);
        let _ = writeln!(
            out,
            "| run | seed | generations | hidden fields | enabled couplings | below {t:.2} |\n| --- | --- | --- | --- | --- | --- |"
        );
        for r in &self.failed_runs.ours {
            let below: Vec<String> = r
                .below_threshold
                .iter()
                .map(|s| format!("{} {:.3}", s.objective, s.score))
                .collect();
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                r.run,
                r.seed,
                r.generations,
                r.hidden_fields,
                r.enabled_couplings,
                below.join(", ")
            );
        }
        if !self.unfinished_runs.is_empty() {
            let _ = writeln!(
                out,
                "\n## Unfinished runs\n\n{}",
                self.unfinished_runs.join(", ")
            );
        }
        out
    }
}
