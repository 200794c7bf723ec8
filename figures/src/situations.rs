//! The paper's Figure 7: a run's champion under the four stimulus situations of the paper's
//! protocol (cooperative, two complementary, inhibition), every field at the end of each.
//!
//! The situations are the phases of the built-in `paper` protocol, whatever protocol the run
//! was scored with: the figure is the paper's, and a run scored another way (the authors'
//! code's ten phases) is shown in the same four situations, so experiments compare. The
//! simulation is that of `neatfield evaluate --genome champion.json --protocol paper --seed S`,
//! S the noise seed of the champion's own evaluation (its `scored_by`), else
//! [`UNSCORED_SEED`]; under the paper's protocol the figure is that evaluation.

use std::path::{Path, PathBuf};

use evolution::genome::Interface;
use evolution::run::folder::{ScoredBy, CHAMPION_FILE};
use evolution::study::RunOutcome;
use evolution::Genome;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use scenarios::protocol::PAPER_PROTOCOL;
use scenarios::{PhaseEnd, Protocol};

use crate::error::{FigureError, Result};
use crate::fields::{self, Panel};
use crate::figure::{
    self, draw_legend, fail, split_legend, Figure, CAPTION_PX, FONT, GRID, TITLE_PX,
};

/// File name of the figure, without its extension.
pub const STEM: &str = "fields";
/// The noise seed of a champion whose file does not say which seed scored it (a confirmed
/// champion's fitness is the worst of several evaluations): `evaluate`'s default.
pub const UNSCORED_SEED: u64 = 0;
/// Width of one situation's column, px: room for a panel's axis names and its caption.
const COLUMN_PX: u32 = 440;
/// Height of one field's panel, px.
const PANEL_PX: u32 = 190;
/// Height of the title and the legend above the columns, px.
const HEADER_PX: u32 = 80;
/// Lines a situation's name may take in its column's heading; the rest goes on the last one.
const NAME_LINES: usize = 2;
/// Height of one line of a column's heading, px.
const LINE_PX: u32 = 22;
/// Height of a column's heading: its name, then its scores, px.
const HEADING_PX: u32 = LINE_PX * (NAME_LINES as u32 + 1) + 8;
/// Space left and right of a heading's lines, px.
const HEADING_PAD_PX: u32 = 12;
/// Size of a situation's name, px (between a title and a caption).
const NAME_PX: u32 = 18;
/// Grey of a situation's scores, which say how it went rather than what it is.
const SCORES: RGBColor = RGBColor(70, 70, 70);

/// One situation: its name, its objectives' scores and every field at its end.
struct Situation {
    name: String,
    scores: String,
    panels: Vec<Panel>,
}

impl Situation {
    /// The situation a phase of the protocol ends with, its fields named by `interface` and
    /// each field's stimuli marked.
    fn of(end: PhaseEnd<'_>, interface: &Interface) -> Situation {
        let arch = end.arch;
        let panels = (0..arch.field_count())
            .map(|i| {
                let mut panel = fields::panel(arch, interface, i);
                // A stimulus of amplitude 0 acts on nothing: it is not there.
                panel.stimuli = arch
                    .stimuli(i)
                    .iter()
                    .filter(|s| s.amplitude != 0.0)
                    .map(|s| s.position)
                    .collect();
                panel
            })
            .collect();
        Situation {
            name: format!("{}. {}", end.index + 1, end.phase.name),
            scores: end
                .objectives
                .iter()
                .map(|o| format!("{} {:.2}", o.name, o.score))
                .collect::<Vec<_>>()
                .join("   "),
            panels,
        }
    }
}

/// Every field of a champion at the end of each situation, a column per situation.
struct SituationsFigure {
    title: String,
    situations: Vec<Situation>,
    /// Why there are no situations.
    note: String,
}

/// Draws `run`'s champion (its champion.json) at the end of each situation of the paper's
/// protocol to `dir/fields.png` and `dir/fields.svg`; a run without a champion yet gets a
/// figure that says so.
pub fn draw_situations(run: &RunOutcome, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    figure::save(&situations(run)?, dir, STEM)
}

fn situations(run: &RunOutcome) -> Result<SituationsFigure, FigureError> {
    let path = run.dir.join(CHAMPION_FILE);
    if !path.is_file() {
        return Ok(SituationsFigure {
            title: format!("Fields of the champion of {}", run.name),
            situations: Vec::new(),
            note: format!("no champion yet: {} has no {CHAMPION_FILE}", run.name),
        });
    }
    let genome = Genome::load(&path)?;
    let scored = ScoredBy::of(&genome)
        .transpose()
        .map_err(|source| FigureError::ScoredBy {
            path: path.clone(),
            source,
        })?;
    let (settings, seed) = scored
        .as_ref()
        .map_or((run.info.settings, UNSCORED_SEED), |s| {
            (s.settings, s.noise_seed)
        });
    let simulated = |source| FigureError::Situations {
        path: path.clone(),
        source,
    };
    let protocol = Protocol::builtin(PAPER_PROTOCOL).map_err(simulated)?;
    let mut situations = Vec::new();
    scenarios::evaluate_phases(&genome.architecture(), &protocol, &settings, seed, |end| {
        situations.push(Situation::of(end, &genome.interface));
    })
    .map_err(simulated)?;
    Ok(SituationsFigure {
        title: title(
            &run.name,
            situations.len(),
            seed,
            scored.is_some(),
            settings.noise,
        ),
        situations,
        note: "the protocol has no phases".to_string(),
    })
}

