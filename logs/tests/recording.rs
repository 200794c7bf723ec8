//! A recorded episode read back with the mcap crate: topics and schemas, counts, log times,
//! field sizes, URDF frames, attachments and metadata; the re-run check; damaged files.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use foxglove::messages::FrameTransforms;
use logs::episode::run_plain;
use logs::inputs::outcome_json;
use logs::topics::{self, attachments};
use logs::{check_recording, record_scenario, EpisodeInputs, ReadError, RecordError, Recording};

mod common;

fn scratch() -> &'static Path {
    common::scratch("logs-recording")
}

fn inputs() -> EpisodeInputs {
    common::fig5_inputs("table1-s0l1", 3)
}

/// One recorded episode shared by the tests, with its read-back.
fn recorded() -> &'static (PathBuf, Recording, serde_json::Value) {
    static RECORDED: OnceLock<(PathBuf, Recording, serde_json::Value)> = OnceLock::new();
    RECORDED.get_or_init(|| {
        let path = scratch().join("table1-s0l1.mcap");
        let run = record_scenario(&inputs(), &path);
        let result = run.result.expect("episode");
        let stats = run.recording.expect("recording");
        assert_eq!(stats.path, path);
        assert!(stats.bytes > 0 && stats.messages > 0);
        let recording = Recording::open(&path).expect("read back");
        (path, recording, outcome_json(&result))
    })
}

#[test]
fn every_topic_is_there_with_its_schema() {
    let (_, r, _) = recorded();
    for (topic, schema) in topics::FIXED_TOPICS {
        let info = r.topics.get(topic).unwrap_or_else(|| panic!("no {topic}"));
        assert_eq!(info.schema, schema, "{topic}");
        assert!(info.messages > 0, "{topic}");
    }
    for id in [1, 2, 3, 4, 5] {
        let topic = topics::field_topic(id);
        assert_eq!(
            r.topics.get(&topic).map(|i| i.schema.as_str()),
            Some(topics::SCHEMA_FIELD),
            "{topic}"
        );
    }
}

#[test]
fn counts_match_the_summary_and_log_times_are_in_order() {
    let (_, r, _) = recorded();
    let counted: std::collections::BTreeMap<String, u64> = r
        .topics
        .iter()
        .map(|(t, i)| (t.clone(), i.messages))
        .collect();
    assert_eq!(counted, r.summary_counts);
    assert!(r.log_times_in_order);
    assert!(r.timestamps_match);
    // Every cycle is recorded: one decision and one message per field per cycle, and the
    // robot's frames at every physics step (here one per cycle) plus the start.
    let cycles = r.topics[topics::DECISION].messages;
    assert_eq!(r.topics["/fields/nf4"].messages, cycles);
    assert_eq!(r.topics[topics::TF].messages, cycles);
    assert_eq!(r.topics[topics::JOINT_STATES].messages, cycles);
    // The table once a second, from the first cycle on.
    let seconds = r.log_time_range.1 / 1_000_000_000;
    assert_eq!(r.topics[topics::TABLE].messages, seconds + 1);
    assert_eq!(r.topics[topics::ROBOT_DESCRIPTION].messages, 1);
    assert!(r.log_time_range.1 > 5_000_000_000, "a 10 s episode");
    // At most 10 MB per 20 s of episode.
    let per_second = r.size() as f64 / logs::time::seconds(r.log_time_range.1);
    assert!(
        per_second <= 0.5e6,
        "{per_second} bytes per simulated second"
    );
}

#[test]
fn every_field_message_has_sixty_values() {
    let (_, r, _) = recorded();
    for id in [1, 2, 3, 4, 5] {
        let name = topics::field_name(id);
        let states = r.field_states(&name).expect("decodes");
        assert!(!states.is_empty());
        for (t, s) in &states {
            assert_eq!((s.u.len(), s.output.len()), (60, 60), "{name} at {t} ns");
            assert_eq!(s.timestamp.map(|ts| ts.total_nanos()), Some(*t));
            assert_eq!(s.name, name);
        }
    }
    // The output field has a bump at the large frame (30 cm) at some point.
    let nf4 = r.field_states("nf4").expect("decodes");
    assert!(nf4
        .iter()
        .any(|(_, s)| s.bumps.iter().any(|b| (b.centroid - 30.0).abs() < 3.0)));
}

