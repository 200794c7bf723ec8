//! Best and mean fitness over the generations of one run, beside the champion's objectives.

use anyhow::Result;
use evolution::run::records::GenerationRecord;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{fail, whole_number, Figure};

/// Fitness of one run.
pub struct FitnessFigure {
    /// Caption.
    pub title: String,
    /// generations.jsonl of the run.
    pub records: Vec<GenerationRecord>,
    /// The champion's objectives, by name.
    pub objectives: Vec<(String, f64)>,
    /// The success threshold of every objective.
    pub threshold: f64,
}

impl Figure for FitnessFigure {
    fn size(&self) -> (u32, u32) {
        (1100, 500)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = area.titled(&self.title, ("sans-serif", 20)).map_err(fail)?;
        let (left, right) = area.split_horizontally(680);
        self.draw_curves(&left)?;
        self.draw_objectives(&right)
    }
}

impl FitnessFigure {
    fn draw_curves<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let first = self.records.first().map_or(0, |r| r.generation) as f64;
        let last = self.records.last().map_or(1, |r| r.generation) as f64;
        let last = if last > first { last } else { first + 1.0 };
        // Embodied totals run above 1; abstract ones stay in [0, 1].
        let top = self
            .records
            .iter()
            .map(|r| r.best_fitness)
            .fold(1.0f64, f64::max)
            * 1.05;
        let mut chart = ChartBuilder::on(area)
            .caption("fitness over generations", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(first..last, 0.0..top)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("generation")
            .y_desc("total fitness")
            .x_label_formatter(&whole_number)
            .draw()
            .map_err(fail)?;
        type Value = fn(&GenerationRecord) -> f64;
        let series: [(&str, RGBColor, Value); 2] = [
            ("best", BLUE, |r| r.best_fitness),
            ("mean", RGBColor(230, 120, 20), |r| r.mean_fitness),
        ];
        for (name, colour, value) in series {
            chart
                .draw_series(LineSeries::new(
                    self.records.iter().map(|r| (r.generation as f64, value(r))),
                    colour.stroke_width(2),
                ))
                .map_err(fail)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(fail)?;
        Ok(())
    }

    fn draw_objectives<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        // Integer ranges are inclusive as segments: 0..n - 1 has n bars (at least two slots).
        let n = self.objectives.len().max(2) as i32;
        let names: Vec<String> = self.objectives.iter().map(|(n, _)| n.clone()).collect();
        let label = move |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) => names.get(*i as usize).cloned().unwrap_or_default(),
            _ => String::new(),
        };
        let mut chart = ChartBuilder::on(area)
            .caption("objectives of the champion", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(40)
            .build_cartesian_2d((0..n - 1).into_segmented(), 0.0..1.05)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(WHITE)
            .x_labels(n as usize + 1)
            .x_label_formatter(&label)
            .y_desc("score")
            .draw()
            .map_err(fail)?;
        let threshold = self.threshold;
        chart
            .draw_series(self.objectives.iter().enumerate().map(|(i, (_, v))| {
                let colour = if *v >= threshold {
                    RGBColor(40, 140, 60)
                } else {
                    RED
                };
                let mut bar = Rectangle::new(
                    [
                        (SegmentValue::Exact(i as i32), 0.0),
                        (SegmentValue::Exact(i as i32 + 1), v.clamp(0.0, 1.05)),
                    ],
                    colour.filled(),
                );
                bar.set_margin(0, 0, 6, 6);
                bar
            }))
            .map_err(fail)?;
        chart
            .draw_series(LineSeries::new(
                [
                    (SegmentValue::Exact(0), threshold),
                    (SegmentValue::Last, threshold),
                ],
                BLACK.stroke_width(1),
            ))
            .map_err(fail)?;
        Ok(())
    }
}
