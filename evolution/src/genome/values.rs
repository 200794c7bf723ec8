//! Reading typed values out of a parsed JSON object while collecting every problem, each
//! message naming its owner (a field, a coupling, an element) and the key.

use serde_json::{Map, Value};

use crate::genome::text;

/// Problems found so far, in the order they were found.
#[derive(Debug, Default)]
pub(crate) struct Problems(Vec<String>);

impl Problems {
    /// Records a problem of `owner` (empty owner: a problem of the whole file).
    pub(crate) fn add(&mut self, owner: &str, message: impl AsRef<str>) {
        if owner.is_empty() {
            self.0.push(message.as_ref().to_string());
        } else {
            self.0.push(format!("{owner}: {}", message.as_ref()));
        }
    }

    /// Whether no problem was found.
    pub(crate) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The messages.
    pub(crate) fn into_vec(self) -> Vec<String> {
        self.0
    }
}

/// What a number must satisfy beyond being finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sign {
    /// Any finite value.
    Any,
    /// Strictly positive.
    Positive,
}

/// Checks a number already read; shared by the file reader and the in-memory validator so both
/// word the same rule the same way.
pub(crate) fn check_number(
    owner: &str,
    key: &str,
    value: f64,
    sign: Sign,
    problems: &mut Problems,
) -> bool {
    if value.is_nan() {
        problems.add(owner, format!("`{key}` is NaN; numbers must be finite"));
    } else if value.is_infinite() {
        problems.add(owner, format!("`{key}` is {value}; numbers must be finite"));
    } else if sign == Sign::Positive && value <= 0.0 {
        problems.add(owner, format!("`{key}` must be positive, got {value}"));
    } else {
        return true;
    }
    false
}

/// Short description of a JSON value for "got ..." in messages.
pub(crate) fn describe(value: &Value) -> String {
    if let Some(token) = text::non_finite(value) {
        return token.to_string();
    }
    match value {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) if s.chars().count() > 40 => {
            format!(
                "the string \"{}...\"",
                s.chars().take(40).collect::<String>()
            )
        }
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(_) => "an array".into(),
        Value::Object(_) => "an object".into(),
    }
}

/// An object being read: its owner label, the path prefix of its keys, and the keys.
pub(crate) struct Object<'a> {
    /// Who the object belongs to, e.g. "fields[0] (id 1)".
    pub(crate) owner: &'a str,
    /// Prefix of key names in messages, e.g. "kernel." for a field's kernel.
    pub(crate) prefix: &'a str,
    /// The keys and values.
    pub(crate) map: &'a Map<String, Value>,
}

