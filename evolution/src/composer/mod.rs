//! Import of dnf-composer files, the JSON the authors' tools wrote for an architecture: an array
//! of elements (neural fields, their kernels and noise) linked by their `inputs`.
//!
//! The import checks that names, `inputs` and the field listing each kernel all tell the same
//! story, and that the file assumes what neatfield simulates (circular normalised kernels,
//! sigmoid outputs without shift, 60 samples of width 1); anything else is rejected, since an
//! approximate import would silently be another network. Noise strength is a setting of the
//! experiment, not of a genome: it is recorded in `meta`. Warnings (ignored stimuli, unknown
//! keys, uneven noise) are recorded in `meta.import_warnings`.

mod elements;
mod names;

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;

use serde_json::{json, Map, Value};

use crate::error::ComposerError;
use crate::genome::{CouplingGene, FieldGene, Genome};
use crate::ids;
use crate::json_read::{describe, Problems};
use crate::json_text;
use elements::{Element, Kind};
use names::KernelRole;

/// Imports the dnf-composer text `text`; `origin` names it in errors and in `meta.imported_from`.
///
/// Fields come out sorted by id, couplings sorted by innovation, all couplings enabled.
pub fn import_composer(text: &str, origin: &str) -> Result<Genome, ComposerError> {
    let invalid = |problems| ComposerError::Invalid {
        origin: origin.to_string(),
        problems,
    };
    let value = json_text::parse(text).map_err(|p| invalid(vec![p]))?;
    import(&value, origin).map_err(invalid)
}

/// Reads and imports the dnf-composer file at `path`.
pub fn import_composer_file(path: impl AsRef<Path>) -> Result<Genome, ComposerError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|error| ComposerError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    let origin = path.display().to_string();
    match String::from_utf8(bytes) {
        Ok(text) => import_composer(&text, &origin),
        Err(e) => Err(ComposerError::Invalid {
            origin,
            problems: vec![format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            )],
        }),
    }
}

/// What the links of one field turned out to be.
#[derive(Debug, Default)]
struct FieldLinks {
    self_kernel: Option<usize>,
    noise: Vec<f64>,
    /// An input could not be read, so a missing self-kernel may be that input.
    unreadable_input: bool,
}

