//! Best and mean fitness over the generations of one run, beside the champion's objectives as
//! one named bar each.

use crate::error::Result;
use evolution::config::StopRule;
use evolution::run::records::GenerationRecord;
use plotters::coord::ranged1d::SegmentValue;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{
    self, draw_legend, fail, split_legend, Entry, Figure, Mark, Ticked, AXIS_NAME_PX, CAPTION_PX,
    FONT, GRID, TICK_PX, TITLE_PX,
};

/// Size of the figure for the paper's seven objectives (and fewer), px.
const SIZE: (u32, u32) = (1100, 500);
/// Objectives that fit the standard size; more get a wider, taller figure, a row each.
const STANDARD_OBJECTIVES: usize = 7;
/// Width of the figure with more objectives (their names are longer: "L1 f1 ..."), px.
const WIDE_WIDTH: u32 = 1300;
/// Height of one objective's row in a figure with more objectives, px.
const ROW_PX: u32 = 22;
/// Height of the title, captions, axes and legend around the rows, px.
const ROWS_OVERHEAD_PX: u32 = 210;
/// Share of the figure's width given to the curves.
const CURVES_SHARE: f64 = 0.4;
/// Share of a row left empty above and below its bar.
const BAR_GAP_SHARE: f64 = 0.18;
/// Space between the objective names and the axis, px.
const NAME_PAD_PX: u32 = 14;
/// Space between the score axis' end and the column of values, px.
const VALUE_GAP_PX: i32 = 8;
/// A value as printed, for the width of their column.
const VALUE_SAMPLE: &str = "0.00";
/// Intervals between the score ticks from 0 to 1 (0.2 apart).
const SCORE_TICKS: usize = 5;
/// Most generation ticks.
const MOST_TICKS: usize = 12;
/// Headroom above the highest curve.
const HEADROOM: f64 = 1.05;
/// Margin of each panel, px (wide enough for a tick label centred on the axis' end).
const MARGIN_PX: u32 = 16;
/// Space above the bars for the threshold's label, px.
const THRESHOLD_LABEL_PX: u32 = 22;

/// Best total of each generation.
const BEST: RGBColor = RGBColor(30, 80, 200);
/// Mean total of each generation.
const MEAN: RGBColor = RGBColor(230, 120, 20);
/// The fitness 1 of an embodied run: genomes above it ran episodes.
const EPISODE_FLOOR: RGBColor = RGBColor(120, 120, 120);
/// An objective at or above the threshold.
pub const MET: RGBColor = RGBColor(40, 140, 60);
/// An objective below the threshold.
pub const MISSED: RGBColor = RGBColor(200, 50, 40);

/// One objective of the champion.
#[derive(Debug, Clone)]
pub struct Objective {
    /// Its name in the run ("f1", "L2 f5", "embodied").
    pub name: String,
    /// What it asks for, when the run's protocol says ("robot action: bump at 30").
    pub meaning: Option<String>,
    /// The champion's score, in [0, 1].
    pub value: f64,
}

impl Objective {
    fn label(&self) -> String {
        match &self.meaning {
            Some(m) => format!("{}  {m}", self.name),
            None => self.name.clone(),
        }
    }
}

/// Fitness of one run.
pub struct FitnessFigure {
    /// Caption.
    pub title: String,
    /// generations.jsonl of the run.
    pub records: Vec<GenerationRecord>,
    /// The champion's objectives.
    pub objectives: Vec<Objective>,
    /// The generation the champion comes from, if there is one.
    pub champion_generation: Option<usize>,
    /// The success threshold.
    pub threshold: f64,
    /// What must reach it: every objective (the paper) or the total (the authors' code).
    pub rule: StopRule,
    /// Whether the run is embodied (a total above 1 means the genome ran episodes).
    pub embodied: bool,
}

impl Figure for FitnessFigure {
    fn size(&self) -> (u32, u32) {
        let n = self.objectives.len() as u32;
        if self.objectives.len() <= STANDARD_OBJECTIVES {
            SIZE
        } else {
            (WIDE_WIDTH, (ROWS_OVERHEAD_PX + n * ROW_PX).max(SIZE.1))
        }
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        let width = area.dim_in_pixel().0 as f64;
        let (left, right) = area.split_horizontally((width * CURVES_SHARE) as u32);
        self.draw_curves(&left)?;
        self.draw_objectives(&right)
    }
}

