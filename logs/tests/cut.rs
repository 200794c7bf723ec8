//! Recordings cut by a crash: read up to their last complete message, rebuilt as finished
//! files (summary and index), checked against a re-run up to the cut; the writer's chunks hold
//! at most a second, so a crash loses at most that much.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use logs::salvage::SalvageError;
use logs::writer::CHUNK_NS;
use logs::{check_recording, record_scenario, Completeness, ReadError, Recording};
use mcap::read::Summary;

mod common;

fn scratch() -> &'static Path {
    common::scratch("logs-cut")
}

/// One finished recording shared by the tests, its bytes and its read-back.
fn finished() -> &'static (PathBuf, Vec<u8>, Recording) {
    static FINISHED: OnceLock<(PathBuf, Vec<u8>, Recording)> = OnceLock::new();
    FINISHED.get_or_init(|| {
        let path = scratch().join("whole.mcap");
        let run = record_scenario(&common::fig5_inputs("table1-s1l0", 2), &path);
        run.result.expect("episode");
        run.recording.expect("recording");
        let bytes = std::fs::read(&path).expect("read");
        let recording = Recording::open(&path).expect("read back");
        (path, bytes, recording)
    })
}

/// The chunks of the finished file: (start offset, end offset, messages in it).
fn chunks() -> Vec<(usize, usize, u64)> {
    let (_, bytes, _) = finished();
    let summary = Summary::read(bytes).expect("summary").expect("a summary");
    let mut out: Vec<(usize, usize, u64)> = summary
        .chunk_indexes
        .iter()
        .map(|c| {
            let indexes = summary.read_message_indexes(bytes, c).expect("indexes");
            let start = c.chunk_start_offset as usize;
            let count = indexes.values().map(|v| v.len() as u64).sum();
            (start, start + c.chunk_length as usize, count)
        })
        .collect();
    out.sort();
    out
}

fn open_cut(bytes: &[u8], name: &str) -> Result<Recording, ReadError> {
    let path = scratch().join(name);
    std::fs::write(&path, bytes).expect("write");
    Recording::open(&path)
}

/// The file as a crash leaves it while chunk `k` is written: the chunk's header still holds
/// the writer's placeholders (all ones) and the file ends `into` bytes into its records.
fn crashed_in_chunk(k: usize, into: usize) -> Vec<u8> {
    let (_, bytes, _) = finished();
    let (start, end, _) = chunks()[k];
    let mut cut = bytes[..(start + into).min(end)].to_vec();
    // opcode, then the record length; the chunk header: start and end time, uncompressed
    // size and CRC, then the compression string and the compressed size.
    cut[start + 1..start + 9].fill(0xff);
    cut[start + 9..start + 25].fill(0);
    cut[start + 25..start + 37].fill(0xff);
    let name_len = u32::from_le_bytes(cut[start + 37..start + 41].try_into().expect("len"));
    let size_at = start + 41 + name_len as usize;
    cut[size_at..size_at + 8].fill(0xff);
    cut
}

#[test]
fn the_writer_closes_a_chunk_at_least_every_second() {
    let (_, _, r) = finished();
    let index = r.index().expect("index");
    assert!(index.chunks > 3, "{index:?}");
    assert!(index.longest_chunk_ns < CHUNK_NS, "{index:?}");
    assert_eq!(index.indexed_messages, index.counted_messages);
    assert_eq!(r.completeness, Completeness::Finished);
    let start = r.start_metadata().expect("episode_start");
    assert_eq!(start["scenario"], "table1-s1l0");
    assert_eq!(start["seed"], "2");
}

#[test]
fn a_crashed_file_is_read_up_to_its_last_complete_message() {
    let (_, _, whole) = finished();
    let chunks = chunks();
    let k = chunks.len() / 2;
    let before: u64 = chunks[..k].iter().map(|c| c.2).sum();
    let (start, end, _) = chunks[k];
    let cut = crashed_in_chunk(k, (end - start) * 3 / 4);
    let r = open_cut(&cut, "crashed.mcap").expect("recovered");
    let Completeness::Cut(recovery) = &r.completeness else {
        panic!("not read as cut: {:?}", r.completeness);
    };
    // Every closed chunk, and messages of the half-written one too.
    assert!(recovery.messages > before, "{recovery:?}, {before} before");
    assert!(recovery.from_open_chunk > 0, "{recovery:?}");
    assert_eq!(recovery.messages - recovery.from_open_chunk, before);
    assert_eq!(recovery.file_bytes, cut.len() as u64);
    // What was recovered is what was recorded, in order.
    assert!(!r.decisions.is_empty());
    assert_eq!(r.decisions[..], whole.decisions[..r.decisions.len()]);
    assert_eq!(r.log_time_range.1, recovery.end_ns);
    assert!(r.inputs().is_ok(), "the inputs are attached first");
    assert!(r.episode_metadata().is_err(), "written at the end");
    assert!(r.outcome().is_err(), "written at the end");
}

