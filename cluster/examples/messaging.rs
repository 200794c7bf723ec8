//! What a job costs in messaging alone, on a real server: the round trip of jobs that compute
//! nothing (publish, store, deliver, decode, encode the result, store it, acknowledge, collect),
//! through the coordinator's own worker thread; and the encoding of a real episode's outcome
//! (Table 1 `table1-s2l1`, the deployed genome), the largest message a run sends.
//!
//! `cargo run --release -p cluster --example messaging [JOBS]` (starts its own nats-server).

use std::time::Instant;

use cluster::testing::TestServer;
use cluster::wire::{decode, encode, Outcome, Payload};
use cluster::{Coordinator, CoordinatorOptions, NatsOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let jobs: usize = match std::env::args().nth(1) {
        Some(n) => n.parse()?,
        None => 2_000,
    };
    let server = TestServer::start();
    let coordinator = Coordinator::connect(CoordinatorOptions {
        nats: NatsOptions::new(server.url()),
        run: "rmessaging".to_string(),
        local_threads: 1,
        quiet: true,
    })?;
    let protocol = scenarios::Protocol::resolve("paper")?;
    let empty = || Payload::Abstract {
        protocol: protocol.clone(),
        dnf: controller::DnfSettings::default(),
        genomes: Vec::new(),
        seeds: Vec::new(),
        floor: None,
    };
    // A first round warms the connection and the consumers.
    coordinator.run((0..50).map(|_| empty()).collect())?;
    for batch in [1, 100, jobs] {
        let rounds = (jobs / batch).clamp(1, 200);
        let start = Instant::now();
        for _ in 0..rounds {
            let out = coordinator.run((0..batch).map(|_| empty()).collect())?;
            assert_eq!(out.len(), batch);
        }
        let per_job = start.elapsed().as_secs_f64() * 1e3 / (rounds * batch) as f64;
        println!("empty jobs in batches of {batch:>5}: {per_job:.3} ms per job");
    }
    coordinator.finish()?;

    let genome = evolution::Genome::from_json_str(
        scenarios::genomes::builtin("paper-fig5").ok_or("no built-in paper-fig5")?,
        "paper-fig5",
    )?;
    let scenario = scenarios::Scenario::resolve("table1-s2l1")?;
    let settings = sim::fitness::EmbodiedSettings::default();
    let dnf = controller::DnfSettings::default();
    let started = Instant::now();
    let result = sim::fitness::run_scenario(
        &sim::packing::Packing,
        &genome.architecture(),
        &dnf,
        &scenario,
        &settings,
        1,
    )?;
    let episode_ms = started.elapsed().as_secs_f64() * 1e3;
    let outcome = Outcome::Episode(Box::new(result.outcome));
    let json = serde_json::to_vec(&outcome)?.len();
    let n = 20;
    let start = Instant::now();
    let mut bytes = Vec::new();
    for _ in 0..n {
        bytes = encode(&outcome)?;
    }
    let encode_ms = start.elapsed().as_secs_f64() * 1e3 / n as f64;
    let start = Instant::now();
    for _ in 0..n {
        let back: Outcome = decode(&bytes)?;
        assert!(back == outcome, "an outcome reads back bit for bit");
    }
    let decode_ms = start.elapsed().as_secs_f64() * 1e3 / n as f64;
    println!(
        "table1-s2l1 outcome: {json} bytes of JSON, {} compressed; encode {encode_ms:.1} ms, \
         decode {decode_ms:.1} ms; the episode itself {episode_ms:.0} ms",
        bytes.len()
    );
    Ok(())
}