fn import(value: &Value, origin: &str) -> Result<Genome, Vec<String>> {
    let mut problems = Problems::default();
    let Some(items) = value.as_array() else {
        problems.add(
            "",
            format!(
                "the top level must be an array of elements, got {}",
                describe(value)
            ),
        );
        return Err(problems.into_vec());
    };
    let mut warnings = Vec::new();
    let all_names = unique_names(items, &mut problems);
    let elements: Vec<Element> = items
        .iter()
        .enumerate()
        .filter_map(|(i, v)| elements::read(i, v, &mut problems, &mut warnings))
        .collect();
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (j, e) in elements.iter().enumerate() {
        by_name.entry(e.name.as_str()).or_insert(j);
    }

    let mut fields: BTreeMap<u32, usize> = BTreeMap::new();
    for (j, e) in elements.iter().enumerate() {
        if let Kind::Field { id, .. } = e.kind {
            if let Some(&first) = fields.get(&id) {
                problems.add(
                    &e.label,
                    format!(
                        "a second neural field with id {id} (after {})",
                        elements[first].label
                    ),
                );
            } else {
                fields.insert(id, j);
            }
        }
    }

    let mut links: BTreeMap<u32, FieldLinks> = BTreeMap::new();
    let mut listed_by: HashMap<usize, Vec<u32>> = HashMap::new();
    for (&id, &j) in &fields {
        let field = &elements[j];
        let link = links.entry(id).or_default();
        for name in &field.inputs {
            let Some(&k) = by_name.get(name.as_str()) else {
                if all_names.contains(name.as_str()) {
                    link.unreadable_input = true;
                } else {
                    problems.add(
                        &field.label,
                        format!("`inputs` lists `{name}`, but no element has that name"),
                    );
                }
                continue;
            };
            let input = &elements[k];
            match input.kind {
                Kind::Field { .. } => problems.add(
                    &field.label,
                    format!("`inputs` lists the neural field `{name}` directly; fields couple through kernels"),
                ),
                Kind::Kernel { role: KernelRole::SelfOf(owner), .. } if owner == id => {
                    if let Some(previous) = link.self_kernel.replace(k) {
                        let other = &elements[previous].name;
                        problems.add(&field.label, format!("has two self-kernels, `{other}` and `{name}`"));
                    }
                }
                Kind::Kernel { role: KernelRole::SelfOf(owner), .. } => problems.add(
                    &field.label,
                    format!("`inputs` lists `{name}`, which its name makes the self-kernel of field {owner}"),
                ),
                Kind::Kernel { role: KernelRole::Coupling { target, .. }, .. } => {
                    listed_by.entry(k).or_default().push(id);
                    if target != id {
                        problems.add(
                            &field.label,
                            format!("`inputs` lists `{name}`, whose name says it couples into field {target}"),
                        );
                    }
                }
                Kind::Noise { amplitude } => link.noise.push(amplitude),
                Kind::Stimulus => {}
            }
        }
    }

    let field_names: HashMap<&str, u32> = fields
        .iter()
        .map(|(&id, &j)| (elements[j].name.as_str(), id))
        .collect();
    check_kernels(
        &elements,
        &fields,
        &field_names,
        &links,
        &listed_by,
        &mut problems,
    );
    for (id, link) in &links {
        if link.self_kernel.is_none() && !link.unreadable_input {
            let field = &elements[fields[id]];
            problems.add(
                &field.label,
                format!("has no self-kernel (expected `gk {id}` or `mhk {id}` among its inputs)"),
            );
        }
    }
    let noise_meta = noise_meta(&elements, &links, &mut warnings);
    if !problems.is_empty() {
        return Err(problems.into_vec());
    }

    let genome = assemble(
        &elements,
        &fields,
        &links,
        origin,
        noise_meta,
        warnings,
        &mut problems,
    );
    if !problems.is_empty() {
        return Err(problems.into_vec());
    }
    genome.validate().map_err(|found| {
        found
            .into_iter()
            .map(|p| format!("imported genome: {p}"))
            .collect::<Vec<_>>()
    })?;
    Ok(genome)
}

/// Every `uniqueName` in the file (readable element or not), reporting duplicates.
fn unique_names<'a>(items: &'a [Value], problems: &mut Problems) -> HashSet<&'a str> {
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, item) in items.iter().enumerate() {
        if let Some(name) = item.get("uniqueName").and_then(Value::as_str) {
            if let Some(&f) = first.get(name) {
                problems.add(
                    &format!("elements[{i}] (`{name}`)"),
                    format!("duplicate uniqueName (elements[{f}] has it too)"),
                );
            } else {
                first.insert(name, i);
            }
        }
    }
    first.into_keys().collect()
}

/// Each kernel's own `inputs` and the field that lists it must agree with its name.
fn check_kernels(
    elements: &[Element],
    fields: &BTreeMap<u32, usize>,
    field_names: &HashMap<&str, u32>,
    links: &BTreeMap<u32, FieldLinks>,
    listed_by: &HashMap<usize, Vec<u32>>,
    problems: &mut Problems,
) {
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
            if !fields.contains_key(&id) {
                problems.add(
                    &e.label,
                    format!("couples {what} field {id}, but there is no neural field `nf {id}`"),
                );
                endpoints_exist = false;
            }
        }
        let reads_source = matches!(e.inputs.as_slice(), [only] if field_names.get(only.as_str()) == Some(&source));
        if !reads_source {
            problems.add(
                &e.label,
                format!("`inputs` must be exactly [[\"nf {source}\", \"output\"]] as its name says, got {:?}", e.inputs),
            );
        }
        if !endpoints_exist {
            continue;
        }
        let target_label = &elements[fields[&target]].label;
        match role {
            KernelRole::SelfOf(id) => {
                if links.get(&id).and_then(|l| l.self_kernel) != Some(j) {
                    problems.add(&e.label, format!("is not among the inputs of {target_label}, whose self-kernel it is named as"));
                }
            }
            KernelRole::Coupling { .. } => {
                match listed_by.get(&j).map(Vec::as_slice).unwrap_or_default() {
                    [] => problems.add(
                        &e.label,
                        format!("is not among the inputs of {target_label}, its target"),
                    ),
                    [_] => {}
                    many => problems.add(
                        &e.label,
                        format!(
                            "is an input of several fields ({many:?}); a coupling has one target"
                        ),
                    ),
                }
            }
        }
    }
}

