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
            evolution::genome::ids::describe(f.id),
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
    for f in &genome.fields {
        println!(
            "  nf{:<3} {:<6} {:<14} tau {:>8.4}  h {:>8.4}  beta {:>5.2}  {} {}",
            f.id,
            f.role.as_str(),
            evolution::genome::ids::describe(f.id),
            f.tau,
            f.h,
            f.beta,
            f.kernel.kind(),
            kernel_text(&f.kernel)
        );
    }
    for c in &genome.couplings {
        println!(
            "  #{:<4} nf{} -> nf{} {:<8} {} {}",
            c.innovation,
            c.source,
            c.target,
            if c.enabled { "enabled" } else { "disabled" },
            c.kernel.kind(),
            kernel_text(&c.kernel)
        );
    }
    Ok(())
}