/// Score ticks every 0.2 and at the threshold, unless it is one of them already.
fn score_ticks(threshold: f64) -> Vec<f64> {
    let mut ticks: Vec<f64> = (0..=SCORE_TICKS)
        .map(|k| k as f64 / SCORE_TICKS as f64)
        .collect();
    if (0.0..=1.0).contains(&threshold) && ticks.iter().all(|t| (t - threshold).abs() > 1e-9) {
        ticks.push(threshold);
        ticks.sort_by(f64::total_cmp);
    }
    ticks
}

impl FitnessFigure {
    fn draw_curves<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut entries: Vec<Entry> = vec![
            (Mark::Line(BEST, 2), "best of the generation".into()),
            (Mark::Line(MEAN, 2), "mean of the generation".into()),
        ];
        if self.embodied {
            entries.push((
                Mark::Dashed(EPISODE_FLOOR, 1),
                "1: above it, the genome ran episodes".into(),
            ));
        }
        // Under the total rule the threshold is the total's, so it goes on these curves.
        let total_rule = self.rule == StopRule::Total;
        if total_rule {
            entries.push((
                Mark::Dashed(BLACK, 2),
                format!("success threshold {:.2} (the total)", self.threshold),
            ));
        }
        let (area, legend) = split_legend(area, &entries)?;
        let first = self.records.first().map_or(0, |r| r.generation) as f64;
        let last = self.records.last().map_or(1, |r| r.generation) as f64;
        let last = if last > first { last } else { first + 1.0 };
        // Embodied totals run above 1; abstract ones stay in [0, 1].
        let top = self
            .records
            .iter()
            .map(|r| r.best_fitness)
            .fold(1.0f64, f64::max)
            * HEADROOM;
        let mut chart = ChartBuilder::on(&area)
            .caption("total fitness over the generations", (FONT, CAPTION_PX))
            .margin(MARGIN_PX)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(Ticked::whole(first..last, MOST_TICKS), 0.0..top)
            .map_err(fail)?;
        let y_name = if self.embodied {
            "total fitness (abstract score up to 1, then episodes)"
        } else {
            "total fitness (weighted mean of the objectives)"
        };
        chart
            .configure_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .x_desc("generation")
            .y_desc(y_name)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(fail)?;
        if self.embodied {
            chart
                .draw_series(DashedLineSeries::new(
                    [(first, 1.0), (last, 1.0)],
                    figure::DASH_PX,
                    figure::DASH_PX / 2,
                    EPISODE_FLOOR.stroke_width(1),
                ))
                .map_err(fail)?;
        }
        if total_rule {
            chart
                .draw_series(DashedLineSeries::new(
                    [(first, self.threshold), (last, self.threshold)],
                    figure::DASH_PX,
                    figure::DASH_PX / 2,
                    BLACK.stroke_width(2),
                ))
                .map_err(fail)?;
        }
        type Value = fn(&GenerationRecord) -> f64;
        let series: [(RGBColor, Value); 2] =
            [(BEST, |r| r.best_fitness), (MEAN, |r| r.mean_fitness)];
        for (colour, value) in series {
            chart
                .draw_series(LineSeries::new(
                    self.records.iter().map(|r| (r.generation as f64, value(r))),
                    colour.stroke_width(2),
                ))
                .map_err(fail)?;
        }
        draw_legend(&legend, &entries)
    }

    fn draw_objectives<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let threshold = self.threshold;
        let entries: Vec<Entry> = vec![
            (Mark::Swatch(MET), format!("at least {threshold:.2}: met")),
            (
                Mark::Swatch(MISSED),
                format!("below {threshold:.2}: missed"),
            ),
            (
                Mark::Dashed(BLACK, 2),
                match self.rule {
                    StopRule::EveryObjective => {
                        format!("success threshold {threshold:.2} (every objective)")
                    }
                    StopRule::Total => {
                        format!("threshold {threshold:.2} (the run's rule asks it of the total)")
                    }
                },
            ),
        ];
        let (area, legend) = split_legend(area, &entries)?;
        let labels: Vec<String> = self.objectives.iter().map(Objective::label).collect();
        let tick_style = TextStyle::from((FONT, TICK_PX).into_font());
        let mut name_width = 0;
        for l in &labels {
            name_width = name_width.max(area.estimate_text_size(l, &tick_style).map_err(fail)?.0);
        }
        // One row per objective, the first at the top; segments 0..=last, so at least one.
        let value_width = area
            .estimate_text_size(VALUE_SAMPLE, &tick_style)
            .map_err(fail)?
            .0;
        let n = self.objectives.len();
        let last = n.max(1) as i32 - 1;
        let row = move |i: usize| last - i as i32;
        let caption = match self.champion_generation {
            Some(g) => format!("objectives of the champion (generation {g})"),
            None => "objectives of the best genome".to_string(),
        };
        let mut chart = ChartBuilder::on(&area)
            .caption(caption, (FONT, CAPTION_PX))
            .margin(MARGIN_PX)
            .margin_top(MARGIN_PX + THRESHOLD_LABEL_PX)
            .margin_right(MARGIN_PX + value_width + VALUE_GAP_PX as u32)
            .x_label_area_size(44)
            .y_label_area_size(name_width + NAME_PAD_PX)
            .build_cartesian_2d(
                Ticked::new(0.0..1.0, score_ticks(threshold)),
                (0..last).into_segmented(),
            )
            .map_err(fail)?;
        let name_of = move |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(r) => usize::try_from(last - r)
                .ok()
                .and_then(|i| labels.get(i).cloned())
                .unwrap_or_default(),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .disable_y_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .y_labels(n + 1)
            .y_label_formatter(&name_of)
            .x_label_formatter(&|v| format!("{v:.1}"))
            .x_desc("score (0 to 1)")
            .draw()
            .map_err(fail)?;
        if n == 0 {
            return figure::note(chart.plotting_area(), "no objectives recorded");
        }
        let row_px = chart.plotting_area().dim_in_pixel().1 as f64 / n as f64;
        let gap = (row_px * BAR_GAP_SHARE).round() as u32;
        chart
            .draw_series(self.objectives.iter().enumerate().map(|(i, o)| {
                let colour = if o.value >= threshold { MET } else { MISSED };
                let mut bar = Rectangle::new(
                    [
                        (0.0, SegmentValue::Exact(row(i))),
                        (o.value.clamp(0.0, 1.0), SegmentValue::Exact(row(i) + 1)),
                    ],
                    colour.filled(),
                );
                bar.set_margin(gap, gap, 0, 0);
                bar
            }))
            .map_err(fail)?;
        // The values in a column right of the axis, where no bar or line runs through them.
        let base = area.get_base_pixel();
        for (i, o) in self.objectives.iter().enumerate() {
            let (x, y) = chart.backend_coord(&(1.0, SegmentValue::CenterOf(row(i))));
            let colour = if o.value >= threshold {
                &BLACK
            } else {
                &MISSED
            };
            let style = TextStyle::from((FONT, TICK_PX).into_font())
                .color(colour)
                .pos(Pos::new(HPos::Left, VPos::Center));
            area.draw_text(
                &format!("{:.2}", o.value),
                &style,
                (x - base.0 + VALUE_GAP_PX, y - base.1),
            )
            .map_err(fail)?;
        }
        chart
            .draw_series(DashedLineSeries::new(
                [
                    (threshold, SegmentValue::Exact(0)),
                    (threshold, SegmentValue::Exact(last + 1)),
                ],
                figure::DASH_PX,
                figure::DASH_PX / 2,
                BLACK.stroke_width(2),
            ))
            .map_err(fail)?;
        // The threshold's value above the line, in the space kept over the bars.
        let style =
            TextStyle::from((FONT, TICK_PX).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
        chart
            .draw_series(std::iter::once(Text::new(
                format!("threshold {threshold:.2}"),
                (threshold, SegmentValue::Exact(last + 1)),
                style,
            )))
            .map_err(fail)?;
        draw_legend(&legend, &entries)
    }
}
