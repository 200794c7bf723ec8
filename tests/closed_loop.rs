//! Closed-loop episodes against the task logic: the deployed genome is right on every Table 1
//! scenario and on the regression layouts, so is the embodied run's champion on the scenarios, a
//! genome wrong on purpose is caught, and the episode report has its documented shape.

use sim::Task as _;
use std::process::Output;

use evolution::Genome;
use scenarios::Scenario;
use sim::fitness::{run_scenario, EmbodiedSettings};

mod common;
use common::neatfield;

fn deployed() -> Genome {
    let text = scenarios::genomes::builtin("paper-fig5").expect("built-in genome");
    Genome::from_json_str(text, "paper-fig5").expect("valid genome")
}

fn stdout_json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "no JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// Runs every Table 1 scenario and fails on any wrong response, failure or unfinished task, or
/// an embodied score not above `min_total`.
fn assert_right_on_every_table1_scenario(genome: &Genome, who: &str, min_total: f64) {
    assert_right_on_every_table1_scenario_in(&EmbodiedSettings::default(), genome, who, min_total);
}

/// [`assert_right_on_every_table1_scenario`] with the episodes in `settings`.
fn assert_right_on_every_table1_scenario_in(
    settings: &EmbodiedSettings,
    genome: &Genome,
    who: &str,
    min_total: f64,
) {
    let spec = genome.architecture();
    for name in scenarios::scenario::BUILTIN {
        let scenario = Scenario::builtin(name).expect("built-in scenario");
        let result = run_scenario(
            &sim::packing::Packing,
            &spec,
            &Default::default(),
            &scenario,
            settings,
            1,
        )
        .expect("episode");
        let j = &result.judgement;
        let wrong: Vec<_> = j.responses.iter().filter(|r| !r.correct).collect();
        assert!(wrong.is_empty(), "{who}, {name}: {wrong:?}");
        assert!(
            result.outcome.report.failure.is_none(),
            "{who}, {name}: {:?}",
            result.outcome.report.failure
        );
        // The paper's identity: every large frame carried jointly, every small one by one agent.
        assert!(
            sim::packing::Packing.task_complete(j, &result.outcome.record),
            "{who}, {name}: {:?}",
            j.counts
        );
        assert!(
            result.fitness.total > min_total,
            "{who}, {name}: {:?}",
            result.fitness
        );
        // It gives way to the human well within the oracle's reaction time.
        assert!(
            result.fitness.promptness > 0.5,
            "{who}, {name}: {:?}",
            result.fitness
        );
    }
}

#[test]
fn the_deployed_genome_is_right_on_every_table1_scenario() {
    assert_right_on_every_table1_scenario(&deployed(), "paper-fig5", 0.9);
}

#[test]
fn the_deployed_genome_is_right_on_every_table1_scenario_with_the_kinematic_arm() {
    // The grasps, lifts and joint carries work without the multibody.
    let mut settings = EmbodiedSettings::default();
    settings.scene.robot.dynamics = sim::ArmDynamics::Kinematic;
    assert_right_on_every_table1_scenario_in(&settings, &deployed(), "paper-fig5", 0.9);
}

#[test]
fn the_champion_of_the_embodied_run_of_record_is_right_on_every_table1_scenario() {
    // `evolve --fitness embodied --seed 1`'s champion (run X, docs/embodied-evolution.md),
    // selected on kinematic episodes: right in the multibody too. A change to the scene or the
    // oracle that breaks an evolved controller shows here, not only in a run.
    let path = "tests/fixtures/embodied-run-x-champion.json";
    let champion = Genome::load(path).expect("the run's champion");
    // Slow to give way in some scenarios (promptness 0.63-1), so a lower bar on the score:
    // 0.89-0.99 on the eight scenarios.
    assert_right_on_every_table1_scenario(&champion, path, 0.85);
}

#[test]
fn the_champion_of_the_earlier_run_u_is_right_on_every_table1_scenario() {
    // Run U's champion (2026-12-18), the second genome of the fidelity comparison
    // (docs/physics.md).
    let path = "tests/fixtures/embodied-run-champion.json";
    let champion = Genome::load(path).expect("the run's champion");
    // Slower than the deployed genome to give way (promptness 0.59-1), so a lower bar on the
    // score: 0.90-0.995 on the eight scenarios.
    assert_right_on_every_table1_scenario(&champion, path, 0.85);
}

