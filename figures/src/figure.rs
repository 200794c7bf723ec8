//! A figure drawn once per backend: the same drawing as PNG and as SVG, and what every figure
//! shares (type sizes, whole-number ticks, a legend strip, a note in an empty chart).

use std::path::{Path, PathBuf};

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use crate::error::fail;
use crate::error::{FigureError, Result};

/// Font of every text.
pub const FONT: &str = "sans-serif";
/// Figure titles, px.
pub const TITLE_PX: u32 = 20;
/// Panel captions, px.
pub const CAPTION_PX: u32 = 16;
/// Axis names, px.
pub const AXIS_NAME_PX: u32 = 15;
/// Tick labels, px.
pub const TICK_PX: u32 = 14;
/// Legend entries and notes, px.
pub const LEGEND_PX: u32 = 14;
/// Height of one row of a legend strip, px.
const LEGEND_ROW_PX: u32 = 24;
/// Space above and below the rows of a legend strip, px.
const LEGEND_PAD_PX: u32 = 6;
/// Width of the mark (line, swatch, marker) before a legend entry's text, px.
const LEGEND_MARK_PX: i32 = 26;
/// Space between a mark and its text, and between two entries, px.
const LEGEND_GAP_PX: i32 = 8;
/// Space between two legend entries, px.
const LEGEND_ENTRY_GAP_PX: i32 = 22;
/// Length of a dash and of the gap after it in dashed lines, px.
pub const DASH_PX: u32 = 6;
/// Grey of grid lines: light enough to stay behind the data.
pub const GRID: RGBColor = RGBColor(225, 225, 225);
/// Grey of notes written in an empty chart.
const NOTE: RGBColor = RGBColor(90, 90, 90);

/// Something drawn into a drawing area of a fixed pixel size.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws into `area` (already white).
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Draws `figure` into `area` and writes it out, the errors naming `path`.
fn draw_into<DB: DrawingBackend>(
    figure: &impl Figure,
    area: &DrawingArea<DB, Shift>,
    path: &Path,
) -> Result<(), FigureError> {
    let drawn = |source| FigureError::Draw {
        path: path.to_path_buf(),
        source,
    };
    area.fill(&WHITE).map_err(|e| drawn(fail(e)))?;
    figure.draw(area).map_err(drawn)?;
    area.present().map_err(|e| FigureError::Write {
        path: path.to_path_buf(),
        source: fail(e),
    })
}

/// Draws `figure` to `dir/stem.png` and `dir/stem.svg`; returns both paths.
pub fn save(figure: &impl Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, FigureError> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    draw_into(
        figure,
        &BitMapBackend::new(&png, figure.size()).into_drawing_area(),
        &png,
    )?;
    draw_into(
        figure,
        &SVGBackend::new(&svg, figure.size()).into_drawing_area(),
        &svg,
    )?;
    Ok(vec![png, svg])
}

