//! The rules every genome obeys, applied alike to a file being loaded and to a genome in memory
//! (where mutation operators may have broken them).

use std::collections::HashMap;

use controller::KernelSpec;

use crate::genome::interface::Interface;
use crate::genome::values::{check_number, Problems, Sign};
use crate::genome::{Genome, Role};

/// The top-level key of a genome's interface, left out when it is the default.
pub(crate) const INTERFACE_KEY: &str = "interface";

/// Top-level keys the genome itself owns; `extra` must not repeat them.
pub(crate) const RESERVED_KEYS: [&str; 3] = ["fields", "couplings", INTERFACE_KEY];

/// The most fields a genome may have: evolved champions have 5 to 8, so 1,000 is far beyond
/// any run, while a file of millions (a mistake or an attack) is refused before it is read on.
pub const MAX_FIELDS: usize = 1_000;

/// The most coupling genes a genome may have: evolved champions have about 15 to 20, and an
/// evaluation's cost grows with each, so 5,000 keeps a genome's evaluation within minutes.
pub const MAX_COUPLINGS: usize = 5_000;

/// The problem of a genome with more than `max` genes of a kind (`fields` or `couplings`).
pub(crate) fn too_many(key: &str, count: usize, max: usize) -> String {
    format!("`{key}` has {count} entries, more than the limit of {max} a genome may have")
}

/// What the topology rules need to know of a field; `None` where the file did not say.
#[derive(Debug, Clone)]
pub(crate) struct FieldView {
    /// Names the field in messages.
    pub(crate) label: String,
    pub(crate) id: Option<u32>,
    pub(crate) role: Option<Role>,
}

/// What the topology rules need to know of a coupling.
#[derive(Debug, Clone)]
pub(crate) struct CouplingView {
    /// Names the coupling in messages.
    pub(crate) label: String,
    pub(crate) innovation: Option<u64>,
    pub(crate) source: Option<u32>,
    pub(crate) target: Option<u32>,
}

/// How messages name the field at `index`.
pub(crate) fn field_label(index: usize, id: Option<u32>) -> String {
    match id {
        Some(id) => format!("fields[{index}] (id {id})"),
        None => format!("fields[{index}]"),
    }
}

/// How messages name the coupling at `index`.
pub(crate) fn coupling_label(index: usize, innovation: Option<u64>) -> String {
    match innovation {
        Some(n) => format!("couplings[{index}] (innovation {n})"),
        None => format!("couplings[{index}]"),
    }
}

/// Which rule a numeric parameter obeys: time scales, steepness and widths must be positive.
pub(crate) fn sign_of(key: &str) -> Sign {
    if matches!(key, "tau" | "beta") || key.starts_with("sigma") {
        Sign::Positive
    } else {
        Sign::Any
    }
}

/// Ids against roles, duplicates, the required fields, and every coupling's endpoints.
pub(crate) fn check_topology(
    interface: &Interface,
    fields: &[FieldView],
    couplings: &[CouplingView],
    problems: &mut Problems,
) {
    let mut first_with_id: HashMap<u32, usize> = HashMap::new();
    for (index, field) in fields.iter().enumerate() {
        let Some(id) = field.id else { continue };
        if let Some(role) = field.role {
            check_role(interface, &field.label, id, role, problems);
        } else if interface.role_for_id(id).is_none() {
            problems.add(&field.label, id_zero_message(interface));
        }
        match first_with_id.get(&id) {
            Some(&first) => problems.add(
                &field.label,
                format!("duplicate id {id} (fields[{first}] has it too)"),
            ),
            None => {
                first_with_id.insert(id, index);
            }
        }
    }
    let ids_readable = fields.iter().all(|f| f.id.is_some());
    for id in interface.required() {
        // An unreadable id may be the missing one; its own problem is reported already.
        if ids_readable && !first_with_id.contains_key(&id) {
            problems.add(
                "",
                format!("missing field {id} ({})", interface.describe(id)),
            );
        }
    }
    // Endpoints are judged by the role their id prescribes: a field whose declared role is wrong
    // has its own problem, and should not make every coupling touching it look wrong too.
    let role_of = |id: u32| first_with_id.get(&id).map(|_| interface.role_for_id(id));
    let mut innovations: HashMap<u64, usize> = HashMap::new();
    let mut pairs: HashMap<(u32, u32), usize> = HashMap::new();
    for (index, coupling) in couplings.iter().enumerate() {
        let label = &coupling.label;
        if let Some(n) = coupling.innovation {
            if let Some(&first) = innovations.get(&n) {
                problems.add(
                    label,
                    format!("duplicate innovation {n} (couplings[{first}] has it too)"),
                );
            } else {
                innovations.insert(n, index);
            }
        }
        for (key, end) in [("source", coupling.source), ("target", coupling.target)] {
            let Some(id) = end else { continue };
            match role_of(id) {
                None => problems.add(label, format!("`{key}` {id} is not a field of this genome")),
                Some(Some(Role::Output)) if key == "source" => problems.add(
                    label,
                    if interface.outputs().count() == 1 {
                        format!("`source` {id} is the output field; the output cannot be a source")
                    } else {
                        format!("`source` {id} is an output field; outputs cannot be sources")
                    },
                ),
                Some(Some(Role::Input)) if key == "target" => problems.add(
                    label,
                    format!("`target` {id} is an input field; inputs cannot be targets"),
                ),
                Some(_) => {}
            }
        }
        let (Some(source), Some(target)) = (coupling.source, coupling.target) else {
            continue;
        };
        if source == target {
            problems.add(
                label,
                format!(
                    "couples field {source} to itself; a field's self-interaction is its `kernel`"
                ),
            );
        }
        if let Some(&first) = pairs.get(&(source, target)) {
            problems.add(
                label,
                format!(
                    "duplicate coupling {source} -> {target} (couplings[{first}] joins them too)"
                ),
            );
        } else {
            pairs.insert((source, target), index);
        }
    }
}

