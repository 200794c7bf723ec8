//! An architecture's fields after `neatfield simulate`, each named by its genome role: the
//! documented JSON, or a line per field with its bumps.

use controller::Architecture;
use serde_json::{json, Value};

use crate::genome::Interface;

/// The documented JSON: {"steps", "fields": [{"id", "u", "bumps"}]}.
pub fn fields_json(arch: &Architecture, steps: usize) -> Value {
    let fields: Vec<Value> = (0..arch.field_count())
        .map(|i| {
            json!({
                "id": arch.field_ids()[i],
                "u": arch.activation(i).iter().map(|&v| v as f64).collect::<Vec<f64>>(),
                "bumps": arch.bumps(i),
            })
        })
        .collect();
    json!({"steps": steps, "fields": fields})
}

/// The heading, then a line per field with its bumps (or its highest activation when it has
/// none), each ending in a newline.
pub fn fields_text(arch: &Architecture, interface: &Interface, steps: usize, seed: u64) -> String {
    let mut out = format!(
        "{steps} steps from rest, seed {seed}{}\n",
        if arch.settings().noise {
            ""
        } else {
            ", no noise"
        }
    );
    for i in 0..arch.field_count() {
        let id = arch.field_ids()[i];
        let role = interface.describe(id);
        let bumps = arch.bumps(i);
        let summary = if bumps.is_empty() {
            format!("no bump (max u {:.3})", arch.max_activation(i))
        } else {
            bumps
                .iter()
                .map(|b| {
                    format!(
                        "bump at {:.1} (amplitude {:.3}, width {:.0})",
                        b.centroid, b.amplitude, b.width
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        out.push_str(&format!("  nf{id} {role:<16} {summary}\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use controller::{ArchitectureSpec, DnfSettings, FieldSpec, KernelSpec, Stimulus};

    fn architecture() -> Architecture {
        let field = |id| FieldSpec {
            id,
            tau: 20.0,
            h: -5.0,
            beta: 5.0,
            kernel: KernelSpec::Gaussian {
                a: 4.0,
                sigma: 2.0,
                a_glob: -0.2,
            },
        };
        let spec = ArchitectureSpec {
            fields: vec![field(1), field(4)],
            couplings: vec![],
        };
        let settings = DnfSettings {
            noise: false,
            ..DnfSettings::default()
        };
        let mut arch = Architecture::new(&spec, settings, 0).expect("architecture");
        let stimulus = Stimulus {
            position: 30.0,
            amplitude: 8.0,
            sigma: 3.0,
        };
        arch.set_stimuli(0, &[stimulus]).expect("stimulus");
        arch.run(300);
        arch
    }

    #[test]
    fn a_stimulated_field_shows_its_bump_and_a_quiet_one_its_highest_activation() {
        let arch = architecture();
        let text = fields_text(&arch, &Interface::default(), 300, 2);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "300 steps from rest, seed 2, no noise");
        assert!(
            lines[1].starts_with("  nf1 input: small objects bump at 30."),
            "{text}"
        );
        assert!(
            lines[2].starts_with("  nf4 output: robot action no bump (max u -"),
            "{text}"
        );
        let json = fields_json(&arch, 300);
        assert_eq!(json["fields"][1]["id"], 4);
        assert_eq!(json["fields"][0]["bumps"].as_array().map(Vec::len), Some(1));
    }
}