/// Draws `figure` to `path`: SVG if its name ends in `.svg`, else PNG.
pub fn save_as(figure: &impl Figure, path: &Path) -> Result<()> {
    let svg = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if svg {
        let area = SVGBackend::new(path, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(fail)?;
        figure.draw(&area)?;
        area.present().map_err(fail)
    } else {
        let area = BitMapBackend::new(path, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(fail)?;
        figure.draw(&area)?;
        area.present().map_err(fail)
    }
}

/// `colour` at `opacity` over white, as one opaque colour (for a legend swatch of a
/// translucent fill).
pub fn faded(colour: &impl Color, opacity: f64) -> RGBColor {
    let (r, g, b) = colour.rgb();
    let mix = |c: u8| (255.0 + (c as f64 - 255.0) * opacity.clamp(0.0, 1.0)).round() as u8;
    RGBColor(mix(r), mix(g), mix(b))
}

/// Whole-number ticks from `lo` to `hi`, at most `most` of them, one step of 1, 2 or 5 times a
/// power of ten apart: plotters' own ticks on a short range are fractions, which print as
/// repeated whole numbers ("0 0 1 2 2").
pub fn whole_ticks(lo: f64, hi: f64, most: usize) -> Vec<f64> {
    let first = lo.ceil();
    let last = hi.floor();
    if !(first.is_finite() && last.is_finite()) || last < first {
        return Vec::new();
    }
    let span = last - first;
    let most = most.max(2) as f64;
    let mut scale = 1.0;
    let step = loop {
        if let Some(s) = [1.0, 2.0, 5.0]
            .iter()
            .map(|m| m * scale)
            .find(|s| (span / s).floor() + 1.0 <= most)
        {
            break s;
        }
        scale *= 10.0;
    };
    let start = (first / step).ceil() * step;
    (0..)
        .map(|k| start + k as f64 * step)
        .take_while(|&t| t <= last)
        .collect()
}

/// A linear axis over `range` ticked and gridded exactly at `ticks`. plotters' own key points
/// on a range of reals are fractions, and its key-point wrapper has no default labels for reals.
#[derive(Debug, Clone)]
pub struct Ticked {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Ticked {
    /// An axis over `range` with these ticks.
    pub fn new(range: Range<f64>, ticks: Vec<f64>) -> Ticked {
        Ticked { range, ticks }
    }

    /// An axis over `range` with whole-number ticks, at most `most` (see [`whole_ticks`]).
    pub fn whole(range: Range<f64>, most: usize) -> Ticked {
        let ticks = whole_ticks(range.start, range.end, most);
        Ticked::new(range, ticks)
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        RangedCoordf64::from(self.range.clone()).map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Only bold points: a light line between two ticks would be a tick without a label.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// What a legend entry shows before its text.
#[derive(Debug, Clone, Copy)]
pub enum Mark {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A dashed line of this colour and width.
    Dashed(RGBColor, u32),
    /// A filled box.
    Swatch(RGBColor),
    /// An outlined box.
    Outline(RGBColor),
    /// A filled triangle (a marker).
    Triangle(RGBColor),
    /// No mark: the entry is a note.
    Text,
}

/// One entry of a legend strip.
pub type Entry = (Mark, String);

fn legend_style() -> TextStyle<'static> {
    TextStyle::from((FONT, LEGEND_PX).into_font()).pos(Pos::new(HPos::Left, VPos::Center))
}

/// Where each entry goes, as (row, x of its mark), wrapping at the area's width.
fn layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<Vec<(u32, i32)>> {
    let width = area.dim_in_pixel().0 as i32;
    let style = legend_style();
    let (mut row, mut x) = (0, LEGEND_GAP_PX);
    let mut places = Vec::with_capacity(entries.len());
    for (mark, text) in entries {
        let text_w = area.estimate_text_size(text, &style).map_err(fail)?.0 as i32;
        let mark_w = match mark {
            Mark::Text => 0,
            _ => LEGEND_MARK_PX + LEGEND_GAP_PX,
        };
        let w = mark_w + text_w;
        if x > LEGEND_GAP_PX && x + w > width {
            row += 1;
            x = LEGEND_GAP_PX;
        }
        places.push((row, x));
        x += w + LEGEND_ENTRY_GAP_PX;
    }
    Ok(places)
}

/// Splits a legend strip off the bottom of `area`, as tall as `entries` need when they wrap
/// at its width: (what is left above, the strip).
pub fn split_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(DrawingArea<DB, Shift>, DrawingArea<DB, Shift>)> {
    let rows = layout(area, entries)?.last().map_or(0, |(row, _)| row + 1);
    let strip = rows * LEGEND_ROW_PX + 2 * LEGEND_PAD_PX;
    let height = area.dim_in_pixel().1;
    Ok(area.split_vertically(height.saturating_sub(strip)))
}

/// Draws `entries` left to right into a strip from [`split_legend`], wrapping at its width.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<()> {
    let places = layout(area, entries)?;
    let style = legend_style();
    let half = (LEGEND_ROW_PX / 2) as i32;
    for ((mark, text), &(row, x)) in entries.iter().zip(&places) {
        let y = (LEGEND_PAD_PX + row * LEGEND_ROW_PX) as i32 + half;
        let (x0, x1) = (x, x + LEGEND_MARK_PX);
        let box_half = half / 2;
        match *mark {
            Mark::Line(colour, width) => area
                .draw(&PathElement::new(
                    vec![(x0, y), (x1, y)],
                    colour.stroke_width(width),
                ))
                .map_err(fail)?,
            Mark::Dashed(colour, width) => area
                .draw(&DashedPathElement::new(
                    vec![(x0, y), (x1, y)],
                    DASH_PX,
                    DASH_PX / 2,
                    colour.stroke_width(width),
                ))
                .map_err(fail)?,
            Mark::Swatch(colour) => area
                .draw(&Rectangle::new(
                    [(x0, y - box_half), (x1, y + box_half)],
                    colour.filled(),
                ))
                .map_err(fail)?,
            Mark::Outline(colour) => area
                .draw(&Rectangle::new(
                    [(x0, y - box_half), (x1, y + box_half)],
                    colour.stroke_width(2),
                ))
                .map_err(fail)?,
            Mark::Triangle(colour) => area
                .draw(&TriangleMarker::new(
                    ((x0 + x1) / 2, y),
                    box_half + 1,
                    colour.filled(),
                ))
                .map_err(fail)?,
            Mark::Text => {}
        }
        let text_x = match mark {
            Mark::Text => x,
            _ => x1 + LEGEND_GAP_PX,
        };
        area.draw_text(text, &style, (text_x, y)).map_err(fail)?;
    }
    Ok(())
}

/// Writes `text` in the middle of `area` (a chart's plotting area, say): the reason a chart
/// is empty, so that empty reads as meant rather than as a rendering fault.
pub fn note<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    text: &str,
) -> Result<()> {
    note_at(area, text, 0.5)
}

/// [`note`] at `share` of the area's height from its top (clear of what the chart does show).
pub fn note_at<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    text: &str,
    share: f64,
) -> Result<()> {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, LEGEND_PX + 2).into_font())
        .color(&NOTE)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let area = area.strip_coord_spec();
    let y = (h as f64 * share.clamp(0.0, 1.0)) as i32;
    area.draw_text(text, &style, (w as i32 / 2, y))
        .map_err(fail)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::whole_ticks;

    #[test]
    fn whole_ticks_never_repeat_and_stay_in_range() {
        assert_eq!(whole_ticks(0.0, 4.0, 10), vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(
            whole_ticks(0.0, 70.0, 10),
            vec![0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0]
        );
        assert_eq!(whole_ticks(0.0, 1.0, 10), vec![0.0, 1.0]);
        assert_eq!(whole_ticks(-0.5, 0.5, 10), vec![0.0]);
        assert_eq!(whole_ticks(0.0, 12.0, 5), vec![0.0, 5.0, 10.0]);
        assert!(whole_ticks(0.2, 0.8, 10).is_empty());
        for hi in 1..300 {
            let t = whole_ticks(0.0, hi as f64, 8);
            assert!(
                t.len() <= 8 && t.windows(2).all(|w| w[0] < w[1]),
                "{hi}: {t:?}"
            );
        }
    }
}