/// The figure's title: the run, how many situations, and the noise seed with where it is from.
fn title(run: &str, situations: usize, seed: u64, scored: bool, noise: bool) -> String {
    let seed = match (noise, scored) {
        (false, _) => "no noise".to_string(),
        (true, true) => format!("noise seed {seed}, the one it was scored with"),
        (true, false) => format!("noise seed {seed}"),
    };
    format!(
        "Fields of the champion of {run} at the end of the {situations} situations of the paper's protocol ({seed})"
    )
}

/// `text` in lines of whole words, each one that `fits` (a word too wide alone keeps a line of
/// its own), at most `most` lines: the words left over go on the last one rather than be lost.
fn wrap(
    text: &str,
    most: usize,
    mut fits: impl FnMut(&str) -> Result<bool>,
) -> Result<Vec<String>> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        let joined = match lines.last() {
            Some(line) => {
                let longer = format!("{line} {word}");
                (lines.len() >= most.max(1) || fits(&longer)?).then_some(longer)
            }
            None => None,
        };
        match (joined, lines.last_mut()) {
            (Some(longer), Some(line)) => *line = longer,
            _ => lines.push(word.to_string()),
        }
    }
    Ok(lines)
}

impl Figure for SituationsFigure {
    fn size(&self) -> (u32, u32) {
        let rows = self.situations.iter().map(|s| s.panels.len()).max();
        (
            COLUMN_PX * self.situations.len().max(1) as u32,
            HEADER_PX + HEADING_PX + PANEL_PX * rows.unwrap_or(0).max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let entries = fields::legend(true);
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        // The legend goes above the columns, so it is read before them.
        let (_, strip) = split_legend(&area, &entries)?;
        let (strip, area) = area.split_vertically(strip.dim_in_pixel().1);
        draw_legend(&strip, &entries)?;
        if self.situations.is_empty() {
            return figure::note(&area, &self.note);
        }
        let rows = self.situations.iter().map(|s| s.panels.len()).max();
        let rows = rows.unwrap_or(0).max(1);
        let columns = area.split_evenly((1, self.situations.len()));
        for (i, (situation, column)) in self.situations.iter().zip(&columns).enumerate() {
            let (heading, panels) = column.split_vertically(HEADING_PX);
            draw_heading(situation, &heading)?;
            for (panel, region) in situation.panels.iter().zip(panels.split_evenly((rows, 1))) {
                fields::draw_panel(panel, &region)?;
            }
            // A rule between two situations, so that no panel is read as its neighbour's.
            if i > 0 {
                let h = column.dim_in_pixel().1 as i32;
                column
                    .draw(&PathElement::new(
                        vec![(0, 0), (0, h)],
                        GRID.stroke_width(2),
                    ))
                    .map_err(fail)?;
            }
        }
        Ok(())
    }
}

/// A situation's name, wrapped to its column, and its scores under it, centred.
fn draw_heading<DB: DrawingBackend>(
    situation: &Situation,
    area: &DrawingArea<DB, Shift>,
) -> Result<()> {
    let centre = Pos::new(HPos::Center, VPos::Center);
    let name_style = TextStyle::from((FONT, NAME_PX).into_font()).pos(centre);
    let score_style = TextStyle::from((FONT, CAPTION_PX).into_font())
        .color(&SCORES)
        .pos(centre);
    let room = area.dim_in_pixel().0.saturating_sub(2 * HEADING_PAD_PX);
    let lines = wrap(&situation.name, NAME_LINES, |line| {
        Ok(area.estimate_text_size(line, &name_style).map_err(fail)?.0 <= room)
    })?;
    let x = area.dim_in_pixel().0 as i32 / 2;
    let half = LINE_PX as i32 / 2;
    for (row, line) in lines.iter().enumerate() {
        let y = row as i32 * LINE_PX as i32 + half;
        area.draw_text(line, &name_style, (x, y)).map_err(fail)?;
    }
    let y = lines.len() as i32 * LINE_PX as i32 + half;
    area.draw_text(&situation.scores, &score_style, (x, y))
        .map_err(fail)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{title, wrap};

    /// Fits a line of at most `width` characters.
    fn chars(width: usize) -> impl FnMut(&str) -> super::Result<bool> {
        move |line: &str| Ok(line.chars().count() <= width)
    }

    #[test]
    fn a_name_wraps_at_whole_words_and_keeps_every_word() {
        let name = "2. complementary: hand moves to the small object at 10";
        assert_eq!(
            wrap(name, 2, chars(30)).expect("wrap"),
            ["2. complementary: hand moves", "to the small object at 10"]
        );
        assert_eq!(wrap(name, 3, chars(80)).expect("wrap"), [name]);
        // Past the last line allowed, the words stay on it.
        let lines = wrap(name, 2, chars(12)).expect("wrap");
        assert_eq!(lines.len(), 2);
        assert_eq!(lines.join(" "), name);
        // A word too wide for any line has one of its own.
        assert_eq!(
            wrap("a enormously b", 3, chars(4)).expect("wrap"),
            ["a", "enormously", "b"]
        );
        assert!(wrap("", 2, chars(4)).expect("wrap").is_empty());
    }

    #[test]
    fn the_title_says_which_seed_and_where_it_is_from() {
        assert_eq!(
            title("run-014", 4, 52, true, true),
            "Fields of the champion of run-014 at the end of the 4 situations of the paper's protocol (noise seed 52, the one it was scored with)"
        );
        assert!(title("run-0", 4, 0, false, true).ends_with("(noise seed 0)"));
        assert!(title("run-0", 4, 9, true, false).ends_with("(no noise)"));
    }
}
