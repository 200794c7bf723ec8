//! Historical markings for a whole run: innovation numbers of couplings and ids of hidden fields.
//!
//! NEAT lines genes up in crossover and distance by these markings, so they must mean the same
//! structure in every genome: within one generation the same new coupling (source, target) gets
//! the same innovation number, and the same split (the add-field mutation applied to the coupling
//! with the same innovation number) gets the same new hidden field id, in whichever genome it
//! happens. Numbers and ids are never reused. Hidden ids are global per run rather than per
//! genome: with per-genome ids, two genomes splitting different couplings would both call their
//! new field 5, and crossover would wrongly treat the two fields as one.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::genome::{Genome, Interface};

/// One run's innovation counter, hidden-id counter and this generation's assignments.
///
/// Maps are `BTreeMap`s so that nothing depends on hash order; they are written as lists, so a
/// tracker serialises to JSON and TOML alike.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "TrackerRecord", into = "TrackerRecord")]
pub struct InnovationTracker {
    next_innovation: u64,
    next_hidden: u32,
    couplings: BTreeMap<(u32, u32), u64>,
    splits: BTreeMap<u64, u32>,
}

impl InnovationTracker {
    /// A tracker whose first innovation number is `next`; hidden ids start above the default
    /// interface's ports.
    pub fn new(next: u64) -> Self {
        Self::for_interface(next, &Interface::default())
    }

    /// A tracker whose first innovation number is `next`; hidden ids start above `interface`'s
    /// ports.
    pub fn for_interface(next: u64, interface: &Interface) -> Self {
        Self {
            next_innovation: next,
            next_hidden: interface.first_hidden(),
            couplings: BTreeMap::new(),
            splits: BTreeMap::new(),
        }
    }

    /// Starts a new generation: the same structure created from now on gets new markings.
    pub fn begin_generation(&mut self) {
        self.couplings.clear();
        self.splits.clear();
    }

    /// The innovation number of a new coupling `source -> target`: the one already given to this
    /// pair in this generation, else a new one.
    pub fn number(&mut self, source: u32, target: u32) -> u64 {
        if let Some(&n) = self.couplings.get(&(source, target)) {
            return n;
        }
        let n = self.fresh_number();
        self.couplings.insert((source, target), n);
        n
    }

    /// A new innovation number tied to no pair (for the rare case a genome already holds the
    /// pair's number, see `mutation`).
    pub fn fresh_number(&mut self) -> u64 {
        let n = self.next_innovation;
        self.next_innovation = self.next_innovation.saturating_add(1);
        n
    }

    /// The id of the hidden field created by splitting the coupling `split_innovation`: the one
    /// already given to this split in this generation, else a new one (upward, per run).
    pub fn hidden_field(&mut self, split_innovation: u64) -> u32 {
        if let Some(&id) = self.splits.get(&split_innovation) {
            return id;
        }
        let id = self.fresh_hidden_field();
        self.splits.insert(split_innovation, id);
        id
    }

    /// A new hidden field id tied to no split.
    pub fn fresh_hidden_field(&mut self) -> u32 {
        let id = self.next_hidden;
        self.next_hidden = id.saturating_add(1);
        id
    }

    /// The innovation number the next new coupling will get.
    pub fn next(&self) -> u64 {
        self.next_innovation
    }

    /// The id the next new hidden field will get.
    pub fn next_hidden(&self) -> u32 {
        self.next_hidden
    }

    /// Moves both counters past everything `genome` uses, so genomes that did not come from this
    /// tracker (seeds, imported files) never share a marking with new structure by accident.
    pub fn observe(&mut self, genome: &Genome) {
        if let Some(top) = genome.max_innovation() {
            self.next_innovation = self.next_innovation.max(top.saturating_add(1));
        }
        self.next_hidden = self.next_hidden.max(genome.next_hidden_id());
    }
}

impl Default for InnovationTracker {
    fn default() -> Self {
        Self::new(1)
    }
}

/// A coupling created in this generation and its number.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CouplingRecord {
    source: u32,
    target: u32,
    innovation: u64,
}

/// A split made in this generation and the hidden field it created.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SplitRecord {
    split_innovation: u64,
    hidden_field: u32,
}

/// The serialised form of a tracker.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrackerRecord {
    next_innovation: u64,
    next_hidden: u32,
    #[serde(default)]
    couplings: Vec<CouplingRecord>,
    #[serde(default)]
    splits: Vec<SplitRecord>,
}

impl From<InnovationTracker> for TrackerRecord {
    fn from(t: InnovationTracker) -> Self {
        Self {
            next_innovation: t.next_innovation,
            next_hidden: t.next_hidden,
            couplings: t
                .couplings
                .iter()
                .map(|(&(source, target), &innovation)| CouplingRecord {
                    source,
                    target,
                    innovation,
                })
                .collect(),
            splits: t
                .splits
                .iter()
                .map(|(&split_innovation, &hidden_field)| SplitRecord {
                    split_innovation,
                    hidden_field,
                })
                .collect(),
        }
    }
}

impl From<TrackerRecord> for InnovationTracker {
    fn from(r: TrackerRecord) -> Self {
        // An edited file could list a number at or past a counter; move the counters past every
        // listed marking so nothing is ever handed out twice.
        let top_innovation = r
            .couplings
            .iter()
            .map(|c| c.innovation.saturating_add(1))
            .max();
        let top_hidden = r
            .splits
            .iter()
            .map(|s| s.hidden_field.saturating_add(1))
            .max();
        Self {
            next_innovation: r.next_innovation.max(top_innovation.unwrap_or(0)),
            next_hidden: r.next_hidden.max(top_hidden.unwrap_or(0)),
            couplings: r
                .couplings
                .into_iter()
                .map(|c| ((c.source, c.target), c.innovation))
                .collect(),
            splits: r
                .splits
                .into_iter()
                .map(|s| (s.split_innovation, s.hidden_field))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_pair_same_generation_same_number() {
        let mut t = InnovationTracker::new(1);
        let a = t.number(1, 4);
        let b = t.number(2, 4);
        assert_eq!(t.number(1, 4), a);
        assert_ne!(a, b);
        t.begin_generation();
        let c = t.number(1, 4);
        assert!(c > b, "numbers are never reused");
        assert_eq!(t.next(), c + 1);
    }

    #[test]
    fn same_split_same_generation_same_hidden_id() {
        let mut t = InnovationTracker::new(1);
        assert_eq!(t.hidden_field(7), 5);
        assert_eq!(t.hidden_field(7), 5);
        assert_eq!(t.hidden_field(8), 6);
        t.begin_generation();
        assert_eq!(t.hidden_field(7), 7);
        assert_eq!(t.fresh_hidden_field(), 8);
    }

    #[test]
    fn round_trips_through_json() {
        let mut t = InnovationTracker::new(10);
        t.number(1, 4);
        t.number(3, 5);
        t.hidden_field(10);
        let text = serde_json::to_string(&t).unwrap();
        let back: InnovationTracker = serde_json::from_str(&text).unwrap();
        assert_eq!(back, t);
    }

    #[test]
    fn an_inconsistent_record_never_reuses_a_number() {
        let text = r#"{"next_innovation": 1, "next_hidden": 5,
            "couplings": [{"source": 1, "target": 4, "innovation": 9}],
            "splits": [{"split_innovation": 9, "hidden_field": 12}]}"#;
        let mut t: InnovationTracker = serde_json::from_str(text).unwrap();
        assert_eq!(t.number(2, 4), 10);
        assert_eq!(t.fresh_hidden_field(), 13);
    }
}