fn id_zero_message(interface: &Interface) -> String {
    format!(
        "`id` 0 is not allowed: {}, hidden fields start at {}",
        interface.ranges(),
        interface.first_hidden()
    )
}

/// The role must be the one the id range prescribes.
fn check_role(interface: &Interface, label: &str, id: u32, role: Role, problems: &mut Problems) {
    match interface.role_for_id(id) {
        None => problems.add(label, id_zero_message(interface)),
        Some(expected) if expected == role => {}
        Some(Role::Hidden) => problems.add(
            label,
            format!(
                "`role` is `{role}`, but id {id} is a hidden id ({})",
                interface.ranges()
            ),
        ),
        Some(expected) => problems.add(
            label,
            format!(
                "`role` must be `{expected}` for id {id} ({}), got `{role}`; hidden ids start at {}",
                interface.describe(id),
                interface.first_hidden()
            ),
        ),
    }
}

/// Every parameter of `kernel` finite, every width positive; `prefix` is "kernel.".
pub(crate) fn check_kernel(owner: &str, kernel: &KernelSpec, problems: &mut Problems) {
    for (name, value) in kernel.parameters() {
        check_number(
            owner,
            &format!("kernel.{name}"),
            value,
            sign_of(name),
            problems,
        );
    }
}

impl Genome {
    /// Checks the same rules as loading a file does; returns every problem found.
    pub fn validate(&self) -> Result<(), Vec<String>> {
        let mut problems = Problems::default();
        // The same limits as a file has, so that a genome that saves also loads.
        for (key, count, max) in [
            ("fields", self.fields.len(), MAX_FIELDS),
            ("couplings", self.couplings.len(), MAX_COUPLINGS),
        ] {
            if count > max {
                problems.add("", too_many(key, count, max));
            }
        }
        let fields: Vec<FieldView> = self
            .fields
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let label = field_label(i, Some(f.id));
                for (key, value) in [("tau", f.tau), ("h", f.h), ("beta", f.beta)] {
                    check_number(&label, key, value, sign_of(key), &mut problems);
                }
                check_kernel(&label, &f.kernel, &mut problems);
                FieldView {
                    label,
                    id: Some(f.id),
                    role: Some(f.role),
                }
            })
            .collect();
        let couplings: Vec<CouplingView> = self
            .couplings
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let label = coupling_label(i, Some(c.innovation));
                check_kernel(&label, &c.kernel, &mut problems);
                CouplingView {
                    label,
                    innovation: Some(c.innovation),
                    source: Some(c.source),
                    target: Some(c.target),
                }
            })
            .collect();
        check_topology(&self.interface, &fields, &couplings, &mut problems);
        for key in RESERVED_KEYS
            .iter()
            .filter(|k| self.extra.contains_key(**k))
        {
            problems.add(
                "",
                format!(
                    "`extra` holds a key `{key}`, which the genome's own `{key}` would clash with"
                ),
            );
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems.into_vec())
        }
    }
}
