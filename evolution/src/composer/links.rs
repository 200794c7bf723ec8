//! Linking the elements of a dnf-composer file: which kernel is whose self-kernel, which
//! couples what into what, which noise feeds which field; and whether names, `inputs` and the
//! listing fields all agree.

use std::collections::{BTreeMap, HashMap, HashSet};

use super::elements::{Element, Kind};
use super::names::KernelRole;
use crate::genome::values::Problems;

/// What the links of one field turned out to be.
#[derive(Debug, Default)]
pub(crate) struct FieldLinks {
    /// Index (in the element list) of the field's self-kernel.
    pub(crate) self_kernel: Option<usize>,
    /// Amplitudes of the noise elements it takes as input.
    pub(crate) noise: Vec<f64>,
    /// An input could not be read, so a missing self-kernel may be that input.
    unreadable_input: bool,
}

/// The links of the whole file.
#[derive(Debug, Default)]
pub(crate) struct Links {
    /// Element index of each neural field, by field id.
    pub(crate) fields: BTreeMap<u32, usize>,
    /// Links of each field, by field id.
    pub(crate) of_field: BTreeMap<u32, FieldLinks>,
    /// Field ids that list each coupling kernel (by element index) among their inputs.
    listed_by: HashMap<usize, Vec<u32>>,
}

/// Links `elements`; `all_names` holds every name in the file, readable element or not, so
/// that an unreadable element is not reported a second time as missing.
pub(crate) fn link(
    elements: &[Element],
    all_names: &HashSet<&str>,
    problems: &mut Problems,
) -> Links {
    let mut links = Links::default();
    for (j, e) in elements.iter().enumerate() {
        if let Kind::Field { id, .. } = e.kind {
            match links.fields.get(&id) {
                Some(&first) => {
                    let first = &elements[first].label;
                    problems.add(
                        &e.label,
                        format!("a second neural field with id {id} (after {first})"),
                    );
                }
                None => {
                    links.fields.insert(id, j);
                }
            }
        }
    }
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (j, e) in elements.iter().enumerate() {
        by_name.entry(e.name.as_str()).or_insert(j);
    }
    for (&id, &j) in &links.fields {
        let field = &elements[j];
        let link = links.of_field.entry(id).or_default();
        for name in &field.inputs {
            match by_name.get(name.as_str()) {
                Some(&k) => {
                    link_input(elements, id, field, k, link, &mut links.listed_by, problems)
                }
                None if all_names.contains(name.as_str()) => link.unreadable_input = true,
                None => problems.add(
                    &field.label,
                    format!("`inputs` lists `{name}`, but no element has that name"),
                ),
            }
        }
    }
    check_kernels(elements, &links, problems);
    for (id, link) in &links.of_field {
        if link.self_kernel.is_none() && !link.unreadable_input {
            let field = &elements[links.fields[id]];
            problems.add(
                &field.label,
                format!("has no self-kernel (expected `gk {id}` or `mhk {id}` among its inputs)"),
            );
        }
    }
    links
}

/// Records element `k`, an input of field `id`, checking that the field may take it.
fn link_input(
    elements: &[Element],
    id: u32,
    field: &Element,
    k: usize,
    link: &mut FieldLinks,
    listed_by: &mut HashMap<usize, Vec<u32>>,
    problems: &mut Problems,
) {
    let name = &elements[k].name;
    match elements[k].kind {
        Kind::Field { .. } => problems.add(
            &field.label,
            format!(
                "`inputs` lists the neural field `{name}` directly; fields couple through kernels"
            ),
        ),
        Kind::Kernel {
            role: KernelRole::SelfOf(owner),
            ..
        } if owner == id => {
            if let Some(previous) = link.self_kernel.replace(k) {
                let other = &elements[previous].name;
                problems.add(
                    &field.label,
                    format!("has two self-kernels, `{other}` and `{name}`"),
                );
            }
        }
        Kind::Kernel {
            role: KernelRole::SelfOf(owner),
            ..
        } => problems.add(
            &field.label,
            format!(
                "`inputs` lists `{name}`, which its name makes the self-kernel of field {owner}"
            ),
        ),
        Kind::Kernel {
            role: KernelRole::Coupling { target, .. },
            ..
        } => {
            listed_by.entry(k).or_default().push(id);
            if target != id {
                problems.add(
                    &field.label,
                    format!(
                        "`inputs` lists `{name}`, whose name says it couples into field {target}"
                    ),
                );
            }
        }
        Kind::Noise { amplitude } => link.noise.push(amplitude),
        Kind::Stimulus => {}
    }
}

/// Each kernel's own `inputs` and the field that lists it must agree with its name.
fn check_kernels(elements: &[Element], links: &Links, problems: &mut Problems) {
    let field_names: HashMap<&str, u32> = links
        .fields
        .iter()
        .map(|(&id, &j)| (elements[j].name.as_str(), id))
        .collect();
    for (j, e) in elements.iter().enumerate() {
        let Kind::Kernel { role, .. } = e.kind else {
            continue;
        };
        let (source, target) = match role {
            KernelRole::SelfOf(id) => (id, id),
            KernelRole::Coupling { source, target, .. } => (source, target),
        };
        let mut endpoints_exist = true;
        for (what, id) in [("from", source), ("into", target)] {
            if !links.fields.contains_key(&id) {
                problems.add(
                    &e.label,
                    format!("couples {what} field {id}, but there is no neural field `nf {id}`"),
                );
                endpoints_exist = false;
            }
        }
        let reads_source = matches!(e.inputs.as_slice(), [only] if field_names.get(only.as_str()) == Some(&source));
        if !reads_source {
            let got = &e.inputs;
            problems.add(
                &e.label,
                format!("`inputs` must be exactly [[\"nf {source}\", \"output\"]] as its name says, got {got:?}"),
            );
        }
        if !endpoints_exist {
            continue;
        }
        let target_label = &elements[links.fields[&target]].label;
        match role {
            KernelRole::SelfOf(id) => {
                if links.of_field.get(&id).and_then(|l| l.self_kernel) != Some(j) {
                    let message = format!("is not among the inputs of {target_label}, whose self-kernel it is named as");
                    problems.add(&e.label, message);
                }
            }
            KernelRole::Coupling { .. } => match links
                .listed_by
                .get(&j)
                .map(Vec::as_slice)
                .unwrap_or_default()
            {
                [] => problems.add(
                    &e.label,
                    format!("is not among the inputs of {target_label}, its target"),
                ),
                [_] => {}
                many => problems.add(
                    &e.label,
                    format!("is an input of several fields ({many:?}); a coupling has one target"),
                ),
            },
        }
    }
}
