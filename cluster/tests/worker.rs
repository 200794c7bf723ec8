//! A worker against a real server (`nats-server -js` on a free loopback port): a malformed
//! message on the jobs subject is logged and dropped, and the worker goes on with real jobs,
//! whose results are what a local evaluation gives.

use std::time::Duration;

use cluster::testing::TestServer;
use cluster::wire::{Outcome, Payload};
use cluster::worker::serve;
use cluster::{BuildDigest, Coordinator, CoordinatorOptions, NatsOptions, WorkerOptions};
use evolution::Genome;
use scenarios::Protocol;

#[test]
fn a_malformed_job_is_dropped_and_the_worker_goes_on() {
    let server = TestServer::start();
    let nats = NatsOptions::new(server.url());
    // The coordinator creates the streams and the workers' consumer.
    let coordinator = Coordinator::connect(CoordinatorOptions {
        nats: nats.clone(),
        run: "rtest".to_string(),
        local_threads: 0,
        quiet: true,
    })
    .expect("coordinator");
    let rt = cluster::connect::runtime(2).expect("runtime");
    let (stop, stopped) = tokio::sync::watch::channel(false);
    let options = WorkerOptions {
        nats: nats.clone(),
        threads: 1,
        name: "w1".to_string(),
        build: BuildDigest::current(),
        status_every: Duration::from_secs(3600),
        vanish_after: None,
    };
    let worker = rt.spawn(async move {
        let client = options.nats.connect("test worker").await.expect("connect");
        serve(client, &options, stopped).await.expect("serve")
    });
    rt.block_on(async {
        let client = nats.connect("test").await.expect("connect");
        let js = async_nats::jetstream::new(client);
        for junk in [&b"not a job"[..], b"{\"id\": 3}", b""] {
            js.publish("neatfield.jobs.rtest.junk", junk.to_vec().into())
                .await
                .expect("publish")
                .await
                .expect("stored");
        }
    });
    let genome = Genome::from_json_str(
        scenarios::genomes::builtin("paper-fig5").expect("built-in genome"),
        "paper-fig5",
    )
    .expect("genome");
    let protocol = Protocol::resolve("paper").expect("protocol");
    let dnf = controller::DnfSettings::default();
    let outcomes = coordinator
        .run(vec![Payload::Abstract {
            protocol: protocol.clone(),
            dnf,
            genomes: vec![genome.clone(), genome.clone()],
            seeds: vec![5, 6],
            floor: None,
        }])
        .expect("the job runs");
    let local: Vec<_> = [5, 6]
        .iter()
        .map(|&s| cluster::work::abstract_fitness(&genome, &protocol, &dnf, s, None))
        .collect();
    assert_eq!(outcomes, vec![Outcome::Fitness(local)]);
    stop.send(true).expect("stop");
    let stats = rt.block_on(worker).expect("worker");
    assert_eq!(stats.malformed, 3);
    assert_eq!(stats.done, 1);
    coordinator.finish().expect("finish");
}
