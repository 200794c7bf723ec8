//! The MCAP reader fuzzed (bounded): structured mutations of a valid small recording
//! (truncation at every kind of offset, bit flips, huge length fields) and random bytes. No
//! input may panic, hang or allocate without bound; every rejection is an error naming the
//! input; and every accepted input reads back as a finished file.

use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;
use std::sync::{Mutex, OnceLock};
use std::thread::ThreadId;
use std::time::{Duration, Instant};

use logs::messages::FieldState;
use logs::{record_scenario, Recording};
use mcap::read::Summary;
use mcap::{Compression, WriteOptions, Writer};
use proptest::prelude::*;
use proptest::test_runner::Config;

mod common;

/// The name every case's input goes by: each error must name it.
const INPUT: &str = "fuzz-input.mcap";
/// A case that runs longer than this is a hang (cases take milliseconds).
const CASE_LIMIT: Duration = Duration::from_secs(60);
/// The simulated time recorded, s: a few dozen control cycles.
const EPISODE_S: f64 = 0.2;
/// Chunks of the small recording, bytes before compression: several chunks in a small file.
const SMALL_CHUNK: u64 = 16 * 1024;
/// Cases per strategy (10,500 in all).
const TRUNCATIONS: u32 = 3000;
const FLIPS: u32 = 3000;
const HUGE_LENGTHS: u32 = 2500;
const RANDOM: u32 = 2000;

/// The small valid recording: a short episode recorded, then written again with small chunks
/// (every record kind: header, attachments, metadata, chunks with schemas, channels and
/// messages, message indexes, data end, summary, footer).
fn small() -> &'static Vec<u8> {
    static SMALL: OnceLock<Vec<u8>> = OnceLock::new();
    SMALL.get_or_init(|| {
        let dir = common::scratch("logs-fuzz");
        let path = dir.join("small.mcap");
        let mut inputs = common::fig5_inputs("table1-s1l0", 1);
        inputs.settings.control.max_time_s = EPISODE_S;
        let run = record_scenario(&inputs, &path);
        run.recording.expect("recording");
        let bytes = std::fs::read(&path).expect("read");
        rechunk(&bytes)
    })
}

/// `bytes` written again with chunks of [`SMALL_CHUNK`], keeping a few messages per topic.
fn rechunk(bytes: &[u8]) -> Vec<u8> {
    let summary = Summary::read(bytes).expect("summary").expect("a summary");
    let options = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(1)
        .compression_threads(0)
        .chunk_size(Some(SMALL_CHUNK));
    let mut w = Writer::with_options(Cursor::new(Vec::new()), options).expect("writer");
    for index in &summary.attachment_indexes {
        let a = mcap::read::attachment(bytes, index).expect("attachment");
        w.attach(&a).expect("attach");
    }
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(bytes, index).expect("metadata");
        w.write_metadata(&m).expect("metadata");
    }
    let mut per_topic: HashMap<String, usize> = HashMap::new();
    for message in mcap::MessageStream::new(bytes).expect("stream") {
        let message = message.expect("message");
        let n = per_topic.entry(message.channel.topic.clone()).or_default();
        *n += 1;
        if *n <= 12 {
            w.write(&message).expect("write");
        }
    }
    w.finish().expect("finish");
    w.into_inner().into_inner()
}

/// Where each top-level record starts, with its length field's offset.
fn records(bytes: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut at = mcap::MAGIC.len();
    while at + 9 <= bytes.len() {
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().expect("8 bytes"));
        out.push((at, len as usize));
        let Some(next) = (at + 9).checked_add(len as usize) else {
            break;
        };
        at = next;
    }
    out
}

/// Cases running now, by thread: the watchdog ends the process if one runs past the limit.
fn running() -> &'static Mutex<HashMap<ThreadId, (Instant, String)>> {
    static RUNNING: OnceLock<Mutex<HashMap<ThreadId, (Instant, String)>>> = OnceLock::new();
    RUNNING.get_or_init(|| {
        std::thread::spawn(|| loop {
            std::thread::sleep(Duration::from_millis(250));
            let over = running()
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .values()
                .find(|(start, _)| start.elapsed() > CASE_LIMIT)
                .map(|(_, what)| what.clone());
            if let Some(what) = over {
                eprintln!("a case ran for more than {CASE_LIMIT:?}: {what}");
                std::process::abort();
            }
        });
        Mutex::new(HashMap::new())
    })
}

/// What a mutated input may read as, besides an error.
#[derive(Clone, Copy)]
enum Expect {
    /// Cut only: what it gives is the start of the small recording, unchanged.
    Prefix,
    /// Damaged: read as a finished file only if what it holds is unchanged (damage never
    /// changes what is read silently; a file read as cut may be anything recovered).
    Unchanged,
    /// Anything.
    Any,
}

/// The small recording as read.
fn original() -> &'static Recording {
    static ORIGINAL: OnceLock<Recording> = OnceLock::new();
    ORIGINAL
        .get_or_init(|| Recording::from_bytes(small().clone(), Path::new(INPUT)).expect("valid"))
}

