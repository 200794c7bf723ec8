//! Structured mutations of JSON documents (included by path, beside `common.rs`): a node of the
//! tree removed, replaced by a value of another type, a non-finite or huge number, deep
//! nesting or a huge array, an unknown key added, an element repeated.
#![allow(dead_code)]

use proptest::prelude::*;
use serde_json::{Map, Value};

/// Stands for a bare token in the tree; replaced in the serialized text by `NONFINITE[param]`.
const MARKER: &str = "\u{1}fuzz-token:";

/// Bare tokens only the text can hold (other tools write them; JSON has no such numbers).
const NONFINITE: [&str; 5] = ["NaN", "Infinity", "-Infinity", "1e999", "-2e400"];

/// One structured edit: which node (an index into the nodes), what to do, a parameter.
#[derive(Debug, Clone, Copy)]
pub struct JsonEdit {
    node: u32,
    op: u8,
    param: u32,
}

/// 1 to 4 structured edits.
pub fn json_edits() -> impl Strategy<Value = Vec<JsonEdit>> {
    prop::collection::vec(
        (any::<u32>(), 0u8..10, any::<u32>()).prop_map(|(node, op, param)| JsonEdit {
            node,
            op,
            param,
        }),
        1..5,
    )
}

/// Every node's path, as JSON pointers.
fn pointers(value: &Value, here: String, out: &mut Vec<String>) {
    match value {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                pointers(item, format!("{here}/{i}"), out);
            }
        }
        Value::Object(map) => {
            for (k, item) in map {
                let key = k.replace('~', "~0").replace('/', "~1");
                pointers(item, format!("{here}/{key}"), out);
            }
        }
        _ => {}
    }
    out.push(here);
}

/// A replacement value of another type or an unusable number.
fn special(param: u32) -> Value {
    match param % 16 {
        0 => Value::Null,
        1 => Value::Bool(param % 32 < 16),
        2 => Value::String("x".into()),
        3 => Value::from(-1),
        4 => Value::from(u64::MAX),
        5 => Value::from(i64::MIN),
        6 => Value::from(1e308),
        7 => Value::from(0),
        8 => Value::from(0.5),
        9 => Value::String(format!("{MARKER}{}", param as usize % NONFINITE.len())),
        10 => Value::Array(vec![]),
        11 => Value::Object(Map::new()),
        12 => {
            let mut v = Value::from(1);
            for _ in 0..(param % 300) {
                v = Value::Array(vec![v]);
            }
            v
        }
        13 => Value::Array(vec![Value::from(0); 1 + (param % 1000) as usize]),
        14 => Value::from(1e-300),
        _ => Value::String("a".repeat((param % 10_000) as usize)),
    }
}

/// The same content as another type: a number as a string, a string as a number, an array as
/// an object and back.
fn swapped(value: &Value) -> Value {
    match value {
        Value::Number(n) => Value::String(n.to_string()),
        Value::String(s) => s
            .parse::<f64>()
            .ok()
            .and_then(|x| serde_json::Number::from_f64(x).map(Value::Number))
            .unwrap_or(Value::from(s.len())),
        Value::Array(items) => Value::Object(
            items
                .iter()
                .enumerate()
                .map(|(i, v)| (i.to_string(), v.clone()))
                .collect(),
        ),
        Value::Object(map) => Value::Array(map.values().cloned().collect()),
        Value::Bool(b) => Value::from(u8::from(*b)),
        Value::Null => Value::Bool(false),
    }
}

/// `edits` applied to `value`.
pub fn apply_json(value: &mut Value, edits: &[JsonEdit]) {
    for e in edits {
        let mut nodes = Vec::new();
        pointers(value, String::new(), &mut nodes);
        let pointer = nodes[e.node as usize % nodes.len()].clone();
        let (parent, last) = match pointer.rfind('/') {
            Some(i) => (pointer[..i].to_string(), pointer[i + 1..].to_string()),
            None => (String::new(), String::new()),
        };
        match e.op {
            // Removed from its parent.
            0 if !pointer.is_empty() => match value.pointer_mut(&parent) {
                Some(Value::Object(map)) => {
                    map.remove(&last.replace("~1", "/").replace("~0", "~"));
                }
                Some(Value::Array(items)) => {
                    if let Ok(i) = last.parse::<usize>() {
                        if i < items.len() {
                            items.remove(i);
                        }
                    }
                }
                _ => {}
            },
            // Replaced by a special value.
            0..=3 => {
                if let Some(v) = value.pointer_mut(&pointer) {
                    *v = special(e.param);
                }
            }
            // Its type swapped.
            4 => {
                if let Some(v) = value.pointer_mut(&pointer) {
                    *v = swapped(v);
                }
            }
            // An unknown key added (to an object), or the element repeated (in an array).
            5 | 6 => match value.pointer_mut(&pointer) {
                Some(Value::Object(map)) => {
                    map.insert(format!("unknown_{}", e.param % 4), special(e.param >> 4));
                }
                Some(Value::Array(items)) if !items.is_empty() => {
                    let i = e.param as usize % items.len();
                    let copy = items[i].clone();
                    let times = 1 + (e.param >> 8) as usize % 3;
                    for _ in 0..times {
                        items.insert(i, copy.clone());
                    }
                }
                _ => {}
            },
            // A number nudged: its sign flipped, scaled up, or made integral.
            7 => {
                if let Some(v) = value.pointer_mut(&pointer) {
                    if let Some(x) = v.as_f64() {
                        let y = match e.param % 4 {
                            0 => -x,
                            1 => x * 1e6,
                            2 => x.round(),
                            _ => x + 1.0,
                        };
                        if let Some(n) = serde_json::Number::from_f64(y) {
                            *v = Value::Number(n);
                        }
                    }
                }
            }
            // The whole node repeated as a huge array.
            8 => {
                if let Some(v) = value.pointer_mut(&pointer) {
                    let n = 1 + (e.param % 100) as usize;
                    *v = Value::Array(vec![v.clone(); n]);
                }
            }
            // A sibling key renamed (a misspelt key).
            _ => {
                if let Some(Value::Object(map)) = value.pointer_mut(&parent) {
                    let key = last.replace("~1", "/").replace("~0", "~");
                    if let Some(v) = map.remove(&key) {
                        map.insert(format!("{key}_"), v);
                    }
                }
            }
        }
    }
}

/// The value as text, compact or pretty, with the markers turned into bare tokens.
pub fn to_text(value: &Value, pretty: bool) -> String {
    let text = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    }
    .unwrap_or_default();
    let mut out = text;
    for (i, token) in NONFINITE.iter().enumerate() {
        out = out.replace(&format!("\"\\u0001fuzz-token:{i}\""), token);
    }
    out
}

/// A seed (parsed JSON) with structured edits, as text.
pub fn mutated_json(seeds: Vec<Value>) -> impl Strategy<Value = String> {
    (0..seeds.len(), json_edits(), any::<bool>()).prop_map(move |(i, edits, pretty)| {
        let mut value = seeds[i].clone();
        apply_json(&mut value, &edits);
        to_text(&value, pretty)
    })
}