#[test]
fn a_later_cut_recovers_at_least_as_much() {
    let (_, bytes, whole) = finished();
    let total: u64 = whole.topics.values().map(|t| t.messages).sum();
    let mut last = 0;
    for share in [10, 25, 50, 75, 95, 100] {
        let at = bytes.len() * share / 100 - if share == 100 { 10 } else { 0 };
        let r = open_cut(&bytes[..at], "cut.mcap").expect("recovered");
        let recovered = r.recovery().expect("cut").messages;
        assert!(recovered >= last, "cut at {share}%: {recovered} < {last}");
        last = recovered;
    }
    // Cut in its summary: the data section is whole, nothing is lost.
    assert_eq!(last, total);
}

#[test]
fn the_rebuilt_file_is_finished_with_its_summary_and_index() {
    let chunks = chunks();
    let k = chunks.len() / 3;
    let cut = crashed_in_chunk(k, 200);
    let r = open_cut(&cut, "to-rebuild.mcap").expect("recovered");
    let recovered = r.recovery().expect("cut").clone();
    let fixed = scratch().join("rebuilt.mcap");
    std::fs::write(&fixed, r.bytes()).expect("write");
    let again = Recording::open(&fixed).expect("a finished file");
    assert_eq!(again.completeness, Completeness::Rebuilt(recovered.clone()));
    let index = again.index().expect("index");
    assert!(index.chunks > 0);
    assert_eq!(index.counted_messages, recovered.messages);
    assert_eq!(index.indexed_messages, recovered.messages);
    // genome, scenario, settings, URDF; episode_start and recovery.
    assert_eq!(index.attachments, 4, "{index:?}");
    assert_eq!(index.metadata, 2, "{index:?}");
    assert_eq!(again.decisions, r.decisions);
    assert_eq!(again.topics, r.topics);
    // The same cut file gives the same rebuilt bytes.
    let twice = open_cut(&cut, "to-rebuild-again.mcap").expect("recovered");
    assert!(twice.bytes() == r.bytes());
}

#[test]
fn check_confirms_the_prefix_of_a_cut_file() {
    let chunks = chunks();
    let cut = crashed_in_chunk(chunks.len() / 2, 5000);
    let r = open_cut(&cut, "to-check.mcap").expect("recovered");
    let report = check_recording(&r).expect("check");
    assert!(report.prefix);
    assert!(report.identical(), "{report:?}");
    assert!(
        report.recorded_decisions < report.rerun_decisions,
        "{report:?}"
    );
}

#[test]
fn a_cut_prefix_that_differs_from_the_rerun_is_found() {
    let chunks = chunks();
    let cut = crashed_in_chunk(chunks.len() / 2, 100);
    let r = open_cut(&cut, "to-differ.mcap").expect("recovered");
    let k = r.decisions.len() / 2;
    let mut changed = r.clone();
    changed.decisions[k].1.stage = "not what happened".to_string();
    let report = check_recording(&changed).expect("check");
    assert!(!report.identical(), "{report:?}");
    assert_eq!(report.first_difference, Some(r.decisions[k].0));
    // A cut file that holds more cycles than the re-run is not a prefix of it.
    let mut longer = r.clone();
    let (t, d) = r.decisions.last().cloned().expect("decisions");
    longer
        .decisions
        .extend((1..100_000).map(|i| (t + i, d.clone())));
    let report = check_recording(&longer).expect("check");
    assert!(!report.identical(), "{report:?}");
}

#[test]
fn damage_before_the_cut_is_an_error_not_a_recovery() {
    let chunks = chunks();
    let mut cut = crashed_in_chunk(chunks.len() - 1, 100);
    let (start, end, _) = chunks[1];
    for b in &mut cut[(start + end) / 2..(start + end) / 2 + 8] {
        *b ^= 0x5a;
    }
    let error = open_cut(&cut, "damaged-cut.mcap").expect_err("must fail");
    assert!(
        matches!(
            &error,
            ReadError::Cut {
                source: SalvageError::Damaged { .. },
                ..
            }
        ),
        "{error}"
    );
    assert!(error.to_string().contains("damaged-cut.mcap"), "{error}");
}

#[test]
fn a_file_cut_before_any_message_keeps_its_inputs() {
    // Cut where the first chunk begins: the inputs and the episode_start record are there.
    let cut = finished().1[..chunks()[0].0].to_vec();
    let r = open_cut(&cut, "early.mcap").expect("recovered");
    assert_eq!(r.recovery().expect("cut").messages, 0);
    assert!(r.inputs().is_ok());
    assert!(r.start_metadata().is_some());
    let error = open_cut(&cut[..12], "tiny.mcap").expect_err("no header");
    assert!(
        matches!(
            &error,
            ReadError::Cut {
                source: SalvageError::NoHeader { .. },
                ..
            }
        ),
        "{error}"
    );
}
