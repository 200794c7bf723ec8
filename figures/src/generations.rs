//! The distribution of generations to success over the runs of an experiment.

use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{
    self, draw_legend, fail, split_legend, Entry, Figure, Mark, Ticked, AXIS_NAME_PX, FONT, GRID,
    TICK_PX, TITLE_PX,
};

/// Size of the figure, px.
const SIZE: (u32, u32) = (800, 500);
/// Margin around the chart, px (wide enough for a tick label centred on the axis' end).
const MARGIN_PX: u32 = 16;
/// About this many bins over the generation limit (10 generations each for the paper's 200).
const BINS: usize = 20;
/// Most ticks on either axis.
const MOST_TICKS: usize = 12;
/// The bars.
const BAR: RGBColor = RGBColor(70, 110, 180);
/// Space between neighbouring bars, px.
const BAR_GAP_PX: u32 = 1;
/// The mean's line.
const MEAN: RGBColor = RGBColor(200, 40, 40);
/// The mean's line is wider, so that it still shows beneath a median at the same place, px.
const MEAN_WIDTH: u32 = 5;
/// The median's line, px.
const MEDIAN_WIDTH: u32 = 2;

/// Generations to success of the successful runs of an experiment.
pub struct GenerationsFigure {
    /// Caption.
    pub title: String,
    /// Generations each successful run took.
    pub generations: Vec<usize>,
    /// The largest generation limit of the runs.
    pub limit: usize,
    /// Runs in the experiment (successful or not).
    pub runs: usize,
}

impl Figure for GenerationsFigure {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let end = self
            .limit
            .max(self.generations.iter().copied().max().unwrap_or(1))
            .max(1);
        let width = end.div_ceil(BINS).max(1);
        let bins = end.div_ceil(width);
        let mut counts = vec![0usize; bins + 1];
        for &g in &self.generations {
            counts[(g / width).min(bins)] += 1;
        }
        let values: Vec<f64> = self.generations.iter().map(|&g| g as f64).collect();
        let marks = [
            ("mean", evolution::study::mean(&values), MEAN, MEAN_WIDTH),
            (
                "median",
                evolution::study::median(&values),
                BLACK,
                MEDIAN_WIDTH,
            ),
        ];
        let mut entries: Vec<Entry> = vec![(
            Mark::Swatch(BAR),
            format!(
                "successful runs per bin of {width} generation{}",
                plural(width)
            ),
        )];
        for (name, value, colour, stroke) in marks {
            if let Some(v) = value {
                entries.push((Mark::Line(colour, stroke), format!("{name} {v:.1}")));
            }
        }
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        let (area, legend) = split_legend(&area, &entries)?;
        let top = counts.iter().copied().max().unwrap_or(0) as f64 + 1.0;
        let x1 = ((bins + 1) * width) as f64;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN_PX)
            .x_label_area_size(44)
            .y_label_area_size(52)
            .build_cartesian_2d(
                Ticked::whole(0.0..x1, MOST_TICKS),
                Ticked::whole(0.0..top, MOST_TICKS),
            )
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .x_desc("generations to success")
            .y_desc("runs")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(fail)?;
        if self.generations.is_empty() {
            let note = format!(
                "no successful runs: none of the {} run{} met the stop rule",
                self.runs,
                plural(self.runs)
            );
            figure::note(chart.plotting_area(), &note)?;
            return draw_legend(&legend, &entries);
        }
        chart
            .draw_series(
                counts
                    .iter()
                    .enumerate()
                    .filter(|(_, &n)| n > 0)
                    .map(|(b, &n)| {
                        let mut bar = Rectangle::new(
                            [
                                ((b * width) as f64, 0.0),
                                (((b + 1) * width) as f64, n as f64),
                            ],
                            BAR.filled(),
                        );
                        bar.set_margin(0, 0, BAR_GAP_PX, BAR_GAP_PX);
                        bar
                    }),
            )
            .map_err(fail)?;
        for (_, value, colour, stroke) in marks {
            let Some(v) = value else { continue };
            chart
                .draw_series(LineSeries::new(
                    [(v, 0.0), (v, top)],
                    colour.stroke_width(stroke),
                ))
                .map_err(fail)?;
        }
        draw_legend(&legend, &entries)
    }
}

/// "s" after a count other than one.
fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
