//! Turning a parsed JSON value into a genome, checking everything and reporting every problem.

use controller::KernelSpec;
use serde_json::{Map, Value};

use crate::genome::validate::{
    check_topology, coupling_label, field_label, sign_of, too_many, CouplingView, FieldView,
    INTERFACE_KEY, MAX_COUPLINGS, MAX_FIELDS, RESERVED_KEYS,
};
use crate::genome::values::{describe, integer_value, report_non_finite, Object, Problems};
use crate::genome::{CouplingGene, FieldGene, Genome, Interface, Role};

const FIELD_KEYS: [&str; 6] = ["id", "role", "tau", "h", "beta", "kernel"];
const COUPLING_KEYS: [&str; 5] = ["innovation", "source", "target", "enabled", "kernel"];
const GAUSSIAN_KEYS: [&str; 4] = ["type", "a", "sigma", "a_glob"];
const MEXICAN_HAT_KEYS: [&str; 6] = ["type", "a_exc", "sigma_exc", "a_inh", "sigma_inh", "a_glob"];

/// Reads a genome from `value`, or returns every problem found.
pub(crate) fn genome_from_value(value: &Value) -> Result<Genome, Vec<String>> {
    let mut problems = Problems::default();
    let Some(top) = value.as_object() else {
        let got = describe(value);
        problems.add(
            "",
            format!("the top level must be an object with `fields` and `couplings`, got {got}"),
        );
        return Err(problems.into_vec());
    };
    let root = Object {
        owner: "",
        prefix: "",
        map: top,
    };
    let field_items = array(&root, "fields", &mut problems);
    let coupling_items = array(&root, "couplings", &mut problems);
    // Refused before any gene is read: a huge file would otherwise give a message per gene.
    let over = [
        ("fields", field_items.len(), MAX_FIELDS),
        ("couplings", coupling_items.len(), MAX_COUPLINGS),
    ];
    if over.iter().any(|(_, count, max)| count > max) {
        for (key, count, max) in over.into_iter().filter(|(_, count, max)| count > max) {
            problems.add("", too_many(key, count, max));
        }
        return Err(problems.into_vec());
    }

    let (field_views, fields): (Vec<FieldView>, Vec<Option<FieldGene>>) = field_items
        .iter()
        .enumerate()
        .map(|(i, v)| read_field(i, v, &mut problems))
        .unzip();
    let (coupling_views, couplings): (Vec<CouplingView>, Vec<Option<CouplingGene>>) =
        coupling_items
            .iter()
            .enumerate()
            .map(|(i, v)| read_coupling(i, v, &mut problems))
            .unzip();
    let interface = match top.get(INTERFACE_KEY) {
        None => Interface::default(),
        Some(value) => match serde_json::from_value::<Interface>(value.clone()) {
            Ok(interface) => interface,
            Err(e) => {
                problems.add("", format!("`{INTERFACE_KEY}` is not an interface: {e}"));
                Interface::default()
            }
        },
    };
    let mut extra = Map::new();
    for (key, value) in top
        .iter()
        .filter(|(k, _)| !RESERVED_KEYS.contains(&k.as_str()))
    {
        report_non_finite("", key, value, &mut problems);
        extra.insert(key.clone(), value.clone());
    }
    check_topology(&interface, &field_views, &coupling_views, &mut problems);
    if !problems.is_empty() {
        return Err(problems.into_vec());
    }
    // With no problem reported every gene was read; `None` here would be a bug of this reader.
    match (
        fields.into_iter().collect(),
        couplings.into_iter().collect(),
    ) {
        (Some(fields), Some(couplings)) => Ok(Genome {
            fields,
            couplings,
            interface,
            extra,
        }),
        _ => Err(vec![
            "internal error: a gene was not read although no problem was reported".into(),
        ]),
    }
}

/// The array at `key` of the top level (empty, with a problem, if it is missing or not an array).
fn array<'a>(root: &Object<'a>, key: &str, problems: &mut Problems) -> &'a [Value] {
    match root.get(key, problems) {
        Some(Value::Array(items)) => items,
        Some(other) => {
            problems.add(
                "",
                format!("`{key}` must be an array, got {}", describe(other)),
            );
            &[]
        }
        None => &[],
    }
}

