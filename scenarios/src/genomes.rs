//! Genomes shipped with neatfield, as genome-format JSON text.

/// The packing task's shipped genomes (name, JSON text).
pub const PACKING_GENOMES: [(&str, &str); 2] = [
    ("paper-fig5", include_str!("../genomes/paper-fig5.json")),
    ("minimal", include_str!("../genomes/minimal.json")),
];

/// Names of the shipped genomes.
pub fn builtin_names() -> Vec<&'static str> {
    PACKING_GENOMES.iter().map(|(n, _)| *n).collect()
}

/// The JSON text of a shipped genome.
pub fn builtin(name: &str) -> Option<&'static str> {
    PACKING_GENOMES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}