#[test]
fn every_tf_child_frame_is_a_urdf_link() {
    let (_, r, _) = recorded();
    let model = robot::UrdfModel::iiwa14_rg2().expect("model");
    let links: BTreeSet<&str> = model.links().iter().map(|l| l.name.as_str()).collect();
    let tf: Vec<(u64, FrameTransforms)> = r.decode_topic(topics::TF).expect("decodes");
    assert!(!tf.is_empty());
    for (t, m) in &tf {
        assert_eq!(m.transforms.len(), model.joints().len() + 1);
        for f in &m.transforms {
            assert!(
                links.contains(f.child_frame_id.as_str()),
                "{}",
                f.child_frame_id
            );
            assert!(f.parent_frame_id == "world" || links.contains(f.parent_frame_id.as_str()));
            assert_eq!(f.timestamp.map(|ts| ts.total_nanos()), Some(*t));
            let q = f.rotation.expect("rotation");
            let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
            assert!((norm - 1.0).abs() < 1e-6);
        }
    }
    let children: BTreeSet<&str> = tf[0]
        .1
        .transforms
        .iter()
        .map(|f| f.child_frame_id.as_str())
        .collect();
    assert_eq!(children, links, "every link has a frame");
}

#[test]
fn attachments_and_metadata_are_there() {
    let (_, r, _) = recorded();
    for name in [
        attachments::GENOME,
        attachments::SCENARIO,
        attachments::SETTINGS,
        attachments::URDF,
        attachments::OUTCOME,
    ] {
        assert!(r.attachments.contains_key(name), "{name}");
    }
    assert_eq!(
        r.attachment_text(attachments::URDF).expect("urdf"),
        robot::description::IIWA14_RG2_URDF
    );
    let meta = r.episode_metadata().expect("metadata");
    for key in ["seed", "scenario", "fitness", "outcome", "versions"] {
        assert!(meta.contains_key(key), "{key}");
    }
    assert_eq!(meta["seed"], "3");
    assert_eq!(meta["scenario"], "table1-s0l1");
    assert!(meta["versions"].contains("mcap-rust"));
    let again = r.inputs().expect("inputs");
    assert_eq!(again.scenario.layout, inputs().scenario.layout);
    assert_eq!(
        again.scenario.script.actions,
        inputs().scenario.script.actions
    );
    assert_eq!(again.genome, inputs().genome);
    assert_eq!(again.seed, 3);
}

#[test]
fn events_hold_the_grasp_and_the_verdict() {
    let (_, r, _) = recorded();
    let text: Vec<&str> = r.events.iter().map(|e| e.text.as_str()).collect();
    assert!(
        text.iter().any(|t| t.contains("robot grasped frame 0")),
        "{text:?}"
    );
    assert!(
        text.iter()
            .any(|t| t.contains("oracle: expected cooperative")),
        "{text:?}"
    );
    assert!(
        text.iter().any(|t| t.contains("outcome: fitness")),
        "{text:?}"
    );
}

#[test]
fn a_recorded_episode_is_the_unrecorded_one() {
    let (_, _, outcome) = recorded();
    let plain = run_plain(&inputs()).expect("episode");
    assert_eq!(&outcome_json(&plain), outcome);
}

#[test]
fn replay_check_confirms_a_recording() {
    let (_, r, _) = recorded();
    let report = check_recording(r).expect("check");
    assert!(report.identical(), "{report:?}");
    assert_eq!(report.recorded_decisions, report.rerun_decisions);
}

#[test]
fn the_same_episode_gives_the_same_file() {
    let (path, _, _) = recorded();
    let again = scratch().join("again.mcap");
    let run = record_scenario(&inputs(), &again);
    run.recording.expect("recording");
    let a = std::fs::read(path).expect("first");
    let b = std::fs::read(&again).expect("second");
    assert!(a == b, "recordings of the same episode differ");
}

