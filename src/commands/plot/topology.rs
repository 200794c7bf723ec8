//! The topology heat map: hidden fields against enabled couplings of the successful champions,
//! run counts in the cells (the paper's Figure 4).

use std::collections::BTreeMap;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{fail, Figure};

/// Topologies of the successful champions of an experiment.
pub struct TopologyFigure {
    /// Caption.
    pub title: String,
    /// (hidden fields, enabled couplings) of each champion.
    pub topologies: Vec<(usize, usize)>,
}

/// White to dark blue as `share` goes from 0 to 1.
fn shade(share: f64) -> RGBColor {
    let mix = |from: f64, to: f64| (from + (to - from) * share.clamp(0.0, 1.0)).round() as u8;
    RGBColor(mix(255.0, 8.0), mix(255.0, 48.0), mix(255.0, 107.0))
}

impl Figure for TopologyFigure {
    fn size(&self) -> (u32, u32) {
        (800, 600)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut counts: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for &t in &self.topologies {
            *counts.entry(t).or_default() += 1;
        }
        // Always show the minimal architecture's cell (1 hidden, 5 couplings) for reference, and
        // one empty row and column around the champions' cells.
        let hidden = self.topologies.iter().map(|t| t.0 as i32).chain([1]);
        let couplings = self.topologies.iter().map(|t| t.1 as i32).chain([5]);
        let h0 = (hidden.clone().min().unwrap_or(1) - 1).max(0);
        let h1 = hidden.max().unwrap_or(1) + 1;
        let c0 = (couplings.clone().min().unwrap_or(5) - 1).max(0);
        let c1 = couplings.max().unwrap_or(5) + 1;
        let most = counts.values().copied().max().unwrap_or(1).max(1) as f64;
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            // Integer ranges are inclusive as segments: c0..c1 has c1 - c0 + 1 cells.
            .build_cartesian_2d((c0..c1).into_segmented(), (h0..h1).into_segmented())
            .map_err(fail)?;
        let label = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) => i.to_string(),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels((c1 - c0 + 2) as usize)
            .y_labels((h1 - h0 + 2) as usize)
            .x_label_formatter(&label)
            .y_label_formatter(&label)
            .x_desc("enabled couplings")
            .y_desc("hidden fields")
            .draw()
            .map_err(fail)?;
        let cell = |c: i32, h: i32| {
            [
                (SegmentValue::Exact(c), SegmentValue::Exact(h)),
                (SegmentValue::Exact(c + 1), SegmentValue::Exact(h + 1)),
            ]
        };
        chart
            .draw_series(counts.iter().map(|(&(h, c), &n)| {
                Rectangle::new(cell(c as i32, h as i32), shade(n as f64 / most).filled())
            }))
            .map_err(fail)?;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                cell(5, 1),
                RED.stroke_width(2),
            )))
            .map_err(fail)?;
        chart
            .draw_series(counts.iter().map(|(&(h, c), &n)| {
                let colour: &'static RGBColor = if n as f64 / most > 0.5 {
                    &WHITE
                } else {
                    &BLACK
                };
                let style = TextStyle::from(("sans-serif", 18).into_font())
                    .color(colour)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                Text::new(
                    n.to_string(),
                    (
                        SegmentValue::CenterOf(c as i32),
                        SegmentValue::CenterOf(h as i32),
                    ),
                    style,
                )
            }))
            .map_err(fail)?;
        Ok(())
    }
}
