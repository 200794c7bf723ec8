//! Reading the elements of a dnf-composer file one by one, before they are linked up.

use controller::{DnfSettings, KernelSpec};
use serde_json::Value;

use super::names::{self, KernelKind, KernelRole};
use crate::genome::values::{describe, Object, Problems, Sign};

/// One element of the file, as far as the import needs it.
#[derive(Debug)]
pub(crate) struct Element {
    /// Names the element in messages: "elements[3] (`gk 3`)".
    pub(crate) label: String,
    /// The element's `uniqueName`.
    pub(crate) name: String,
    /// Names of the elements it takes as input, in file order.
    pub(crate) inputs: Vec<String>,
    pub(crate) kind: Kind,
}

/// What an element is.
#[derive(Debug)]
pub(crate) enum Kind {
    /// A neural field; its self-kernel and noise are other elements.
    Field {
        id: u32,
        tau: f64,
        h: f64,
        beta: f64,
    },
    /// A gauss or mexican hat kernel, self-interaction or coupling.
    Kernel { role: KernelRole, spec: KernelSpec },
    /// Gaussian white noise added to a field.
    Noise { amplitude: f64 },
    /// A stimulus: the scenario supplies stimuli, so it is not imported.
    Stimulus,
}

const COMMON_KEYS: [&str; 5] = ["label", "uniqueName", "inputs", "x_max", "d_x"];
const FIELD_KEYS: [&str; 3] = ["tau", "restingLevel", "activationFunction"];
const GAUSS_KEYS: [&str; 5] = [
    "amplitude",
    "width",
    "amplitudeGlobal",
    "circular",
    "normalized",
];
const MEXICAN_HAT_KEYS: [&str; 7] = [
    "amplitudeExc",
    "widthExc",
    "amplitudeInh",
    "widthInh",
    "amplitudeGlobal",
    "circular",
    "normalized",
];
const NOISE_KEYS: [&str; 1] = ["amplitude"];
const ACTIVATION_KEYS: [&str; 3] = ["type", "steepness", "x_shift"];

/// Reads element `index`; problems go to `problems`, things merely ignored to `warnings`.
pub(crate) fn read(
    index: usize,
    value: &Value,
    problems: &mut Problems,
    warnings: &mut Vec<String>,
) -> Option<Element> {
    let Some(map) = value.as_object() else {
        problems.add(
            &format!("elements[{index}]"),
            format!("must be an object, got {}", describe(value)),
        );
        return None;
    };
    let name = map.get("uniqueName").and_then(Value::as_str);
    let label = match name {
        Some(n) => format!("elements[{index}] (`{n}`)"),
        None => format!("elements[{index}]"),
    };
    let obj = Object {
        owner: &label,
        prefix: "",
        map,
    };
    let name = obj.string("uniqueName", problems)?.to_string();
    let kind_name = kind_name(&obj, problems)?;
    let inputs = inputs(&obj, problems);
    let kind = match kind_name {
        "neural field" => {
            warn_unknown(&obj, &FIELD_KEYS, warnings);
            check_grid(&obj, problems);
            field(&obj, &name, problems)
        }
        "gauss kernel" | "mexican hat kernel" => {
            let kernel_kind = if kind_name == "gauss kernel" {
                KernelKind::Gauss
            } else {
                KernelKind::MexicanHat
            };
            let keys: &[&str] = if kernel_kind == KernelKind::Gauss {
                &GAUSS_KEYS
            } else {
                &MEXICAN_HAT_KEYS
            };
            warn_unknown(&obj, keys, warnings);
            check_grid(&obj, problems);
            kernel(&obj, &name, kernel_kind, problems)
        }
        "normal noise" => {
            warn_unknown(&obj, &NOISE_KEYS, warnings);
            check_grid(&obj, problems);
            obj.number("amplitude", Sign::Any, problems)
                .map(|amplitude| Kind::Noise { amplitude })
        }
        "gauss stimulus" => {
            warnings.push(format!(
                "{label}: stimuli are not part of a genome (the scenario supplies them); ignored"
            ));
            Some(Kind::Stimulus)
        }
        other => {
            problems.add(
                &label,
                format!("element kind `{other}` is not supported (neatfield imports neural field, gauss kernel, mexican hat kernel and normal noise, and ignores gauss stimulus)"),
            );
            None
        }
    }?;
    Some(Element {
        label,
        name,
        inputs,
        kind,
    })
}

/// The kind's name from `label`, which the composer writes as `[number, name]`.
fn kind_name<'a>(obj: &Object<'a>, problems: &mut Problems) -> Option<&'a str> {
    let value = obj.get("label", problems)?;
    let name = value
        .as_array()
        .and_then(|a| a.get(1))
        .and_then(Value::as_str);
    if name.is_none() {
        problems.add(
            obj.owner,
            format!(
                "`label` must be [number, kind name], got {}",
                describe(value)
            ),
        );
    }
    name
}