#[test]
fn an_existing_file_is_not_overwritten_and_the_episode_still_runs() {
    let path = scratch().join("exists.mcap");
    std::fs::write(&path, b"keep me").expect("write");
    let run = record_scenario(&inputs(), &path);
    assert!(run.result.is_ok(), "the episode's result is still reported");
    let error = run.recording.expect_err("must refuse");
    assert!(matches!(error, RecordError::Create { .. }), "{error}");
    assert!(error.to_string().contains("exists.mcap"), "{error}");
    assert_eq!(std::fs::read(&path).expect("read"), b"keep me");
}

#[test]
fn a_missing_folder_is_a_clear_error() {
    let path = scratch().join("no/such/folder/x.mcap");
    let run = record_scenario(&inputs(), &path);
    assert!(run.result.is_ok());
    let error = run.recording.expect_err("must fail");
    assert!(error.to_string().contains("x.mcap"), "{error}");
}

#[test]
fn a_full_disk_is_a_clear_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full here
    };
    let run = logs::episode::record_scenario_to_file(&inputs(), full, Path::new("/dev/full"));
    assert!(run.result.is_ok(), "the episode's result is still reported");
    let error = run.recording.expect_err("must fail");
    assert!(matches!(error, RecordError::Write { .. }), "{error}");
    assert!(error.to_string().contains("/dev/full"), "{error}");
}

#[test]
fn an_episode_that_fails_still_closes_its_file() {
    let mut bad = inputs();
    bad.settings.control.control_hz = 0.0;
    let path = scratch().join("failed.mcap");
    let run = record_scenario(&bad, &path);
    assert!(run.result.is_err());
    run.recording.expect("the file is finished");
    let r = Recording::open(&path).expect("readable");
    assert!(r.episode_metadata().expect("metadata")["outcome"].starts_with("error:"));
    assert!(r.inputs().is_ok());
    assert!(r.events.iter().any(|e| e.level == "error"));
}

fn open_bytes(bytes: Vec<u8>, name: &str) -> Result<Recording, ReadError> {
    let path = scratch().join(name);
    std::fs::write(&path, bytes).expect("write");
    Recording::open(&path)
}

#[test]
fn a_truncated_file_is_recovered_or_a_clear_error() {
    let (path, _, _) = recorded();
    let bytes = std::fs::read(path).expect("read");
    // Cut in its data or its summary: read up to the last complete message (tests/cut.rs).
    for cut in [bytes.len() / 2, bytes.len() - 10] {
        let r = open_bytes(bytes[..cut].to_vec(), "truncated.mcap").expect("recovered");
        assert!(r.recovery().is_some_and(|r| r.messages > 0), "cut at {cut}");
    }
    // Cut before its header is whole: nothing to recover.
    for cut in [20, 0] {
        let error = open_bytes(bytes[..cut].to_vec(), "truncated.mcap").expect_err("must fail");
        assert!(
            matches!(error, ReadError::Cut { .. } | ReadError::Corrupt { .. }),
            "cut at {cut}: {error}"
        );
        assert!(error.to_string().contains("truncated.mcap"), "{error}");
    }
}

#[test]
fn a_corrupted_file_is_a_clear_error() {
    let (path, _, _) = recorded();
    let bytes = std::fs::read(path).expect("read");
    for at in [bytes.len() / 3, bytes.len() / 2, bytes.len() - 40] {
        let mut damaged = bytes.clone();
        for b in &mut damaged[at..at + 16] {
            *b ^= 0x5a;
        }
        let Err(error) = open_bytes(damaged, "damaged.mcap") else {
            panic!("damage at byte {at} of {} went unnoticed", bytes.len());
        };
        assert!(error.to_string().contains("damaged.mcap"), "{error}");
    }
    let error =
        open_bytes(b"not an mcap file at all".to_vec(), "text.mcap").expect_err("must fail");
    assert!(matches!(error, ReadError::Corrupt { .. }), "{error}");
    let error = Recording::open(&scratch().join("never-written.mcap")).expect_err("must fail");
    assert!(matches!(error, ReadError::Open { .. }), "{error}");
}