#[test]
fn an_evolved_robot_that_leaves_the_small_frames_to_the_human_is_caught() {
    // The champion of an embodied run under the oracle before the idle-robot rule: it joins
    // every joint carry but hardly ever takes the small frame left for it.
    let out = neatfield(&[
        "regress",
        "--genome",
        "tests/fixtures/evolved-leaves-small-frames.json",
        "--layouts",
        "20",
        "--seed",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("did not take another small frame"),
        "{stdout}"
    );
}

#[test]
fn a_robot_slow_to_give_way_scores_low_promptness() {
    // The only small frame, which the human takes: the deployed genome withdraws at once; the
    // genome without the hand's inhibition goes on until just before the reaction time runs
    // out, which the oracle lets pass and promptness does not.
    let scenario = Scenario::builtin("table1-s1l0").expect("built-in scenario");
    let settings = EmbodiedSettings::default();
    let run = |genome: &Genome| {
        run_scenario(
            &sim::packing::Packing,
            &genome.architecture(),
            &Default::default(),
            &scenario,
            &settings,
            1,
        )
        .expect("episode")
    };
    let careless = Genome::load("tests/fixtures/no-hand-inhibition.json").expect("fixture");
    let (good, bad) = (run(&deployed()), run(&careless));
    assert!(!good.judgement.yield_delays.is_empty());
    assert!(
        good.fitness.promptness > bad.fitness.promptness + 0.5,
        "{:?} {:?}",
        good.fitness,
        bad.fitness
    );
    assert!(good.fitness.total > bad.fitness.total);
}

#[test]
fn the_deployed_genome_passes_regress_on_100_layouts_and_every_frame_is_handled() {
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "100",
        "--seed",
        "1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = stdout_json(&out);
    assert_eq!(v["wrong"], 0);
    assert_eq!(v["episodes"].as_array().map(Vec::len), Some(100));
    assert_eq!(v["unfinished"], serde_json::json!([]), "frames left");
    // Every frame on these layouts is within the arm's reach: a pick may fail for physical
    // reasons, but never because inverse kinematics got stuck short of a reachable pose.
    for e in v["episodes"].as_array().expect("episodes") {
        for f in e["skill_failures"].as_array().expect("skill_failures") {
            let reason = f["reason"].as_str().unwrap_or("");
            assert!(!reason.contains("out of reach"), "{}: {f}", e["scenario"]);
        }
    }
    for row in v["table"].as_array().expect("table") {
        let get = |key: &str| {
            row[key]
                .as_u64()
                .unwrap_or_else(|| panic!("{key} in {row}"))
        };
        let (small, large, episodes) = (get("small"), get("large"), get("episodes"));
        let coop = row["counts"]["robot_cooperative"].as_u64().unwrap();
        let comp = row["counts"]["robot_complementary"].as_u64().unwrap();
        let human = row["counts"]["human_small"].as_u64().unwrap();
        assert_eq!(coop, large * episodes, "{row}");
        assert_eq!(comp + human, small * episodes, "{row}");
    }
}

#[test]
fn a_frame_packed_jointly_stays_in_the_container() {
    // random-20045 (l:5,l:21,s:38,l:51): the human let go of a large frame above the walls, its
    // far end fell, the end still in the gripper caught on a pad and was lifted back out.
    let scenario = Scenario::resolve("random-20045").expect("regression scenario");
    let spec = deployed().architecture();
    let settings = EmbodiedSettings::default();
    let result = run_scenario(
        &sim::packing::Packing,
        &spec,
        &Default::default(),
        &scenario,
        &settings,
        20045,
    )
    .expect("episode");
    let report = &result.outcome.report;
    assert!(report.failure.is_none(), "{:?}", report.failure);
    for k in 0..4 {
        let entries = report
            .events
            .iter()
            .filter(|e| matches!(e.kind, sim::SceneEventKind::FrameInContainer { object } if object == k))
            .count();
        assert_eq!(
            entries, 1,
            "frame {k} entered the container {entries} times"
        );
    }
}

#[test]
fn frames_let_go_at_once_by_both_partners_both_end_in_the_container() {
    // random-30384 (s:12,l:29,s:43): the human let go of one small frame as the robot carried
    // in the other, both at the same spot; the robot's frame struck the human's off the table.
    let scenario = Scenario::resolve("random-30384").expect("regression scenario");
    let spec = deployed().architecture();
    let result = run_scenario(
        &sim::packing::Packing,
        &spec,
        &Default::default(),
        &scenario,
        &EmbodiedSettings::default(),
        30384,
    )
    .expect("episode");
    let report = &result.outcome.report;
    assert!(report.failure.is_none(), "{:?}", report.failure);
    assert!(
        !report
            .events
            .iter()
            .any(|e| matches!(e.kind, sim::SceneEventKind::FrameDropped { .. })),
        "a frame fell: {:?}",
        report.events
    );
    assert_eq!(result.judgement.wrong, 0);
    assert!(sim::packing::Packing.task_complete(&result.judgement, &result.outcome.record));
}

#[test]
fn a_genome_wrong_on_purpose_is_caught() {
    // The deployed genome with its inhibitory 3 -> 4 coupling disabled.
    let out = neatfield(&[
        "regress",
        "--genome",
        "tests/fixtures/no-hand-inhibition.json",
        "--layouts",
        "20",
        "--seed",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("wrong response"), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("that the human is taking"), "{stdout}");
}

#[test]
fn an_episode_reports_its_responses_counts_and_fitness() {
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s2l1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = stdout_json(&out);
    let responses = v["responses"].as_array().expect("responses");
    assert!(!responses.is_empty());
    for r in responses {
        for key in [
            "t",
            "human_target",
            "expected",
            "robot",
            "object",
            "correct",
        ] {
            assert!(r.get(key).is_some(), "no `{key}` in {r}");
        }
        let expected = r["expected"].as_str().unwrap();
        assert!(
            ["cooperative", "complementary", "inhibition"].contains(&expected),
            "{r}"
        );
    }
    // The joint carry of the large frame at 30 cm comes first.
    assert_eq!(responses[0]["robot"], "cooperative");
    assert_eq!(responses[0]["object"], 30.0);
    for key in [
        "robot_cooperative",
        "robot_complementary",
        "human_small",
        "robot_inhibitory",
    ] {
        assert!(
            v["counts"][key].is_u64(),
            "no count `{key}` in {}",
            v["counts"]
        );
    }
    assert_eq!(v["counts"]["robot_cooperative"], 1);
    for key in [
        "total",
        "correctness",
        "packed",
        "safety",
        "time",
        "promptness",
    ] {
        let x = v["fitness"][key].as_f64().unwrap_or(-1.0);
        assert!((0.0..=1.0).contains(&x), "fitness.{key} = {x}");
    }
    assert_eq!(v["packed"], 3);
    assert!(v["sim_time_s"].as_f64().unwrap() > 5.0);
    assert!(v["wall_time_s"].is_f64());
}

#[test]
fn a_regression_layout_reruns_as_regress_ran_it() {
    // regress runs layout N with seed N; `episode --scenario random-N` takes the same seed.
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "1",
        "--seed",
        "57",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let regress = stdout_json(&out)["episodes"][0].clone();
    assert_eq!(regress["scenario"], "random-57");
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "random-57",
        "--json",
    ]);
    let episode = stdout_json(&out);
    for key in [
        "responses",
        "counts",
        "fitness",
        "packed",
        "skill_failures",
        "sim_time_s",
    ] {
        assert_eq!(episode[key], regress[key], "{key}");
    }
    // A robot skill that could not be done is reported with its time and reason.
    for f in episode["skill_failures"]
        .as_array()
        .expect("skill_failures")
    {
        assert!(
            f["t"].is_f64() && f["skill"].is_string() && f["reason"].is_string(),
            "{f}"
        );
    }
}