fn read_field(
    index: usize,
    value: &Value,
    problems: &mut Problems,
) -> (FieldView, Option<FieldGene>) {
    let Some(map) = value.as_object() else {
        let label = field_label(index, None);
        problems.add(
            &label,
            format!("must be an object, got {}", describe(value)),
        );
        return (
            FieldView {
                label,
                id: None,
                role: None,
            },
            None,
        );
    };
    // The id comes first so that every later message can name the field by it.
    let id = read_id(&field_label(index, None), map, "id", problems);
    let label = field_label(index, id);
    let obj = Object {
        owner: &label,
        prefix: "",
        map,
    };
    obj.reject_unknown(&FIELD_KEYS, "a field", problems);
    let role = obj.string("role", problems).and_then(|name| {
        let role = Role::parse(name);
        if role.is_none() {
            problems.add(
                &label,
                format!("unknown role `{name}` (expected `input`, `output` or `hidden`)"),
            );
        }
        role
    });
    let tau = obj.number("tau", sign_of("tau"), problems);
    let h = obj.number("h", sign_of("h"), problems);
    let beta = obj.number("beta", sign_of("beta"), problems);
    let kernel = obj
        .object("kernel", problems)
        .and_then(|k| read_kernel(&label, k, problems));
    let gene = match (id, role, tau, h, beta, kernel) {
        (Some(id), Some(role), Some(tau), Some(h), Some(beta), Some(kernel)) => Some(FieldGene {
            id,
            role,
            tau,
            h,
            beta,
            kernel,
        }),
        _ => None,
    };
    (FieldView { label, id, role }, gene)
}

fn read_coupling(
    index: usize,
    value: &Value,
    problems: &mut Problems,
) -> (CouplingView, Option<CouplingGene>) {
    let Some(map) = value.as_object() else {
        let label = coupling_label(index, None);
        problems.add(
            &label,
            format!("must be an object, got {}", describe(value)),
        );
        return (
            CouplingView {
                label,
                innovation: None,
                source: None,
                target: None,
            },
            None,
        );
    };
    let innovation = {
        let unnamed = coupling_label(index, None);
        let obj = Object {
            owner: &unnamed,
            prefix: "",
            map,
        };
        obj.integer("innovation", u64::MAX, problems)
    };
    let label = coupling_label(index, innovation);
    let obj = Object {
        owner: &label,
        prefix: "",
        map,
    };
    obj.reject_unknown(&COUPLING_KEYS, "a coupling", problems);
    let source = read_id(&label, map, "source", problems);
    let target = read_id(&label, map, "target", problems);
    let enabled = obj.boolean("enabled", problems);
    let kernel = obj
        .object("kernel", problems)
        .and_then(|k| read_kernel(&label, k, problems));
    let gene = match (innovation, source, target, enabled, kernel) {
        (Some(innovation), Some(source), Some(target), Some(enabled), Some(kernel)) => {
            Some(CouplingGene {
                innovation,
                source,
                target,
                enabled,
                kernel,
            })
        }
        _ => None,
    };
    (
        CouplingView {
            label: label.clone(),
            innovation,
            source,
            target,
        },
        gene,
    )
}

/// A field id (u32) at `key`.
fn read_id(
    owner: &str,
    map: &Map<String, Value>,
    key: &str,
    problems: &mut Problems,
) -> Option<u32> {
    let Some(value) = map.get(key) else {
        problems.add(owner, format!("missing key `{key}`"));
        return None;
    };
    integer_value(owner, key, value, u64::from(u32::MAX), problems)
        .and_then(|n| u32::try_from(n).ok())
}

fn read_kernel(
    owner: &str,
    map: &Map<String, Value>,
    problems: &mut Problems,
) -> Option<KernelSpec> {
    let obj = Object {
        owner,
        prefix: "kernel.",
        map,
    };
    let kind = obj.string("type", problems)?;
    let number = |key: &str, problems: &mut Problems| obj.number(key, sign_of(key), problems);
    match kind {
        "gaussian" => {
            obj.reject_unknown(&GAUSSIAN_KEYS, "a gaussian kernel", problems);
            let (a, sigma, a_glob) = (
                number("a", problems),
                number("sigma", problems),
                number("a_glob", problems),
            );
            Some(KernelSpec::Gaussian {
                a: a?,
                sigma: sigma?,
                a_glob: a_glob?,
            })
        }
        "mexican_hat" => {
            obj.reject_unknown(&MEXICAN_HAT_KEYS, "a mexican_hat kernel", problems);
            let a_exc = number("a_exc", problems);
            let sigma_exc = number("sigma_exc", problems);
            let a_inh = number("a_inh", problems);
            let sigma_inh = number("sigma_inh", problems);
            let a_glob = number("a_glob", problems);
            Some(KernelSpec::MexicanHat {
                a_exc: a_exc?,
                sigma_exc: sigma_exc?,
                a_inh: a_inh?,
                sigma_inh: sigma_inh?,
                a_glob: a_glob?,
            })
        }
        other => {
            problems.add(owner, format!("unknown kernel type `{other}` in `kernel.type` (expected `gaussian` or `mexican_hat`)"));
            None
        }
    }
}