/// Names listed in `inputs` (`null` or absent: none). Each entry is `[name, "output"]`.
fn inputs(obj: &Object<'_>, problems: &mut Problems) -> Vec<String> {
    let items = match obj.map.get("inputs") {
        None | Some(Value::Null) => return Vec::new(),
        Some(Value::Array(items)) => items,
        Some(other) => {
            problems.add(
                obj.owner,
                format!("`inputs` must be an array or null, got {}", describe(other)),
            );
            return Vec::new();
        }
    };
    let mut names = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let pair = item
            .as_array()
            .map(|a| a.iter().map(Value::as_str).collect::<Vec<_>>());
        match pair.as_deref() {
            Some([Some(name), Some("output")]) => names.push((*name).to_string()),
            Some([Some(name), Some(component)]) => problems.add(
                obj.owner,
                format!("`inputs[{i}]` takes component `{component}` of `{name}`; only `output` is supported"),
            ),
            _ => problems.add(obj.owner, format!("`inputs[{i}]` must be [name, \"output\"], got {}", describe(item))),
        }
    }
    names
}

/// Kernel widths and offsets are in samples: a file for another grid would mean another network.
fn check_grid(obj: &Object<'_>, problems: &mut Problems) {
    let reference = DnfSettings::default();
    for (key, expected) in [("x_max", reference.size as f64), ("d_x", reference.dx)] {
        if let Some(value) = obj.number(key, Sign::Positive, problems) {
            if value != expected {
                problems.add(
                    obj.owner,
                    format!(
                        "`{key}` is {value}, but neatfield's fields have {} samples of width {} (x_max {}, d_x {})",
                        reference.size, reference.dx, reference.size, reference.dx
                    ),
                );
            }
        }
    }
}

fn warn_unknown(obj: &Object<'_>, keys: &[&str], warnings: &mut Vec<String>) {
    for key in obj
        .map
        .keys()
        .filter(|k| !keys.contains(&k.as_str()) && !COMMON_KEYS.contains(&k.as_str()))
    {
        warnings.push(format!("{}: unknown key `{key}` ignored", obj.owner));
    }
}

fn field(obj: &Object<'_>, name: &str, problems: &mut Problems) -> Option<Kind> {
    let id = names::field_id(name);
    if id.is_none() {
        problems.add(
            obj.owner,
            format!("cannot read the field name `{name}`: expected `nf K` for field K"),
        );
    }
    let tau = obj.number("tau", Sign::Positive, problems);
    let h = obj.number("restingLevel", Sign::Any, problems);
    let beta = obj.object("activationFunction", problems).and_then(|map| {
        let f = Object { owner: obj.owner, prefix: "activationFunction.", map };
        for key in map.keys().filter(|k| !ACTIVATION_KEYS.contains(&k.as_str())) {
            problems.add(obj.owner, format!("unknown key `activationFunction.{key}`"));
        }
        let kind = f.string("type", problems);
        if let Some(kind) = kind.filter(|k| *k != "sigmoid") {
            problems.add(obj.owner, format!("`activationFunction.type` is `{kind}`; neatfield fields use a sigmoid"));
        }
        let shift = f.number("x_shift", Sign::Any, problems);
        if let Some(shift) = shift.filter(|s| *s != 0.0) {
            problems.add(
                obj.owner,
                format!("`activationFunction.x_shift` is {shift}; neatfield's genome has no per-field shift (it must be 0)"),
            );
        }
        let steepness = f.number("steepness", Sign::Positive, problems);
        match (kind, shift) {
            (Some("sigmoid"), Some(0.0)) => steepness,
            _ => None,
        }
    });
    Some(Kind::Field {
        id: id?,
        tau: tau?,
        h: h?,
        beta: beta?,
    })
}

fn kernel(obj: &Object<'_>, name: &str, kind: KernelKind, problems: &mut Problems) -> Option<Kind> {
    let role = names::kernel_role(name, kind)
        .map_err(|message| problems.add(obj.owner, message))
        .ok();
    // The phenotype we simulate assumes circular, normalised kernels; others would behave differently.
    let mut assumptions_hold = true;
    for (key, meaning) in [
        ("circular", "circular (periodic)"),
        ("normalized", "normalised"),
    ] {
        if let Some(false) = obj.boolean(key, problems) {
            problems.add(
                obj.owner,
                format!("`{key}` is false; neatfield implements {meaning} kernels only"),
            );
            assumptions_hold = false;
        }
    }
    let n = |key: &str, problems: &mut Problems| {
        let sign = if key.starts_with("width") {
            Sign::Positive
        } else {
            Sign::Any
        };
        obj.number(key, sign, problems)
    };
    let spec = match kind {
        KernelKind::Gauss => {
            let (a, sigma, a_glob) = (
                n("amplitude", problems),
                n("width", problems),
                n("amplitudeGlobal", problems),
            );
            KernelSpec::Gaussian {
                a: a?,
                sigma: sigma?,
                a_glob: a_glob?,
            }
        }
        KernelKind::MexicanHat => {
            let a_exc = n("amplitudeExc", problems);
            let sigma_exc = n("widthExc", problems);
            let a_inh = n("amplitudeInh", problems);
            let sigma_inh = n("widthInh", problems);
            let a_glob = n("amplitudeGlobal", problems);
            KernelSpec::MexicanHat {
                a_exc: a_exc?,
                sigma_exc: sigma_exc?,
                a_inh: a_inh?,
                sigma_inh: sigma_inh?,
                a_glob: a_glob?,
            }
        }
    };
    assumptions_hold.then_some(Kind::Kernel { role: role?, spec })
}