/// The noise strength for `meta`, warning where fields disagree or lack noise.
fn noise_meta(
    elements: &[Element],
    links: &BTreeMap<u32, FieldLinks>,
    warnings: &mut Vec<String>,
) -> Map<String, Value> {
    let mut meta = Map::new();
    let mut per_field = Map::new();
    for (id, link) in links {
        match link.noise.as_slice() {
            [] => warnings.push(format!(
                "nf {id} has no noise input; neatfield adds noise to every field"
            )),
            [q] => {
                per_field.insert(id.to_string(), json!(q));
            }
            many => {
                warnings.push(format!(
                    "nf {id} has {} noise inputs; only the first is recorded",
                    many.len()
                ));
                per_field.insert(id.to_string(), json!(many[0]));
            }
        }
    }
    let first = per_field.values().next().cloned();
    match first {
        Some(q) if per_field.values().all(|v| *v == q) => {
            meta.insert("noise_amplitude".into(), q);
        }
        Some(_) => {
            warnings.push(
                "noise amplitudes differ between fields; neatfield uses one noise strength for all"
                    .into(),
            );
            meta.insert("noise_amplitudes".into(), Value::Object(per_field));
        }
        None => warnings.push("no field has a noise input; noise strength not recorded".into()),
    }
    let listed: usize = links.values().map(|l| l.noise.len()).sum();
    let noise_elements = elements
        .iter()
        .filter(|e| matches!(e.kind, Kind::Noise { .. }))
        .count();
    if listed < noise_elements {
        warnings.push(format!(
            "{} noise element(s) feed no field; ignored",
            noise_elements - listed
        ));
    }
    meta
}

/// The genome, once every link is known to be sound.
fn assemble(
    elements: &[Element],
    fields: &BTreeMap<u32, usize>,
    links: &BTreeMap<u32, FieldLinks>,
    origin: &str,
    noise: Map<String, Value>,
    warnings: Vec<String>,
    problems: &mut Problems,
) -> Genome {
    let mut genome = Genome::default();
    for (&id, &j) in fields {
        let e = &elements[j];
        let self_kernel = links
            .get(&id)
            .and_then(|l| l.self_kernel)
            .map(|k| &elements[k].kind);
        let (Kind::Field { tau, h, beta, .. }, Some(Kind::Kernel { spec, .. })) =
            (&e.kind, self_kernel)
        else {
            continue;
        };
        let Some(role) = ids::role_for_id(id) else {
            problems.add(&e.label, "field id 0 is not allowed: inputs are 1-3, the output is 4, hidden fields start at 5");
            continue;
        };
        genome.fields.push(FieldGene {
            id,
            role,
            tau: *tau,
            h: *h,
            beta: *beta,
            kernel: *spec,
        });
    }
    for e in elements {
        if let Kind::Kernel {
            role:
                KernelRole::Coupling {
                    source,
                    target,
                    innovation,
                },
            spec,
        } = e.kind
        {
            genome.couplings.push(CouplingGene {
                innovation,
                source,
                target,
                enabled: true,
                kernel: spec,
            });
        }
    }
    genome.couplings.sort_by_key(|c| c.innovation);
    let mut meta = Map::new();
    meta.insert("imported_from".into(), json!(origin));
    meta.insert("format".into(), json!("dnf-composer"));
    meta.extend(noise);
    if !warnings.is_empty() {
        meta.insert("import_warnings".into(), json!(warnings));
    }
    genome.extra.insert("meta".into(), Value::Object(meta));
    genome
}
