//! The one-line report of a generation that `evolve` and `experiment` show.

use evolution::run::records::GenerationRecord;

use crate::embodied_record::EmbodiedRecord;

/// Shortest generation time a rate is computed over, s (a rate over 0 s is no rate).
const MIN_WALL_TIME_S: f64 = 1e-9;

/// A generation in one line: best and mean fitness, species, the champion's topology and the
/// evaluation rate; for an embodied run its episodes and its champion's record.
pub fn generation_line(
    record: &GenerationRecord,
    population_size: usize,
    embodied: Option<&EmbodiedRecord>,
) -> String {
    let rate = population_size as f64 / record.wall_time_s.max(MIN_WALL_TIME_S);
    let mut line = format!(
        "best {:.4} mean {:.4} species {:>3} hidden {} couplings {:>2} {:.0} eval/s",
        record.best_fitness,
        record.mean_fitness,
        record.species,
        record.champion_hidden_fields,
        record.champion_enabled_couplings,
        rate
    );
    if let Some(e) = embodied {
        line.push_str(&format!(
            ", {} genomes ran {} episodes",
            e.embodied, e.episodes
        ));
        if let (Some(trials), Some(successes)) = (e.champion_episodes, e.champion_right) {
            line.push_str(&format!(
                "; champion right in {successes} of {trials} episodes"
            ));
        }
    }
    line
}
