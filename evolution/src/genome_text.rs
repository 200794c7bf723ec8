//! A genome as `neatfield inspect` shows it: a table of its fields and couplings, columns as
//! wide as their widest entry, or Graphviz DOT of its architecture.

use std::fmt::Write;

use controller::KernelSpec;

use crate::genome::Genome;

fn kernel_text(k: &KernelSpec) -> String {
    k.parameters()
        .iter()
        .map(|(n, v)| format!("{n} {v:.4}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Graphviz DOT of the genome's architecture: fields as nodes, couplings as edges (disabled
/// ones dashed, inhibitory ones red).
pub fn dot(genome: &Genome) -> String {
    let mut out =
        String::from("digraph architecture {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n");
    for f in &genome.fields {
        let _ = writeln!(
            out,
            "  nf{} [label=\"nf{}\\n{} ({})\\n{}\"];",
            f.id,
            f.id,
            f.role.as_str(),
            genome.interface.describe(f.id),
            f.kernel.kind()
        );
    }
    for c in &genome.couplings {
        let inhibitory = c.kernel.amplitude() < 0.0;
        let sign = if inhibitory { "-" } else { "+" };
        let style = if c.enabled { "solid" } else { "dashed" };
        let color = if inhibitory { "red" } else { "black" };
        let _ = writeln!(
            out,
            "  nf{} -> nf{} [label=\"{} {sign}\", style={style}, color={color}];",
            c.source, c.target, c.innovation
        );
    }
    out.push_str("}\n");
    out
}

/// The genome's topology and parameters: a heading, a row per field, a row per coupling, each
/// line ending in a newline.
pub fn table(genome: &Genome) -> String {
    let mut out = format!(
        "{} fields ({} hidden), {} couplings ({} enabled)\n",
        genome.fields.len(),
        genome.hidden_count(),
        genome.couplings.len(),
        genome.enabled_count()
    );
    // Columns as wide as their widest entry, so every row lines up whatever the ids.
    let names: Vec<String> = genome
        .fields
        .iter()
        .map(|f| format!("nf{}", f.id))
        .collect();
    let roles: Vec<String> = genome
        .fields
        .iter()
        .map(|f| genome.interface.describe(f.id))
        .collect();
    let name_w = names.iter().map(String::len).max().unwrap_or(0);
    let role_w = roles.iter().map(|r| r.len()).max().unwrap_or(0);
    let kinds = |k: &KernelSpec| k.kind().len();
    let kind_w = genome
        .fields
        .iter()
        .map(|f| kinds(&f.kernel))
        .chain(genome.couplings.iter().map(|c| kinds(&c.kernel)))
        .max()
        .unwrap_or(0);
    for ((f, name), role) in genome.fields.iter().zip(&names).zip(&roles) {
        let _ = writeln!(
            out,
            "  {name:<name_w$}  {role:<role_w$}  tau {:>8.4}  h {:>8.4}  beta {:>5.2}  {:<kind_w$}  {}",
            f.tau,
            f.h,
            f.beta,
            f.kernel.kind(),
            kernel_text(&f.kernel)
        );
    }
    let ends: Vec<(String, String, String)> = genome
        .couplings
        .iter()
        .map(|c| {
            (
                format!("#{}", c.innovation),
                format!("nf{}", c.source),
                format!("nf{}", c.target),
            )
        })
        .collect();
    let w = |f: fn(&(String, String, String)) -> usize| ends.iter().map(f).max().unwrap_or(0);
    let (inn_w, src_w, dst_w) = (w(|e| e.0.len()), w(|e| e.1.len()), w(|e| e.2.len()));
    for (c, (innovation, source, target)) in genome.couplings.iter().zip(&ends) {
        let _ = writeln!(
            out,
            "  {innovation:<inn_w$}  {source:>src_w$} -> {target:<dst_w$}  {:<8}  {:<kind_w$}  {}",
            if c.enabled { "enabled" } else { "disabled" },
            c.kernel.kind(),
            kernel_text(&c.kernel)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const GENOME: &str = r#"{
      "fields": [
        {"id": 1, "role": "input", "tau": 20, "h": -5, "beta": 5,
         "kernel": {"type": "gaussian", "a": 4, "sigma": 2, "a_glob": -0.2}},
        {"id": 2, "role": "input", "tau": 20, "h": -5, "beta": 5,
         "kernel": {"type": "gaussian", "a": 4, "sigma": 2, "a_glob": -0.2}},
        {"id": 3, "role": "input", "tau": 20, "h": -5, "beta": 5,
         "kernel": {"type": "gaussian", "a": 4, "sigma": 2, "a_glob": -0.2}},
        {"id": 4, "role": "output", "tau": 20, "h": -5, "beta": 5,
         "kernel": {"type": "gaussian", "a": 4, "sigma": 2, "a_glob": -0.2}}
      ],
      "couplings": [
        {"innovation": 1, "source": 1, "target": 4, "enabled": true,
         "kernel": {"type": "gaussian", "a": 3, "sigma": 2, "a_glob": 0}},
        {"innovation": 12, "source": 2, "target": 4, "enabled": false,
         "kernel": {"type": "gaussian", "a": -3, "sigma": 2, "a_glob": 0}}
      ]
    }"#;

    fn genome() -> Genome {
        Genome::from_json_str(GENOME, "test").expect("genome")
    }

    #[test]
    fn dot_dashes_disabled_couplings_and_colours_inhibitory_ones() {
        let dot = dot(&genome());
        assert!(dot.starts_with("digraph architecture {\n"));
        assert!(dot.contains("  nf1 -> nf4 [label=\"1 +\", style=solid, color=black];\n"));
        assert!(dot.contains("  nf2 -> nf4 [label=\"12 -\", style=dashed, color=red];\n"));
        assert!(dot.ends_with("}\n"));
    }

    #[test]
    fn the_table_lines_up_its_columns() {
        let table = table(&genome());
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[0], "4 fields (0 hidden), 2 couplings (1 enabled)");
        assert_eq!(lines.len(), 1 + 4 + 2);
        assert!(
            lines[5].starts_with("  #1   nf1 -> nf4  enabled "),
            "{}",
            lines[5]
        );
        assert!(
            lines[6].starts_with("  #12  nf2 -> nf4  disabled"),
            "{}",
            lines[6]
        );
        let column = |l: &str| l.find("tau").expect("tau");
        assert!(lines[1..5].iter().all(|l| column(l) == column(lines[1])));
    }
}
