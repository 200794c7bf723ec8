//! Measures a recording's size and what recording costs in wall time: the same episode run
//! plainly and recorded, alternately, `REPEATS` times each; prints the medians.
//!
//! `cargo run --release -p logs --example record_bench -- [SCENARIO] [GENOME] [REPEATS]`

use std::path::PathBuf;
use std::time::Instant;

use evolution::Genome;
use logs::episode::run_plain;
use logs::{record_scenario, EpisodeInputs};
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;

/// CPU time of the calling thread, s (Linux: /proc/thread-self/schedstat).
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// CPU time of the whole process, s (Linux: utime + stime of /proc/self/stat, 10 ms ticks).
fn process_cpu() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit_once(')')?.1.to_string();
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scenario = args.first().map_or("table1-s2l2", String::as_str);
    let genome = args.get(1).map_or("paper-fig5", String::as_str);
    let repeats: usize = args.get(2).and_then(|n| n.parse().ok()).unwrap_or(5);
    let text = scenarios::genomes::builtin(genome).ok_or("no such built-in genome")?;
    let inputs = EpisodeInputs {
        task: &sim::packing::Packing,
        genome: Genome::from_json_str(text, genome)?,
        scenario: Scenario::resolve(scenario)?,
        dnf: controller::DnfSettings::default(),
        settings: EmbodiedSettings::default(),
        seed: 1,
    };
    let dir = std::env::temp_dir().join(format!("neatfield-record-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let (mut plain, mut recorded, mut bytes, mut sim_s) = (Vec::new(), Vec::new(), 0, 0.0);
    let (mut plain_cpu, mut rec_cpu, mut plain_proc, mut rec_proc) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..repeats {
        let (start, cpu, proc0) = (Instant::now(), thread_cpu(), process_cpu());
        let result = run_plain(&inputs)?;
        plain.push(start.elapsed().as_secs_f64());
        plain_cpu += thread_cpu() - cpu;
        plain_proc += process_cpu() - proc0;
        sim_s = result.outcome.report.sim_time_s;
        let path: PathBuf = dir.join(format!("{i}.mcap"));
        let (start, cpu, proc0) = (Instant::now(), thread_cpu(), process_cpu());
        let run = record_scenario(&inputs, &path);
        recorded.push(start.elapsed().as_secs_f64());
        rec_cpu += thread_cpu() - cpu;
        rec_proc += process_cpu() - proc0;
        run.result?;
        bytes = run.recording?.bytes;
        std::fs::remove_file(&path)?;
    }
    std::fs::remove_dir_all(&dir)?;
    let (p, r) = (median(plain), median(recorded));
    println!(
        "{scenario} with {genome}: {sim_s:.2} s simulated; plain {p:.3} s, recorded {r:.3} s (+{:.1}%); file {:.2} MB ({:.2} MB per 20 s)",
        100.0 * (r / p - 1.0),
        bytes as f64 / 1e6,
        bytes as f64 / 1e6 * 20.0 / sim_s
    );
    let n = repeats as f64;
    println!(
        "CPU per episode: episode thread plain {:.3} s, recorded {:.3} s (+{:.1}%); whole process plain {:.2} s, recorded {:.2} s (+{:.0}%)",
        plain_cpu / n,
        rec_cpu / n,
        100.0 * (rec_cpu / plain_cpu - 1.0),
        plain_proc / n,
        rec_proc / n,
        100.0 * (rec_proc / plain_proc - 1.0)
    );
    Ok(())
}
