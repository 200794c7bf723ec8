//! The species stack plot of one run: species sizes over generations, one band per species
//! (the paper's Figure 6).

use std::collections::BTreeMap;

use anyhow::Result;
use evolution::run::records::SpeciesRecord;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{fail, whole_number, Figure};

/// Species sizes of one run.
pub struct SpeciesFigure {
    /// Caption.
    pub title: String,
    /// species.jsonl of the run.
    pub records: Vec<SpeciesRecord>,
}

impl Figure for SpeciesFigure {
    fn size(&self) -> (u32, u32) {
        (900, 500)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        // Generation -> species id -> size; species in the order they first appear.
        let mut sizes: BTreeMap<usize, BTreeMap<u32, usize>> = BTreeMap::new();
        let mut order: Vec<u32> = Vec::new();
        for r in &self.records {
            *sizes
                .entry(r.generation)
                .or_default()
                .entry(r.id)
                .or_default() += r.size;
            if !order.contains(&r.id) {
                order.push(r.id);
            }
        }
        let generations: Vec<usize> = sizes.keys().copied().collect();
        // A single generation is drawn one generation wide.
        let xs: Vec<(f64, usize)> = match generations.as_slice() {
            [] => vec![],
            [g] => vec![(*g as f64 - 0.5, *g), (*g as f64 + 0.5, *g)],
            many => many.iter().map(|&g| (g as f64, g)).collect(),
        };
        let top = sizes
            .values()
            .map(|s| s.values().sum::<usize>())
            .max()
            .unwrap_or(1)
            .max(1) as f64;
        let (x0, x1) = match (xs.first(), xs.last()) {
            (Some(a), Some(b)) => (a.0, b.0),
            _ => (0.0, 1.0),
        };
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(WHITE)
            .x_desc("generation")
            .y_desc("members")
            .x_label_formatter(&whole_number)
            .y_label_formatter(&whole_number)
            .draw()
            .map_err(fail)?;
        let mut below = vec![0.0; xs.len()];
        for (k, id) in order.iter().enumerate() {
            let above: Vec<f64> = xs
                .iter()
                .zip(&below)
                .map(|((_, g), b)| b + sizes[g].get(id).copied().unwrap_or(0) as f64)
                .collect();
            let mut points: Vec<(f64, f64)> =
                xs.iter().zip(&above).map(|((x, _), &y)| (*x, y)).collect();
            points.extend(xs.iter().zip(&below).rev().map(|((x, _), &y)| (*x, y)));
            let colour = Palette99::pick(k);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    points,
                    colour.mix(0.85).filled(),
                )))
                .map_err(fail)?;
            below = above;
        }
        Ok(())
    }
}
