//! Several studies side by side with the paper's numbers, in one figure: success rate, share of
//! minimal champions and generations to success, each with its interval.

use std::path::{Path, PathBuf};

use evolution::study::{paper, wilson_interval, Summary};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{FigureError, Result};
use crate::figure::{self, fail, Figure};

/// Pixels of the comparison figure.
const FIGURE_SIZE: (u32, u32) = (1500, 520);
/// Colour of the studies' marks, and of the paper's.
const STUDY_COLOUR: RGBColor = RGBColor(31, 119, 180);
const PAPER_COLOUR: RGBColor = RGBColor(214, 39, 40);

/// Draws the comparison of `studies` (name, summary) to `out/comparison.png` and `.svg`.
pub fn draw_comparison(
    studies: &[(String, Summary)],
    out: &Path,
) -> Result<Vec<PathBuf>, FigureError> {
    figure::save(&ComparisonFigure::of(studies), out, "comparison")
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
            "generations (dots: runs; median, 95% interval)",
            &self.generations,
            self.generation_limit * 1.05,
            false,
        )?;
        legend
            .draw(&Text::new(
                "blue: neatfield studies; red: the paper (100 runs; its generations: median only). Generations: a dot per run, the mark at the median, the bar its 95% interval",
                (20, 10),
                ("sans-serif", 18),
            ))
            .map_err(fail)?;
        Ok(())
    }
}
