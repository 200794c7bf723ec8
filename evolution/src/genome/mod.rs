//! The genome: field genes and coupling genes, plus whatever else its file carries.
//!
//! Reading a genome file goes through the steps in order: `text` (JSON text, tolerating the
//! `NaN` other tools write), `values` (typed values, every problem collected), `read` (the
//! genome), `validate` (the rules); `file` loads and saves the format, `decode` turns a
//! genome into the controller's architecture.

mod decode;
pub(crate) mod error;
pub(crate) mod file;
pub mod interface;
mod read;
pub(crate) mod text;
pub(crate) mod validate;
pub(crate) mod values;

use std::fmt;

pub use error::InterfaceError;
pub use interface::{Interface, Port};
pub use validate::{MAX_COUPLINGS, MAX_FIELDS};

use controller::KernelSpec;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// What a field is for: it receives a stimulus, drives the robot, or neither.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// Receives a task stimulus (the interface's first ids).
    Input,
    /// Is read by the task (the interface's ids after the inputs).
    Output,
    /// Added by evolution (ids above the interface's).
    Hidden,
}

impl Role {
    /// The name used in the genome format.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Input => "input",
            Role::Output => "output",
            Role::Hidden => "hidden",
        }
    }

    /// Parses a genome-format role name.
    pub fn parse(name: &str) -> Option<Role> {
        match name {
            "input" => Some(Role::Input),
            "output" => Some(Role::Output),
            "hidden" => Some(Role::Hidden),
            _ => None,
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One field: its identity, its dynamics and its self-interaction kernel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldGene {
    /// Field id; the ids of the genome's [`Interface`] have a fixed meaning.
    pub id: u32,
    /// Input, output or hidden; must agree with the id.
    pub role: Role,
    /// Time scale, in the unit of dt.
    pub tau: f64,
    /// Resting level.
    pub h: f64,
    /// Steepness of the sigmoid output.
    pub beta: f64,
    /// Self-interaction kernel.
    pub kernel: KernelSpec,
}

/// One coupling: `source`'s output, convolved with `kernel`, feeds `target` while enabled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingGene {
    /// Historical marker that lines genes up in crossover.
    pub innovation: u64,
    /// Id of the source field.
    pub source: u32,
    /// Id of the target field.
    pub target: u32,
    /// Disabled genes stay in the genome (NEAT may re-enable them) but are not decoded.
    pub enabled: bool,
    /// Coupling kernel; the sign of its amplitude says excitatory or inhibitory.
    pub kernel: KernelSpec,
}

/// A NEAT genome of a DNF architecture.
///
/// Fields and couplings are kept in file order, which is also simulation order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Genome {
    /// Field genes.
    pub fields: Vec<FieldGene>,
    /// Coupling genes, enabled or not.
    pub couplings: Vec<CouplingGene>,
    /// The fields the task connects to (left out of a file when it is the default).
    pub interface: Interface,
    /// Other top-level keys of the file (such as `fitness` or `meta`), written back unchanged.
    pub extra: Map<String, Value>,
}

impl Genome {
    /// The field with `id`.
    pub fn field(&self, id: u32) -> Option<&FieldGene> {
        self.fields.iter().find(|f| f.id == id)
    }

    /// The field with `id`, for changing it.
    pub fn field_mut(&mut self, id: u32) -> Option<&mut FieldGene> {
        self.fields.iter_mut().find(|f| f.id == id)
    }

    /// Position of the field with `id` in [`Genome::fields`].
    pub fn field_index(&self, id: u32) -> Option<usize> {
        self.fields.iter().position(|f| f.id == id)
    }

    /// Fields with `role`, in genome order.
    pub fn fields_with_role(&self, role: Role) -> impl Iterator<Item = &FieldGene> + '_ {
        self.fields.iter().filter(move |f| f.role == role)
    }

    /// Number of hidden fields.
    pub fn hidden_count(&self) -> usize {
        self.fields_with_role(Role::Hidden).count()
    }

    /// The id a new hidden field should take: one above every id in use, and above the
    /// interface's.
    pub fn next_hidden_id(&self) -> u32 {
        let top = self
            .fields
            .iter()
            .map(|f| f.id.saturating_add(1))
            .max()
            .unwrap_or(0);
        top.max(self.interface.first_hidden())
    }

    /// The coupling gene with `innovation`.
    pub fn coupling(&self, innovation: u64) -> Option<&CouplingGene> {
        self.couplings.iter().find(|c| c.innovation == innovation)
    }

    /// The coupling gene with `innovation`, for changing it.
    pub fn coupling_mut(&mut self, innovation: u64) -> Option<&mut CouplingGene> {
        self.couplings
            .iter_mut()
            .find(|c| c.innovation == innovation)
    }

    /// The coupling gene from `source` to `target`, enabled or not.
    pub fn coupling_between(&self, source: u32, target: u32) -> Option<&CouplingGene> {
        self.couplings
            .iter()
            .find(|c| c.source == source && c.target == target)
    }

    /// Enabled coupling genes, in genome order.
    pub fn enabled_couplings(&self) -> impl Iterator<Item = &CouplingGene> + '_ {
        self.couplings.iter().filter(|c| c.enabled)
    }

    /// Number of enabled couplings.
    pub fn enabled_count(&self) -> usize {
        self.enabled_couplings().count()
    }

    /// Largest innovation number in the genome.
    pub fn max_innovation(&self) -> Option<u64> {
        self.couplings.iter().map(|c| c.innovation).max()
    }

    /// The free-form `meta` object of the file, if it has one.
    pub fn meta(&self) -> Option<&Map<String, Value>> {
        self.extra.get("meta").and_then(Value::as_object)
    }
}