/// Reads one mutated input: an error must name it; a recording it gives must read again as a
/// finished file, and its topics must decode or fail cleanly.
fn read_case(bytes: Vec<u8>, what: &str, expect: Expect) -> Result<(), TestCaseError> {
    let id = std::thread::current().id();
    running()
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .insert(id, (Instant::now(), what.to_string()));
    let result = Recording::from_bytes(bytes, Path::new(INPUT));
    let checked = match result {
        Err(error) => {
            let text = error.to_string();
            prop_assert!(text.contains(INPUT), "{what}: {text}");
            Ok(())
        }
        Ok(recording) => {
            let whole = original();
            match expect {
                Expect::Prefix => {
                    let n = recording.decisions.len();
                    prop_assert!(n <= whole.decisions.len(), "{what}");
                    prop_assert!(recording.decisions[..] == whole.decisions[..n], "{what}");
                    prop_assert!(
                        recording
                            .attachments
                            .iter()
                            .all(|(k, v)| whole.attachments.get(k) == Some(v)),
                        "{what}"
                    );
                }
                Expect::Unchanged if recording.completeness == logs::Completeness::Finished => {
                    prop_assert!(recording.decisions == whole.decisions, "{what}");
                    prop_assert!(recording.topics == whole.topics, "{what}");
                    prop_assert!(recording.attachments == whole.attachments, "{what}");
                    prop_assert!(recording.metadata == whole.metadata, "{what}");
                }
                Expect::Unchanged | Expect::Any => {}
            }
            for topic in recording.topics.keys() {
                let _ = recording.decode_topic::<FieldState>(topic);
            }
            let again = Recording::from_bytes(recording.bytes().to_vec(), Path::new(INPUT));
            prop_assert!(
                again.is_ok(),
                "{what}: the readable bytes do not read: {again:?}"
            );
            Ok(())
        }
    };
    running()
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .remove(&id);
    checked
}

#[test]
fn the_small_recording_reads_whole() {
    let bytes = small();
    let r = Recording::from_bytes(bytes.clone(), Path::new(INPUT)).expect("valid");
    assert_eq!(r.completeness, logs::Completeness::Finished);
    assert!(r.index().expect("index").chunks >= 3, "several chunks");
    assert!(!r.decisions.is_empty());
    assert!(r.inputs().is_ok());
}

/// An offset of every kind: a record's start, its length field, its body's start, middle and
/// last byte, each shifted a little; or anywhere.
fn offset() -> impl Strategy<Value = usize> {
    let bytes = small();
    let marks: Vec<usize> = records(bytes)
        .iter()
        .flat_map(|&(at, len)| [at, at + 1, at + 9, at + 9 + len / 2, at + 8 + len])
        .chain([0, 4, 8, bytes.len() - 8, bytes.len() - 1])
        .collect();
    prop_oneof![
        (prop::sample::select(marks), -3i64..=3).prop_map(|(m, d)| (m as i64 + d).max(0) as usize),
        0..bytes.len(),
    ]
    .prop_map(move |o| o.min(bytes.len()))
}

proptest! {
    #![proptest_config(Config { cases: TRUNCATIONS, failure_persistence: None, ..Config::default() })]
    #[test]
    fn truncated_anywhere(at in offset()) {
        read_case(small()[..at].to_vec(), &format!("truncated at {at}"), Expect::Prefix)?;
    }
}

proptest! {
    #![proptest_config(Config { cases: FLIPS, failure_persistence: None, ..Config::default() })]
    #[test]
    fn bits_flipped(
        flips in prop::collection::vec((0usize..1 << 24, 0u8..8), 1..12),
        cut in prop::option::of(offset()),
    ) {
        let mut bytes = small().clone();
        for &(at, bit) in &flips {
            let at = at % bytes.len();
            bytes[at] ^= 1 << bit;
        }
        if let Some(cut) = cut {
            bytes.truncate(cut);
        }
        read_case(bytes, &format!("flips {flips:?}, cut {cut:?}"), Expect::Unchanged)?;
    }
}

proptest! {
    #![proptest_config(Config { cases: HUGE_LENGTHS, failure_persistence: None, ..Config::default() })]
    #[test]
    fn huge_length_fields(
        record in any::<prop::sample::Index>(),
        field in 0usize..24,
        wide in any::<bool>(),
        value in prop_oneof![
            Just(u64::MAX), Just(u64::MAX - 8), Just(1u64 << 63), Just(1u64 << 40),
            Just(1u64 << 32), Just(u32::MAX as u64), Just(1u64 << 31), Just(1 << 24), Just(0),
            any::<u64>(),
        ],
        cut in prop::option::of(offset()),
    ) {
        let mut bytes = small().clone();
        let list = records(&bytes);
        let (at, _) = list[record.index(list.len())];
        // Field 0 is the record's own length; then every 4 bytes of its first 92.
        let pos = if field == 0 { at + 1 } else { at + 9 + 4 * (field - 1) };
        let width = if wide || field == 0 { 8 } else { 4 };
        if pos + width <= bytes.len() {
            bytes[pos..pos + width].copy_from_slice(&value.to_le_bytes()[..width]);
        }
        if let Some(cut) = cut {
            bytes.truncate(cut);
        }
        read_case(bytes, &format!("{value:#x} ({width} bytes) at {pos}, cut {cut:?}"), Expect::Unchanged)?;
    }
}

proptest! {
    #![proptest_config(Config { cases: RANDOM, failure_persistence: None, ..Config::default() })]
    #[test]
    fn random_bytes(
        kind in 0u8..4,
        body in prop::collection::vec(any::<u8>(), 0..4096),
        keep in 0usize..4096,
    ) {
        let magic = mcap::MAGIC;
        let bytes = match kind {
            0 => body,
            1 => [magic, &body].concat(),
            2 => [magic, &body, magic].concat(),
            // A valid start, then noise.
            _ => [&small()[..keep.min(small().len())], &body].concat(),
        };
        read_case(bytes, &format!("random bytes of kind {kind}"), Expect::Any)?;
    }
}
