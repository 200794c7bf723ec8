//! Named counts of an episode or of many, in a task's own order: a JSON object whose keys are
//! the task's columns (packing's are the paper's Table 1 columns).

use std::fmt;
use std::ops::AddAssign;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::label::Label;

/// Counts by name, in the order the names first came.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Tally(Vec<(Label, usize)>);

impl Tally {
    /// Every key at 0, in this order (so a sum of no episodes still names its columns).
    pub fn zeroed(keys: &[&'static str]) -> Self {
        Self(keys.iter().map(|&k| (Label::Borrowed(k), 0)).collect())
    }

    /// The count of `key` (0 if it has none).
    pub fn get(&self, key: &str) -> usize {
        self.0.iter().find(|(k, _)| k == key).map_or(0, |(_, n)| *n)
    }

    /// Adds `n` to `key`, which joins the end if it is new.
    pub fn add(&mut self, key: impl Into<Label>, n: usize) {
        let key = key.into();
        match self.0.iter_mut().find(|(k, _)| *k == key) {
            Some((_, count)) => *count += n,
            None => self.0.push((key, n)),
        }
    }

    /// The counts in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, usize)> {
        self.0.iter().map(|(k, n)| (k.as_ref(), *n))
    }
}

impl AddAssign<&Tally> for Tally {
    fn add_assign(&mut self, other: &Tally) {
        for (key, n) in &other.0 {
            self.add(key.clone(), *n);
        }
    }
}

impl Serialize for Tally {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (key, n) in &self.0 {
            map.serialize_entry(key.as_ref(), n)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Tally {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Counts;
        impl<'de> Visitor<'de> for Counts {
            type Value = Tally;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object of counts")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Tally, A::Error> {
                let mut tally = Tally::default();
                while let Some((key, n)) = map.next_entry::<String, usize>()? {
                    tally.add(key, n);
                }
                Ok(tally)
            }
        }
        deserializer.deserialize_map(Counts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tally_keeps_its_order_through_sums_and_json() {
        let mut a = Tally::zeroed(&["b", "a"]);
        a.add("a", 2);
        let mut b = Tally::default();
        b.add("c", 1);
        b.add("b", 3);
        a += &b;
        assert_eq!(a.iter().collect::<Vec<_>>(), [("b", 3), ("a", 2), ("c", 1)]);
        assert_eq!(a.get("missing"), 0);
        let json = serde_json::to_string(&a).expect("json");
        assert_eq!(json, r#"{"b":3,"a":2,"c":1}"#);
        let back: Tally = serde_json::from_str(&json).expect("read");
        assert_eq!(back, a);
        assert!(serde_json::from_str::<Tally>(r#"{"a":-1}"#).is_err());
    }
}
