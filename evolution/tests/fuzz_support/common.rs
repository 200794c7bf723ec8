//! Shared by the fuzz tests of every crate (each includes this file by path): the proptest
//! configuration, a time bound for every case, and mutations of valid text and random bytes.
#![allow(dead_code)]

use std::panic::{self, AssertUnwindSafe};
use std::sync::mpsc;
use std::thread;
use std::time::Duration;

use proptest::prelude::*;
use proptest::test_runner::Config;

/// Cases per parser (issue 35: at least 10,000).
pub const CASES: u32 = 10_000;

/// A case that has not answered by then hangs: a bound to catch hangs, far above any real parse.
pub const HANG_BOUND: Duration = Duration::from_secs(5);

/// Shrinking a failure is worth a few hundred tries, not the run's whole time.
const MAX_SHRINK_ITERS: u32 = 512;

/// 10,000 cases, nothing written into the tree (no failure persistence).
pub fn config() -> Config {
    Config {
        cases: CASES,
        failure_persistence: None,
        max_shrink_iters: MAX_SHRINK_ITERS,
        ..Config::default()
    }
}

/// Runs `f` on its own thread and returns its answer; a panic or no answer within
/// [`HANG_BOUND`] fails the case, naming `what`.
pub fn bounded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let worker = thread::Builder::new()
        .name("fuzz case".into())
        .spawn(move || {
            let answer = panic::catch_unwind(AssertUnwindSafe(f));
            let _ = tx.send(answer);
        })
        .expect("a thread for the case");
    match rx.recv_timeout(HANG_BOUND) {
        Ok(Ok(answer)) => {
            let _ = worker.join();
            answer
        }
        Ok(Err(payload)) => {
            let message = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{what}: the parser panicked: {message}")
        }
        // The hung thread is left behind: the test fails anyway.
        Err(_) => panic!("{what}: no answer within {HANG_BOUND:?}, a hang"),
    }
}

/// Tokens spliced into text: non-finite and huge numbers, wrong types, broken syntax and deep
/// nesting, in the spellings of both JSON and TOML.
pub const TOKENS: [&str; 44] = [
    "NaN",
    "Infinity",
    "-Infinity",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1e999",
    "-1e999",
    "1e308",
    "1.7976931348623157e308",
    "5e-324",
    "18446744073709551616",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "-1",
    "0",
    "-0.0",
    "1e6",
    "1000000000",
    "0.000001",
    "\"\"",
    "\"x\"",
    "null",
    "true",
    "[]",
    "{}",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "=",
    "\"",
    "\\",
    "\u{0}",
    "\u{feff}",
    "\n[unknown]\nkey = 1\n",
    "\nunknown_key = 1\n",
    "'''",
    "\"\"\"",
];

/// One edit of a text: what to do, where (a fraction of the length), and a parameter.
#[derive(Debug, Clone, Copy)]
pub struct TextEdit {
    op: u8,
    at: u32,
    param: u32,
}

/// Edits of a text: 1 to 4 of them.
pub fn text_edits() -> impl Strategy<Value = Vec<TextEdit>> {
    prop::collection::vec(
        (0u8..8, any::<u32>(), any::<u32>()).prop_map(|(op, at, param)| TextEdit { op, at, param }),
        1..5,
    )
}

/// Position `at` (a fraction of u32) in `len`.
fn position(at: u32, len: usize) -> usize {
    ((at as u64 * (len as u64 + 1)) >> 32) as usize
}

/// Nesting `depth` deep: `[[[...]]]` or `{"a":{"a":...}}` (JSON) or `a = [[...]]` shapes.
fn nesting(param: u32) -> String {
    let depth = 8 + (param % 400) as usize;
    if param.is_multiple_of(2) {
        format!("{}{}", "[".repeat(depth), "]".repeat(depth))
    } else {
        format!("{}1{}", "{\"a\":".repeat(depth), "}".repeat(depth))
    }
}

/// `edits` applied to the bytes of `text`, read back as text (a broken UTF-8 sequence becomes
/// U+FFFD, as the parsers take text).
pub fn apply_text(text: &str, edits: &[TextEdit]) -> String {
    String::from_utf8_lossy(&apply_bytes(text.as_bytes(), edits)).into_owned()
}

/// `edits` applied to `bytes`.
pub fn apply_bytes(bytes: &[u8], edits: &[TextEdit]) -> Vec<u8> {
    let mut bytes = bytes.to_vec();
    for e in edits {
        let len = bytes.len();
        let at = position(e.at, len).min(len);
        match e.op {
            // Truncation.
            0 => bytes.truncate(at),
            // A bit flipped.
            1 if len > 0 => {
                let i = at.min(len - 1);
                bytes[i] ^= 1 << (e.param % 8);
            }
            // A range deleted.
            2 => {
                let end = (at + (e.param % 64) as usize).min(len);
                bytes.drain(at..end);
            }
            // A range repeated.
            3 => {
                let end = (at + 1 + (e.param % 256) as usize).min(len);
                let copy = bytes[at..end].to_vec();
                let times = 1 + (e.param >> 8) % 4;
                for _ in 0..times {
                    bytes.splice(at..at, copy.iter().copied());
                }
            }
            // Deep nesting.
            4 => {
                bytes.splice(at..at, nesting(e.param).into_bytes());
            }
            // The number at (or after) the position replaced by a token.
            5 => {
                let start = (at..len).find(|&i| bytes[i].is_ascii_digit()).unwrap_or(at);
                let end = (start..len)
                    .find(|&i| !matches!(bytes[i], b'0'..=b'9' | b'.' | b'e' | b'E' | b'-' | b'+'))
                    .unwrap_or(len);
                let token = TOKENS[e.param as usize % TOKENS.len()];
                bytes.splice(start..end, token.bytes());
            }
            // A token inserted.
            _ => {
                let token = TOKENS[e.param as usize % TOKENS.len()];
                bytes.splice(at..at, token.bytes());
            }
        }
    }
    bytes
}

/// Random bytes read as text.
pub fn random_text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..512)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        // Mostly the formats' own characters, so that random text often gets past the first byte.
        "[\\[\\]{}:,=\"'a-z0-9_. \n#+-]{0,300}",
    ]
}

/// A seed from `seeds` with text edits.
pub fn mutated_text(seeds: Vec<String>) -> impl Strategy<Value = String> {
    (0..seeds.len(), text_edits()).prop_map(move |(i, edits)| apply_text(&seeds[i], &edits))
}
