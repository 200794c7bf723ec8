//! Parsing JSON text that other tools may have written with bare `NaN`, `Infinity` or numbers
//! beyond f64, so that validators can name the offending key instead of failing to parse.
//!
//! Such tokens (outside strings) are replaced by a sentinel string before parsing; a validator
//! that meets the sentinel where a number belongs reports it as non-finite.

use serde_json::Value;

/// Start of every sentinel; the NUL makes a clash with a real string practically impossible.
const SENTINEL_PREFIX: &str = "\u{0}neatfield-non-finite:";

/// The same prefix as it must be spelled inside JSON text.
const SENTINEL_PREFIX_JSON: &str = "\\u0000neatfield-non-finite:";

/// Bare words that Python's `json` (among others) writes for non-finite floats.
const BARE_WORDS: [&str; 3] = ["-Infinity", "Infinity", "NaN"];

/// Parses `text`, turning non-finite number tokens into sentinels. On failure, returns the
/// problem message, with line and column pointing into the original text.
pub(crate) fn parse(text: &str) -> Result<Value, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let (sanitized, shifts) = sanitize(text);
    serde_json::from_str(&sanitized).map_err(|e| describe_error(&e, &shifts))
}

/// The original token (`NaN`, `Infinity`, `-Infinity`, or an overflowing number such as `1e999`)
/// if `value` is a sentinel.
pub(crate) fn non_finite(value: &Value) -> Option<&str> {
    value.as_str().and_then(|s| s.strip_prefix(SENTINEL_PREFIX))
}

/// Why a non-finite token is unusable, for messages: "is NaN" or "is 1e999, too large for f64".
pub(crate) fn non_finite_reason(token: &str) -> String {
    if BARE_WORDS.contains(&token) {
        format!("is {token}; numbers must be finite")
    } else {
        format!("is {token}, too large for a 64-bit float; numbers must be finite")
    }
}

/// A replacement made on one line: from `column` (in the sanitized text) on, columns are `grew`
/// bytes further right than in the original.
#[derive(Debug, Clone, Copy)]
struct Shift {
    line: usize,
    column: usize,
    grew: usize,
}

/// Replaces non-finite tokens outside strings by sentinel strings, recording where text grew.
fn sanitize(text: &str) -> (String, Vec<Shift>) {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut shifts = Vec::new();
    let (mut line, mut line_start) = (1usize, 0usize);
    let (mut in_string, mut escaped) = (false, false);
    let mut copied = 0;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' {
            line += 1;
            line_start = out.len() + (i + 1 - copied);
        }
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
            i += 1;
            continue;
        }
        if b == b'"' {
            in_string = true;
            i += 1;
            continue;
        }
        let token = if b == b'-' || b == b'N' || b == b'I' || b.is_ascii_digit() {
            non_finite_token(text, i)
        } else {
            None
        };
        match token {
            Some(len) => {
                out.push_str(&text[copied..i]);
                let replacement = format!("\"{SENTINEL_PREFIX_JSON}{}\"", &text[i..i + len]);
                out.push_str(&replacement);
                shifts.push(Shift {
                    line,
                    column: out.len() - line_start,
                    grew: replacement.len() - len,
                });
                i += len;
                copied = i;
            }
            None => i += number_len(bytes, i).max(1),
        }
    }
    out.push_str(&text[copied..]);
    (out, shifts)
}

/// Length of the non-finite token starting at `start`, if there is one.
fn non_finite_token(text: &str, start: usize) -> Option<usize> {
    let rest = &text[start..];
    let before_ok = start == 0 || !is_word_byte(text.as_bytes()[start - 1]);
    for word in BARE_WORDS {
        if rest.starts_with(word)
            && before_ok
            && !rest[word.len()..].bytes().next().is_some_and(is_word_byte)
        {
            return Some(word.len());
        }
    }
    let len = number_len(text.as_bytes(), start);
    let number = &rest[..len];
    // Only tokens Rust reads as numbers and that overflow to infinity; malformed ones are left
    // for the JSON parser to report with their position.
    match number.parse::<f64>() {
        Ok(v) if len > 0 && v.is_infinite() && before_ok => Some(len),
        _ => None,
    }
}

/// Length of the run of number characters starting at `start` (0 if none).
fn number_len(bytes: &[u8], start: usize) -> usize {
    bytes[start..]
        .iter()
        .take_while(|b| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E'))
        .count()
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b == b'.'
}

/// The parser's message, with its column moved back to the original text.
fn describe_error(error: &serde_json::Error, shifts: &[Shift]) -> String {
    let (line, column) = (error.line(), error.column());
    let full = error.to_string();
    let message = full
        .strip_suffix(&format!(" at line {line} column {column}"))
        .unwrap_or(&full);
    if line == 0 {
        return format!("not JSON: {message}");
    }
    let grew: usize = shifts
        .iter()
        .filter(|s| s.line == line && s.column <= column)
        .map(|s| s.grew)
        .sum();
    format!(
        "not JSON: {message} at line {line} column {}",
        column.saturating_sub(grew)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_non_finite_words_become_sentinels() {
        let v = parse(r#"{"a": NaN, "b": [Infinity, -Infinity], "c": "NaN", "d": 1e999, "e": -2e400, "f": 1.5}"#)
            .expect("parses");
        assert_eq!(non_finite(&v["a"]), Some("NaN"));
        assert_eq!(non_finite(&v["b"][0]), Some("Infinity"));
        assert_eq!(non_finite(&v["b"][1]), Some("-Infinity"));
        assert_eq!(v["c"], Value::String("NaN".into()));
        assert_eq!(non_finite(&v["d"]), Some("1e999"));
        assert_eq!(non_finite(&v["e"]), Some("-2e400"));
        assert_eq!(v["f"], serde_json::json!(1.5));
    }

    #[test]
    fn words_inside_strings_and_escapes_are_left_alone() {
        let v = parse(r#"{"a\"NaN": "x \" NaN Infinity", "b": "\\", "c": NaN}"#).expect("parses");
        assert_eq!(v["a\"NaN"], Value::String("x \" NaN Infinity".into()));
        assert_eq!(non_finite(&v["c"]), Some("NaN"));
    }

    #[test]
    fn error_columns_point_into_the_original_text() {
        // The stray `x` is at column 15 of line 2 in the original (1-based, after NaN).
        let text = "{\n  \"a\": NaN, x\n}";
        let message = parse(text).expect_err("invalid");
        assert!(message.starts_with("not JSON: "), "{message}");
        let plain = serde_json::from_str::<Value>("{\n  \"a\": 0.0, x\n}").expect_err("invalid");
        assert!(
            message.ends_with(&format!("line 2 column {}", plain.column())),
            "{message} vs {plain}"
        );
    }

    #[test]
    fn misspelt_words_are_parse_errors() {
        assert!(parse("[NaNa]").is_err());
        assert!(parse("[nan]").is_err());
        assert!(parse("[-]").is_err());
        assert!(parse("\u{feff}[1]").is_ok());
    }
}
