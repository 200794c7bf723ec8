//! The distribution of generations to success over the runs of an experiment.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{fail, whole_number, Figure};

/// Generations to success of the successful runs of an experiment.
pub struct GenerationsFigure {
    /// Caption.
    pub title: String,
    /// Generations each successful run took.
    pub generations: Vec<usize>,
    /// The largest generation limit of the runs.
    pub limit: usize,
}

impl Figure for GenerationsFigure {
    fn size(&self) -> (u32, u32) {
        (800, 500)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let end = self
            .limit
            .max(self.generations.iter().copied().max().unwrap_or(1))
            .max(1);
        // About 20 bins over the generation limit (10 generations each for the paper's 200).
        let width = end.div_ceil(20).max(1);
        let bins = end.div_ceil(width);
        let mut counts = vec![0usize; bins + 1];
        for &g in &self.generations {
            counts[(g / width).min(bins)] += 1;
        }
        let top = counts.iter().copied().max().unwrap_or(0) as f64 + 1.0;
        let x1 = ((bins + 1) * width) as f64;
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(44)
            .build_cartesian_2d(0.0..x1, 0.0..top)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(WHITE)
            .x_desc(format!("generations to success (bins of {width})"))
            .y_desc("runs")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_labels(top as usize + 1)
            .y_label_formatter(&whole_number)
            .draw()
            .map_err(fail)?;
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
                            RGBColor(70, 110, 180).filled(),
                        );
                        bar.set_margin(0, 0, 1, 1);
                        bar
                    }),
            )
            .map_err(fail)?;
        let values: Vec<f64> = self.generations.iter().map(|&g| g as f64).collect();
        // The mean's line is wider, so that it still shows beneath a median at the same place.
        let marks = [
            ("mean", evolution::study::mean(&values), RED, 5),
            ("median", evolution::study::median(&values), BLACK, 2),
        ];
        for (name, value, colour, stroke) in marks {
            let Some(v) = value else { continue };
            chart
                .draw_series(LineSeries::new(
                    [(v, 0.0), (v, top)],
                    colour.stroke_width(stroke),
                ))
                .map_err(fail)?
                .label(format!("{name} {v:.1}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(stroke))
                });
        }
        if !self.generations.is_empty() {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(fail)?;
        }
        Ok(())
    }
}
