//! The topology heat map: hidden fields against enabled couplings of the successful champions,
//! run counts in the cells (the paper's Figure 4).

use std::collections::BTreeMap;

use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{
    self, draw_legend, fail, split_legend, Entry, Figure, Mark, AXIS_NAME_PX, FONT, TICK_PX,
    TITLE_PX,
};

/// Size of the figure, px.
const SIZE: (u32, u32) = (800, 600);
/// Margin around the chart, px.
const MARGIN_PX: u32 = 16;
/// The minimal architecture (1 hidden field, 5 couplings), outlined for reference.
const MINIMAL: RGBColor = RGBColor(220, 30, 30);
/// The minimal architecture's cell.
const MINIMAL_CELL: (i32, i32) = (5, 1);
/// Where the note of an empty map goes, as a share of the height from the top: the middle of
/// the top row of three, above the minimal architecture's cell.
const EMPTY_NOTE_AT: f64 = 1.0 / 6.0;
/// Counts in the cells, px.
const COUNT_PX: u32 = 18;
/// Above this share of the most champions a cell is dark, and its count white.
const DARK_SHARE: f64 = 0.5;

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
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut counts: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for &t in &self.topologies {
            *counts.entry(t).or_default() += 1;
        }
        // Always show the minimal architecture's cell (1 hidden, 5 couplings) for reference, and
        // one empty row and column around the champions' cells.
        let hidden = self
            .topologies
            .iter()
            .map(|t| t.0 as i32)
            .chain([MINIMAL_CELL.1]);
        let couplings = self
            .topologies
            .iter()
            .map(|t| t.1 as i32)
            .chain([MINIMAL_CELL.0]);
        let h0 = (hidden.clone().min().unwrap_or(MINIMAL_CELL.1) - 1).max(0);
        let h1 = hidden.max().unwrap_or(MINIMAL_CELL.1) + 1;
        let c0 = (couplings.clone().min().unwrap_or(MINIMAL_CELL.0) - 1).max(0);
        let c1 = couplings.max().unwrap_or(MINIMAL_CELL.0) + 1;
        let most = counts.values().copied().max().unwrap_or(1).max(1) as f64;
        let entries: Vec<Entry> = vec![
            (
                Mark::Swatch(shade(1.0)),
                "champions with this topology (their count in the cell; darker: more)".into(),
            ),
            (
                Mark::Outline(MINIMAL),
                "the minimal architecture: 1 hidden field, 5 couplings".into(),
            ),
        ];
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        let (area, legend) = split_legend(&area, &entries)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN_PX)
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
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .x_desc("enabled couplings of the champion (count)")
            .y_desc("hidden fields of the champion (count)")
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
                cell(MINIMAL_CELL.0, MINIMAL_CELL.1),
                MINIMAL.stroke_width(2),
            )))
            .map_err(fail)?;
        chart
            .draw_series(counts.iter().map(|(&(h, c), &n)| {
                let colour: &'static RGBColor = if n as f64 / most > DARK_SHARE {
                    &WHITE
                } else {
                    &BLACK
                };
                let style = TextStyle::from((FONT, COUNT_PX).into_font())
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
        if counts.is_empty() {
            // In the top row, which is empty, clear of the minimal architecture's outline.
            figure::note_at(
                chart.plotting_area(),
                "no successful runs: no champion topology to show",
                EMPTY_NOTE_AT,
            )?;
        }
        draw_legend(&legend, &entries)
    }
}