impl<'a> Object<'a> {
    /// The value at `key`, reporting it missing.
    pub(crate) fn get(&self, key: &str, problems: &mut Problems) -> Option<&'a Value> {
        let value = self.map.get(key);
        if value.is_none() {
            problems.add(self.owner, format!("missing key `{}{key}`", self.prefix));
        }
        value
    }

    /// Reports every key not in `allowed`.
    pub(crate) fn reject_unknown(&self, allowed: &[&str], what: &str, problems: &mut Problems) {
        for key in self.map.keys().filter(|k| !allowed.contains(&k.as_str())) {
            problems.add(
                self.owner,
                format!(
                    "unknown key `{}{key}` ({what} has: {})",
                    self.prefix,
                    allowed.join(", ")
                ),
            );
        }
    }

    /// A finite number at `key`, also checked against `sign`.
    pub(crate) fn number(&self, key: &str, sign: Sign, problems: &mut Problems) -> Option<f64> {
        let value = self.get(key, problems)?;
        let path = format!("{}{key}", self.prefix);
        if let Some(token) = text::non_finite(value) {
            problems.add(
                self.owner,
                format!("`{path}` {}", text::non_finite_reason(token)),
            );
            return None;
        }
        let Some(number) = value.as_f64() else {
            problems.add(
                self.owner,
                format!("`{path}` must be a number, got {}", describe(value)),
            );
            return None;
        };
        check_number(self.owner, &path, number, sign, problems).then_some(number)
    }

    /// A non-negative integer at `key`, at most `max`.
    pub(crate) fn integer(&self, key: &str, max: u64, problems: &mut Problems) -> Option<u64> {
        let value = self.get(key, problems)?;
        integer_value(
            self.owner,
            &format!("{}{key}", self.prefix),
            value,
            max,
            problems,
        )
    }

    /// A boolean at `key`.
    pub(crate) fn boolean(&self, key: &str, problems: &mut Problems) -> Option<bool> {
        let value = self.get(key, problems)?;
        let b = value.as_bool();
        if b.is_none() {
            problems.add(
                self.owner,
                format!(
                    "`{}{key}` must be true or false, got {}",
                    self.prefix,
                    describe(value)
                ),
            );
        }
        b
    }

    /// A string at `key`.
    pub(crate) fn string(&self, key: &str, problems: &mut Problems) -> Option<&'a str> {
        let value = self.get(key, problems)?;
        let s = value.as_str().filter(|_| text::non_finite(value).is_none());
        if s.is_none() {
            problems.add(
                self.owner,
                format!(
                    "`{}{key}` must be a string, got {}",
                    self.prefix,
                    describe(value)
                ),
            );
        }
        s
    }

    /// An object at `key`.
    pub(crate) fn object(
        &self,
        key: &str,
        problems: &mut Problems,
    ) -> Option<&'a Map<String, Value>> {
        let value = self.get(key, problems)?;
        let m = value.as_object();
        if m.is_none() {
            problems.add(
                self.owner,
                format!(
                    "`{}{key}` must be an object, got {}",
                    self.prefix,
                    describe(value)
                ),
            );
        }
        m
    }
}

/// 2^64: floats from here up do not fit a u64.
const U64_LIMIT: f64 = 18_446_744_073_709_551_616.0;

/// A non-negative integer, at most `max`; `path` names it in messages.
pub(crate) fn integer_value(
    owner: &str,
    path: &str,
    value: &Value,
    max: u64,
    problems: &mut Problems,
) -> Option<u64> {
    if let Some(token) = text::non_finite(value) {
        problems.add(
            owner,
            format!("`{path}` {}", text::non_finite_reason(token)),
        );
        return None;
    }
    match (value.as_u64(), value.as_f64()) {
        (Some(n), _) if n <= max => Some(n),
        (Some(n), _) => {
            problems.add(
                owner,
                format!("`{path}` = {n} is too large (at most {max})"),
            );
            None
        }
        // Integral floats (such as 5.0, which some tools write) are read as integers.
        (None, Some(x))
            if x.fract() == 0.0 && (0.0..U64_LIMIT).contains(&x) && (x as u64) <= max =>
        {
            Some(x as u64)
        }
        (None, Some(x)) if x.fract() == 0.0 && x > 0.0 => {
            problems.add(
                owner,
                format!("`{path}` = {x} is too large (at most {max})"),
            );
            None
        }
        _ => {
            problems.add(
                owner,
                format!(
                    "`{path}` must be a non-negative integer, got {}",
                    describe(value)
                ),
            );
            None
        }
    }
}

/// Reports every non-finite sentinel inside `value`; `path` is its key path.
pub(crate) fn report_non_finite(owner: &str, path: &str, value: &Value, problems: &mut Problems) {
    match value {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                report_non_finite(owner, &format!("{path}[{i}]"), item, problems);
            }
        }
        Value::Object(map) => {
            for (key, item) in map {
                report_non_finite(owner, &format!("{path}.{key}"), item, problems);
            }
        }
        _ => {
            if let Some(token) = text::non_finite(value) {
                problems.add(
                    owner,
                    format!("`{path}` {}", text::non_finite_reason(token)),
                );
            }
        }
    }
}
