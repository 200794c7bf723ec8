//! Structured mutations of TOML documents (included by path, beside `common.rs`): a key
//! removed, a value replaced by another type, a non-finite or huge number, deep nesting or a
//! huge array, an unknown key added, an element repeated.
#![allow(dead_code)]

use proptest::prelude::*;
use toml::{Table, Value};

/// One structured edit: which node (an index into the nodes), what to do, a parameter.
#[derive(Debug, Clone, Copy)]
pub struct TomlEdit {
    node: u32,
    op: u8,
    param: u32,
}

/// 1 to 4 structured edits.
pub fn toml_edits() -> impl Strategy<Value = Vec<TomlEdit>> {
    prop::collection::vec(
        (any::<u32>(), 0u8..10, any::<u32>()).prop_map(|(node, op, param)| TomlEdit {
            node,
            op,
            param,
        }),
        1..5,
    )
}

/// A step of a path into the tree.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn paths(value: &Value, here: Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let mut p = here.clone();
                p.push(Step::Index(i));
                paths(item, p, out);
            }
        }
        Value::Table(map) => {
            for (k, item) in map {
                let mut p = here.clone();
                p.push(Step::Key(k.clone()));
                paths(item, p, out);
            }
        }
        _ => {}
    }
    out.push(here);
}

fn get_mut<'a>(value: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut v = value;
    for step in path {
        v = match (step, v) {
            (Step::Key(k), Value::Table(map)) => map.get_mut(k)?,
            (Step::Index(i), Value::Array(items)) => items.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

/// A replacement value of another type or an unusable number.
fn special(param: u32) -> Value {
    match param % 16 {
        0 => Value::Float(f64::NAN),
        1 => Value::Boolean(param % 32 < 16),
        2 => Value::String("x".into()),
        3 => Value::Integer(-1),
        4 => Value::Integer(i64::MAX),
        5 => Value::Integer(i64::MIN),
        6 => Value::Float(1e308),
        7 => Value::Integer(0),
        8 => Value::Float(f64::INFINITY),
        9 => Value::Float(f64::NEG_INFINITY),
        10 => Value::Array(vec![]),
        11 => Value::Table(Table::new()),
        12 => {
            let mut v = Value::Integer(1);
            for _ in 0..(param % 300) {
                v = Value::Array(vec![v]);
            }
            v
        }
        13 => Value::Array(vec![Value::Integer(0); 1 + (param % 1000) as usize]),
        14 => Value::Float(1e-300),
        _ => Value::Integer(1_000_000_000_000),
    }
}

fn swapped(value: &Value) -> Value {
    match value {
        Value::Integer(n) => Value::String(n.to_string()),
        Value::Float(x) => Value::Integer(*x as i64),
        Value::String(s) => Value::Float(s.len() as f64),
        Value::Boolean(b) => Value::Integer(i64::from(*b)),
        Value::Array(items) => Value::Table(
            items
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("k{i}"), v.clone()))
                .collect(),
        ),
        Value::Table(map) => Value::Array(map.values().cloned().collect()),
        Value::Datetime(_) => Value::Integer(0),
    }
}

/// `edits` applied to `value` (a table).
pub fn apply_toml(value: &mut Value, edits: &[TomlEdit]) {
    for e in edits {
        let mut all = Vec::new();
        paths(value, Vec::new(), &mut all);
        let path = all[e.node as usize % all.len()].clone();
        let (parent, last) = match path.split_last() {
            Some((last, parent)) => (parent.to_vec(), Some(last.clone())),
            None => (Vec::new(), None),
        };
        match e.op {
            0 => match (get_mut(value, &parent), &last) {
                (Some(Value::Table(map)), Some(Step::Key(k))) => {
                    map.remove(k);
                }
                (Some(Value::Array(items)), Some(Step::Index(i))) if *i < items.len() => {
                    items.remove(*i);
                }
                _ => {}
            },
            1..=3 if last.is_some() => {
                if let Some(v) = get_mut(value, &path) {
                    *v = special(e.param);
                }
            }
            4 if last.is_some() => {
                if let Some(v) = get_mut(value, &path) {
                    *v = swapped(v);
                }
            }
            5 | 6 => match get_mut(value, &path) {
                Some(Value::Table(map)) => {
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
            7 => {
                if let Some(v) = get_mut(value, &path) {
                    *v = match (&*v, e.param % 4) {
                        (Value::Integer(n), 0) => Value::Integer(n.wrapping_neg()),
                        (Value::Integer(n), 1) => Value::Integer(n.saturating_mul(1_000_000)),
                        (Value::Integer(n), _) => Value::Float(*n as f64 + 0.5),
                        (Value::Float(x), 0) => Value::Float(-x),
                        (Value::Float(x), 1) => Value::Float(x * 1e6),
                        (Value::Float(x), _) => Value::Float(x + 1.0),
                        (other, _) => other.clone(),
                    };
                }
            }
            8 if last.is_some() => {
                if let Some(v) = get_mut(value, &path) {
                    let n = 1 + (e.param % 100) as usize;
                    *v = Value::Array(vec![v.clone(); n]);
                }
            }
            _ => {
                if let (Some(Value::Table(map)), Some(Step::Key(k))) =
                    (get_mut(value, &parent), &last)
                {
                    if let Some(v) = map.remove(k) {
                        map.insert(format!("{k}_"), v);
                    }
                }
            }
        }
    }
}

/// A seed (parsed TOML) with structured edits, as text; a tree the serializer cannot write
/// (which only a mutation can make) falls back to the seed's own text.
pub fn mutated_toml(seeds: Vec<String>) -> impl Strategy<Value = String> {
    let trees: Vec<Value> = seeds
        .iter()
        .map(|s| Value::Table(toml::from_str(s).expect("a seed is TOML")))
        .collect();
    (0..seeds.len(), toml_edits()).prop_map(move |(i, edits)| {
        let mut value = trees[i].clone();
        apply_toml(&mut value, &edits);
        toml::to_string(&value).unwrap_or_else(|_| seeds[i].clone())
    })
}
