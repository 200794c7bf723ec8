//! Building the genome from soundly linked elements, with what the genome format has no place
//! for (noise strength, import warnings) recorded in `meta`.

use serde_json::{json, Map, Value};

use super::elements::{Element, Kind};
use super::links::Links;
use super::names::KernelRole;
use crate::genome::values::Problems;
use crate::genome::{CouplingGene, FieldGene, Genome};

/// The genome: fields sorted by id, couplings sorted by innovation, every coupling enabled.
pub(crate) fn genome(
    elements: &[Element],
    links: &Links,
    origin: &str,
    mut warnings: Vec<String>,
    problems: &mut Problems,
) -> Genome {
    let mut genome = Genome::default();
    for (&id, &j) in &links.fields {
        let e = &elements[j];
        let self_kernel = links
            .of_field
            .get(&id)
            .and_then(|l| l.self_kernel)
            .map(|k| &elements[k].kind);
        let (Kind::Field { tau, h, beta, .. }, Some(Kind::Kernel { spec, .. })) =
            (&e.kind, self_kernel)
        else {
            continue;
        };
        // The authors' files are of the packing task: the default interface.
        let Some(role) = genome.interface.role_for_id(id) else {
            problems.add(
                &e.label,
                format!(
                    "field id 0 is not allowed: {}, hidden fields start at {}",
                    genome.interface.ranges(),
                    genome.interface.first_hidden()
                ),
            );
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
    meta.extend(noise(elements, links, &mut warnings));
    if !warnings.is_empty() {
        meta.insert("import_warnings".into(), json!(warnings));
    }
    genome.extra.insert("meta".into(), Value::Object(meta));
    genome
}

/// The noise strength: `noise_amplitude` when every field agrees, else `noise_amplitudes` by
/// field id, with a warning (neatfield uses one strength for every field).
fn noise(elements: &[Element], links: &Links, warnings: &mut Vec<String>) -> Map<String, Value> {
    let mut meta = Map::new();
    let mut per_field = Map::new();
    for (id, link) in &links.of_field {
        match link.noise.as_slice() {
            [] => warnings.push(format!(
                "nf {id} has no noise input; neatfield adds noise to every field"
            )),
            [q] => {
                per_field.insert(id.to_string(), json!(q));
            }
            [q, ..] => {
                let n = link.noise.len();
                warnings.push(format!(
                    "nf {id} has {n} noise inputs; only the first is recorded"
                ));
                per_field.insert(id.to_string(), json!(q));
            }
        }
    }
    match per_field.values().next().cloned() {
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
    let listed: usize = links.of_field.values().map(|l| l.noise.len()).sum();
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
