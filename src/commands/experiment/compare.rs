//! `neatfield experiment --compare DIR DIR ...`: several studies side by side with the paper's
//! numbers, as comparison.md, comparison.json and one figure.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use evolution::study::{
    load_experiment, paper, run_dirs, wilson_interval, Comparison, Summary, SUMMARY_JSON,
};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::super::plot::figure::{self, fail, Figure};
use super::setup::write;

/// The comparison's files inside the output folder.
pub const COMPARISON_MD: &str = "comparison.md";
/// The comparison as JSON.
pub const COMPARISON_JSON: &str = "comparison.json";

/// Pixels of the comparison figure.
const FIGURE_SIZE: (u32, u32) = (1500, 520);
/// Colour of the studies' marks, and of the paper's.
const STUDY_COLOUR: RGBColor = RGBColor(31, 119, 180);
const PAPER_COLOUR: RGBColor = RGBColor(214, 39, 40);

/// The summary of one study folder: from its run folders, or from its summary.json when the run
/// folders are not kept (a study summarised elsewhere).
fn study_summary(dir: &Path) -> Result<Summary> {
    let has_runs = dir.is_dir() && !run_dirs(dir)?.is_empty();
    if has_runs {
        let runs =
            load_experiment(dir).with_context(|| format!("cannot read {}", dir.display()))?;
        return Ok(Summary::of(&runs));
    }
    let file = dir.join(SUMMARY_JSON);
    if !file.is_file() {
        bail!(
            "{} is not a study: it holds neither run folders nor a {SUMMARY_JSON}",
            dir.display()
        );
    }
    let text = std::fs::read_to_string(&file)
        .with_context(|| format!("cannot read {}", file.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("{} is not a study summary", file.display()))
}

/// A study's name: its folder's last component.
fn study_name(dir: &Path) -> String {
    dir.file_name().map_or_else(
        || dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Compares the studies in `dirs` and writes the comparison into `out`; prints the table.
pub fn compare(dirs: &[PathBuf], out: &Path) -> Result<()> {
    if dirs.len() < 2 {
        bail!("--compare needs at least two study folders");
    }
    let mut studies = Vec::new();
    for dir in dirs {
        let name = study_name(dir);
        if studies.iter().any(|(n, _)| *n == name) {
            bail!("two studies are named {name}: give folders with different names");
        }
        studies.push((name, study_summary(dir)?));
    }
    let comparison = Comparison::of(&studies);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let markdown = comparison.to_markdown();
    write(&out.join(COMPARISON_MD), &markdown)?;
    let json = serde_json::to_string_pretty(&comparison).context("cannot write the comparison")?;
    write(&out.join(COMPARISON_JSON), &format!("{json}\n"))?;
    let figure = ComparisonFigure::of(&studies);
    let files = figure::save(&figure, out, "comparison")?;
    print!("{markdown}");
    println!(
        "\ncomparison: {}, {}; figures: {}",
        out.join(COMPARISON_MD).display(),
        out.join(COMPARISON_JSON).display(),
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

/// One row of a panel: a study (or the paper), an estimate and its interval.
struct Row {
    label: String,
    value: f64,
    low: f64,
    high: f64,
    paper: bool,
    /// Per-run values drawn as dots (generations).
    dots: Vec<f64>,
}

/// Three panels, a row per study and one for the paper: success rate, share of minimal
/// champions, generations to success.
struct ComparisonFigure {
    success: Vec<Row>,
    minimal: Vec<Row>,
    generations: Vec<Row>,
    generation_limit: f64,
}

impl ComparisonFigure {
    fn of(studies: &[(String, Summary)]) -> Self {
        let rate_row = |label: &str, count: usize, of: usize, paper: bool| {
            let i = wilson_interval(count, of);
            Row {
                label: label.to_string(),
                value: if of == 0 {
                    0.0
                } else {
                    count as f64 / of as f64
                },
                low: i.map_or(0.0, |i| i.low),
                high: i.map_or(0.0, |i| i.high),
                paper,
                dots: Vec::new(),
            }
        };
        let mut success = Vec::new();
        let mut minimal = Vec::new();
        let mut generations = Vec::new();
        for (name, s) in studies {
            let (c, m) = (s.successes.ours, s.minimal_architecture.ours);
            success.push(rate_row(name, c.count, c.of, false));
            minimal.push(rate_row(name, m.count, m.of, false));
            let dots: Vec<f64> = s
                .successful_runs
                .iter()
                .map(|r| r.generations as f64)
                .collect();
            let median = s
                .generations_to_success
                .ours
                .as_ref()
                .map_or(0.0, |g| g.median);
            let interval = evolution::study::median_interval(&dots);
            generations.push(Row {
                label: name.clone(),
                value: median,
                low: interval.map_or(median, |i| i.low),
                high: interval.map_or(median, |i| i.high),
                paper: false,
                dots,
            });
        }
        success.push(rate_row("paper", paper::SUCCESSES, paper::RUNS, true));
        minimal.push(rate_row("paper", paper::MINIMAL, paper::SUCCESSES, true));
        let pg = paper::generations();
        generations.push(Row {
            label: "paper".to_string(),
            value: pg.median,
            low: pg.median,
            high: pg.median,
            paper: true,
            dots: Vec::new(),
        });
        let generation_limit = generations
            .iter()
            .flat_map(|r| r.dots.iter().copied())
            .fold(pg.max, f64::max);
        Self {
            success,
            minimal,
            generations,
            generation_limit,
        }
    }
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    rows: &[Row],
    x_max: f64,
    percent: bool,
) -> Result<()> {
    let n = rows.len();
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(190)
        .build_cartesian_2d(0.0..x_max, -0.5..(n as f64 - 0.5))
        .map_err(fail)?;
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .max_light_lines(1)
        .x_labels(6)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 15))
        .x_desc(x_label)
        .y_labels(n)
        .y_label_formatter(&|y: &f64| {
            let i = y.round();
            if (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
                labels[n - 1 - i as usize].clone()
            } else {
                String::new()
            }
        })
        .x_label_formatter(&|x: &f64| {
            if percent {
                format!("{:.0}%", 100.0 * x)
            } else {
                format!("{x:.0}")
            }
        })
        .draw()
        .map_err(fail)?;
    for (k, row) in rows.iter().enumerate() {
        let y = (n - 1 - k) as f64;
        let colour = if row.paper {
            PAPER_COLOUR
        } else {
            STUDY_COLOUR
        };
        chart
            .draw_series(row.dots.iter().enumerate().map(|(j, &x)| {
                // A small vertical spread keeps runs of equal generations apart.
                let jitter = ((j % 7) as f64 - 3.0) * 0.05;
                Circle::new((x, y + jitter), 3, colour.mix(0.35).filled())
            }))
            .map_err(fail)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(row.low, y), (row.high, y)],
                colour.stroke_width(3),
            )))
            .map_err(fail)?;
        chart
            .draw_series(std::iter::once(Circle::new(
                (row.value, y),
                6,
                colour.filled(),
            )))
            .map_err(fail)?;
    }
    Ok(())
}

impl Figure for ComparisonFigure {
    fn size(&self) -> (u32, u32) {
        FIGURE_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (top, legend) = area.split_vertically(FIGURE_SIZE.1 - 40);
        let panels = top.split_evenly((1, 3));
        panel(
            &panels[0],
            "Success rate",
            "runs that succeeded (95% Wilson interval)",
            &self.success,
            1.0,
            true,
        )?;
        panel(
            &panels[1],
            "Minimal champions (1 hidden, 5 couplings)",
            "share of the successful champions (95%)",
            &self.minimal,
            1.0,
            true,
        )?;
        panel(
            &panels[2],
            "Generations to success",
            "generations (dots: runs; mark: median, bar: its 95% interval)",
            &self.generations,
            self.generation_limit * 1.05,
            false,
        )?;
        legend
            .draw(&Text::new(
                "blue: neatfield studies; red: the paper (100 runs; its generations: median only)",
                (20, 10),
                ("sans-serif", 18),
            ))
            .map_err(fail)?;
        Ok(())
    }
}
