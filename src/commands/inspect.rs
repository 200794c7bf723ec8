//! `neatfield inspect`: a genome's topology and parameters, or Graphviz DOT of its architecture.

use anyhow::Result;
use controller::KernelSpec;
use evolution::Genome;

use crate::genome_source::load_genome;

/// Options of `neatfield inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file, or a built-in genome name.
    pub genome: String,
    /// Print Graphviz DOT instead (fields as nodes, couplings as edges; disabled couplings dashed).
    #[arg(long)]
    pub dot: bool,
}

fn kernel_text(k: &KernelSpec) -> String {
    k.parameters()
        .iter()
        .map(|(n, v)| format!("{n} {v:.4}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Graphviz DOT of the genome's architecture.
pub fn dot(genome: &Genome) -> String {
    let mut out =
        String::from("digraph architecture {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n");
    for f in &genome.fields {
        out.push_str(&format!(
            "  nf{} [label=\"nf{}\\n{} ({})\\n{}\"];\n",
            f.id,
            f.id,
            f.role.as_str(),
            genome.interface.describe(f.id),
            f.kernel.kind()
        ));
    }
    for c in &genome.couplings {
        let sign = if c.kernel.amplitude() < 0.0 { "-" } else { "+" };
        let style = if c.enabled { "solid" } else { "dashed" };
        let color = if c.kernel.amplitude() < 0.0 {
            "red"
        } else {
            "black"
        };
        out.push_str(&format!(
            "  nf{} -> nf{} [label=\"{} {sign}\", style={style}, color={color}];\n",
            c.source, c.target, c.innovation
        ));
    }
    out.push_str("}\n");
    out
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let genome = load_genome(&args.genome)?;
    if args.dot {
        print!("{}", dot(&genome));
        return Ok(());
    }
    println!(
        "{} fields ({} hidden), {} couplings ({} enabled)",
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
    let role_w = roles.iter().map(String::len).max().unwrap_or(0);
    let kinds = |k: &KernelSpec| k.kind().len();
    let kind_w = genome
        .fields
        .iter()
        .map(|f| kinds(&f.kernel))
        .chain(genome.couplings.iter().map(|c| kinds(&c.kernel)))
        .max()
        .unwrap_or(0);
    for ((f, name), role) in genome.fields.iter().zip(&names).zip(&roles) {
        println!(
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
        println!(
            "  {innovation:<inn_w$}  {source:>src_w$} -> {target:<dst_w$}  {:<8}  {:<kind_w$}  {}",
            if c.enabled { "enabled" } else { "disabled" },
            c.kernel.kind(),
            kernel_text(&c.kernel)
        );
    }
    Ok(())
}