#[test]
fn bad_episode_input_gets_a_message() {
    let cases: [(&[&str], &str); 4] = [
        (
            &[
                "episode",
                "--genome",
                "paper-fig5",
                "--scenario",
                "table9-x",
            ],
            "no scenario file or built-in",
        ),
        (&["episode", "--genome", "paper-fig5"], "give --scenario"),
        (
            &[
                "episode",
                "--genome",
                "nope.json",
                "--scenario",
                "table1-s1l0",
            ],
            "nope.json",
        ),
        (
            &["regress", "--genome", "paper-fig5", "--layouts", "0"],
            "at least 1",
        ),
    ];
    for (args, needle) in cases {
        let out = neatfield(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: `{needle}` not in {stderr}"
        );
    }
}

#[test]
fn a_pick_that_fails_is_not_retried_before_its_cooldown() {
    // The robot stands too far from the table to reach anything: every pick fails.
    let mut settings = EmbodiedSettings::default();
    settings.scene.robot.base[0] -= 2.0;
    settings.control.max_time_s = 12.0;
    // The human takes one small frame; the robot goes for the other.
    let scenario = Scenario::builtin("table1-s2l0").expect("built-in scenario");
    let spec = deployed().architecture();
    let result = run_scenario(
        &sim::packing::Packing,
        &spec,
        &Default::default(),
        &scenario,
        &settings,
        1,
    )
    .expect("episode");
    let failed: Vec<f64> = result
        .outcome
        .report
        .skill_failures()
        .iter()
        .filter(|(_, skill, _)| *skill == "pick")
        .map(|(t, _, _)| *t)
        .collect();
    assert!(!failed.is_empty(), "no pick failed");
    let approaches: Vec<(f64, usize)> = result
        .outcome
        .record
        .robot
        .iter()
        .filter_map(|e| match e.kind {
            scenarios::oracle::RobotEventKind::Approach { object } => Some((e.t, object)),
            _ => None,
        })
        .collect();
    let cooldown = settings.control.failed_pick_cooldown_s;
    let mut retries = 0;
    for &tf in &failed {
        // The frame of the failed pick: the one last approached.
        let &(_, object) = approaches
            .iter()
            .rev()
            .find(|(t, _)| *t <= tf + 1e-9)
            .expect("an approach before the failure");
        for &(t, _) in approaches
            .iter()
            .filter(|(t, o)| *o == object && *t > tf + 1e-9)
            .take(1)
        {
            assert!(
                t - tf >= cooldown - 1e-6,
                "frame {object} approached again {:.2} s after a failed pick",
                t - tf
            );
            retries += 1;
        }
    }
    assert!(
        retries > 0,
        "the robot never tried again after the cooldown"
    );
}
