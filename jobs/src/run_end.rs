//! How a run ended, in the words `neatfield evolve` prints: its champion, its wall time and,
//! embodied, its episodes; and the heading it starts with.

use evolution::run::folder::{CHAMPION_FILE, EMBODIED_FILE};

use crate::embodied_record::embodied_totals;
use crate::error::JobsError;
use crate::run::RunEnd;
use crate::setup::RunSetup;

/// The start of the heading of a run, before its protocol and threads are known.
pub fn heading(setup: &RunSetup) -> String {
    format!(
        "run {} (seed {}, population {}, up to {} generations",
        setup.folder.dir().display(),
        setup.info.seed,
        setup.config.population.size,
        setup.config.population.generations,
    )
}

/// The wall time said: this call's, and the whole run's when it was resumed.
fn elapsed_text(elapsed_s: f64, total_s: f64) -> String {
    if total_s > elapsed_s + 0.05 {
        format!("{elapsed_s:.1} s now, {total_s:.1} s in all")
    } else {
        format!("{elapsed_s:.1} s")
    }
}

impl RunEnd {
    /// The lines printed at the end of a run, each ending in a newline.
    pub fn text(&self) -> Result<String, JobsError> {
        let RunEnd {
            folder,
            config,
            population,
            elapsed_s,
            embodied,
            shown_scenario,
        } = self;
        let elapsed_s = *elapsed_s;
        let success = population.succeeded(config);
        let champion = population.champion.as_ref().ok_or(JobsError::NoChampion)?;
        // A resumed run reports its whole wall time, not only this call's.
        let total_s: f64 = evolution::study::read_generations(folder.dir())
            .map(|records| records.iter().map(|r| r.wall_time_s).sum())
            .unwrap_or(elapsed_s);
        let mut out = format!(
            "{} after {} generations ({} evaluations, {}): champion of generation {} with {} hidden fields and {} enabled couplings, total {:.4}, objectives [{}]\n",
            if success { "success" } else { "no success" },
            population.generation + 1,
            population.evaluations,
            elapsed_text(elapsed_s, total_s),
            champion.generation,
            champion.genome.hidden_count(),
            champion.genome.enabled_count(),
            champion.fitness.total,
            champion.fitness.objectives.iter().map(|o| format!("{o:.3}")).collect::<Vec<_>>().join(", ")
        );
        if *embodied {
            let totals = embodied_totals(&folder.path(EMBODIED_FILE));
            out.push_str(&format!(
                "episodes: {} run for {} genomes ({} of them confirmations); {} of {} genomes ({:.1}%) ran none ({} of them passed the pre-filter but were beyond the generation's share)\n",
                totals.episodes,
                totals.embodied,
                totals.confirmation_episodes,
                totals.saved,
                totals.genomes,
                100.0 * totals.saved as f64 / totals.genomes.max(1) as f64,
                totals.beyond_share
            ));
        }
        out.push_str(&format!(
            "champion: {}\n",
            folder.path(CHAMPION_FILE).display()
        ));
        out.push_str(&format!(
            "record its episode for Foxglove: {}\n",
            record_command(folder, *embodied, shown_scenario)
        ));
        Ok(out)
    }
}

/// The command that records the champion's episode on `scenario` next to it, in the settings
/// of an embodied run's episodes.
fn record_command(
    folder: &evolution::run::folder::RunFolder,
    embodied: bool,
    scenario: &str,
) -> String {
    let quoted = |path: std::path::PathBuf| {
        let text = path.display().to_string();
        if text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+:".contains(c))
        {
            text
        } else {
            format!("'{}'", text.replace('\'', "'\\''"))
        }
    };
    let mut command = format!(
        "neatfield episode --genome {} --scenario {scenario} --record {}",
        quoted(folder.path(CHAMPION_FILE)),
        quoted(folder.path("champion.mcap")),
    );
    if embodied {
        command.push_str(&format!(
            " --embodied {}",
            quoted(folder.path(crate::embodied_settings::EMBODIED_SETTINGS_FILE))
        ));
    }
    command
}

#[cfg(test)]
mod tests {
    use super::elapsed_text;

    #[test]
    fn a_resumed_run_says_its_whole_wall_time() {
        assert_eq!(elapsed_text(2.0, 2.04), "2.0 s");
        assert_eq!(elapsed_text(2.0, 5.0), "2.0 s now, 5.0 s in all");
    }
}
