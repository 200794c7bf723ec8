//! Every task neatfield knows, by name (docs/tasks.md). A task is a `sim::Task`; packing, the
//! paper's, lives in sim, and every other task in a folder of its own under tasks/, registered
//! by one line in [`TASKS`] (and its path in this crate's Cargo.toml).

use evolution::genome::{Interface, InterfaceError};
use sim::packing::Packing;
use sim::task::DEFAULT_TASK;
pub use sim::Task;

/// The registered tasks, the default first.
pub static TASKS: &[&dyn Task] = &[&Packing, &sorting::Sorting];

/// No registered task has the name asked for.
#[derive(Debug, thiserror::Error)]
#[error("no task named `{name}` (known: {known})")]
pub struct UnknownTask {
    /// The name asked for.
    pub name: String,
    /// The registered names.
    pub known: String,
}

/// A task's genome interface does not hold together (two ports of one name, say).
#[derive(Debug, thiserror::Error)]
#[error("task `{task}`: its ports are no genome interface")]
pub struct BadInterface {
    /// The task.
    pub task: &'static str,
    /// Why.
    #[source]
    pub source: InterfaceError,
}

/// A genome does not fit the task asked for, or any task.
#[derive(Debug, thiserror::Error)]
pub enum GenomeTaskError {
    /// Its interface is no registered task's.
    #[error("the genome's interface ({interface}) is no registered task's (known: {known})")]
    NoTask {
        /// The genome's interface.
        interface: Interface,
        /// The registered names.
        known: String,
    },
    /// It is another task's than the one asked for.
    #[error("--task {asked} does not fit the genome, whose interface ({interface}) is task {of_genome}'s")]
    Other {
        /// The task asked for.
        asked: &'static str,
        /// The genome's interface.
        interface: Interface,
        /// The genome's task.
        of_genome: &'static str,
    },
}

/// The task of a genome of `interface`, refused if `asked` names another.
pub fn for_genome(
    asked: Option<&'static dyn Task>,
    interface: &Interface,
) -> Result<&'static dyn Task, GenomeTaskError> {
    let of_genome = of_interface(interface).ok_or_else(|| GenomeTaskError::NoTask {
        interface: interface.clone(),
        known: names().join(", "),
    })?;
    match asked {
        Some(asked) if asked.name() != of_genome.name() => Err(GenomeTaskError::Other {
            asked: asked.name(),
            interface: interface.clone(),
            of_genome: of_genome.name(),
        }),
        _ => Ok(of_genome),
    }
}

/// The registered names, in order.
pub fn names() -> Vec<&'static str> {
    TASKS.iter().map(|t| t.name()).collect()
}

/// The task of runs, files and messages that name none: packing.
pub fn default_task() -> &'static dyn Task {
    TASKS[0]
}

/// A registered task by name.
pub fn by_name(name: &str) -> Result<&'static dyn Task, UnknownTask> {
    TASKS
        .iter()
        .copied()
        .find(|t| t.name() == name)
        .ok_or_else(|| UnknownTask {
            name: name.to_string(),
            known: names().join(", "),
        })
}

/// The task a run folder, recording or message names (none: the default).
pub fn named(name: Option<&str>) -> Result<&'static dyn Task, UnknownTask> {
    by_name(name.unwrap_or(DEFAULT_TASK))
}

/// A task's genome interface: its inputs from field 1, then its outputs.
pub fn interface(task: &dyn Task) -> Result<Interface, BadInterface> {
    Interface::new(task.inputs(), task.outputs()).map_err(|source| BadInterface {
        task: task.name(),
        source,
    })
}

/// The task whose interface `interface` is (a genome's task).
pub fn of_interface(interface: &Interface) -> Option<&'static dyn Task> {
    TASKS
        .iter()
        .copied()
        .find(|t| self::interface(*t).is_ok_and(|i| i == *interface))
}

/// A shipped genome of any task by name: the task and the genome's JSON text.
pub fn genome(name: &str) -> Option<(&'static dyn Task, &'static str)> {
    TASKS.iter().copied().find_map(|t| {
        t.genomes()
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| (t, *text))
    })
}

/// Every shipped genome's name, task by task.
pub fn genome_names() -> Vec<&'static str> {
    TASKS
        .iter()
        .flat_map(|t| t.genomes().iter().map(|(n, _)| *n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_task_has_a_distinct_name_and_a_valid_interface() {
        let mut seen = std::collections::BTreeSet::new();
        for task in TASKS {
            assert!(seen.insert(task.name()), "{} twice", task.name());
            interface(*task).expect("interface");
            assert!(!task.scenario_names().is_empty());
            for name in task.scenario_names() {
                assert!(task.scenario(name).is_some(), "{}: {name}", task.name());
            }
            for (name, _) in task.protocols() {
                task.resolve_protocol(name).expect("shipped protocol");
            }
            task.resolve_protocol(task.default_protocol(false))
                .expect("abstract protocol");
            task.resolve_protocol(task.default_protocol(true))
                .expect("pre-filter");
            assert!(task.scenario(task.shown_scenario()).is_some());
        }
        assert_eq!(default_task().name(), DEFAULT_TASK);
    }

    #[test]
    fn packing_keeps_the_default_interface_and_unknown_names_are_refused() {
        let packing = by_name("packing").expect("packing");
        assert_eq!(interface(packing).expect("ports"), Interface::default());
        assert_eq!(
            of_interface(&Interface::default()).map(|t| t.name()),
            Some("packing")
        );
        let err = by_name("nope").expect_err("unknown");
        assert!(err.to_string().contains("known: packing"), "{err}");
        assert_eq!(genome("paper-fig5").map(|(t, _)| t.name()), Some("packing"));
        assert!(genome("nope").is_none());
        let default = Interface::default();
        assert_eq!(
            for_genome(None, &default).expect("packing").name(),
            "packing"
        );
        let other = Interface::new(&["a", "b"], &["c"]).expect("ports");
        let err = for_genome(None, &other).expect_err("no task");
        assert!(err.to_string().contains("no registered task's"), "{err}");
        for task in TASKS.iter().filter(|t| t.name() != "packing") {
            let err = for_genome(Some(*task), &default).expect_err("another task's");
            assert!(err.to_string().contains("is task packing's"), "{err}");
        }
    }
}
