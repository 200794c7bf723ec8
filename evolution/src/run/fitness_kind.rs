//! What a run scores its genomes by, as run.json and experiment.json spell it.

use std::fmt;

use serde::{Deserialize, Serialize};

/// How the genomes of a run are scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FitnessKind {
    /// The protocol's objectives (the paper's seven by default).
    #[default]
    Abstract,
    /// Closed-loop episodes behind an abstract pre-filter.
    Embodied,
}

impl FitnessKind {
    /// The name in run.json ("abstract", "embodied").
    pub fn name(self) -> &'static str {
        match self {
            FitnessKind::Abstract => "abstract",
            FitnessKind::Embodied => "embodied",
        }
    }

    /// Whether genomes are scored by episodes.
    pub fn is_embodied(self) -> bool {
        self == FitnessKind::Embodied
    }
}

impl fmt::Display for FitnessKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::FitnessKind;

    #[test]
    fn json_and_display_spell_the_names_run_json_always_had() {
        for (kind, name) in [
            (FitnessKind::Abstract, "abstract"),
            (FitnessKind::Embodied, "embodied"),
        ] {
            assert_eq!(
                serde_json::to_string(&kind).ok(),
                Some(format!("\"{name}\""))
            );
            assert_eq!(kind.to_string(), name);
            let back: Result<FitnessKind, _> = serde_json::from_str(&format!("\"{name}\""));
            assert_eq!(back.ok(), Some(kind));
        }
        assert!(serde_json::from_str::<FitnessKind>("\"toy\"").is_err());
    }
}
