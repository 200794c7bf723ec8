//! The genome file format: JSON with `fields`, `couplings` and any other top-level keys.
//!
//! Loading validates everything and reports every problem at once; saving is atomic.

use std::path::Path;

use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;

use crate::atomic;
use crate::genome::error::GenomeError;
use crate::genome::read::genome_from_value;
use crate::genome::text;
use crate::genome::validate::{INTERFACE_KEY, RESERVED_KEYS};
use crate::genome::Genome;

/// The origin reported for genomes parsed from a string without a name.
pub const TEXT_ORIGIN: &str = "<text>";

impl Genome {
    /// Parses and validates a genome; `origin` (a file name, or [`TEXT_ORIGIN`]) names it in errors.
    ///
    /// Bare `NaN`, `Infinity` and `-Infinity` (as Python writes them) and numbers beyond f64 are
    /// reported as non-finite values of their key rather than as a parse error.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Genome, GenomeError> {
        let invalid = |problems| GenomeError::Invalid {
            origin: origin.to_string(),
            problems,
        };
        let value = text::parse(text).map_err(|p| invalid(vec![p]))?;
        genome_from_value(&value).map_err(invalid)
    }

    /// Validates an already parsed JSON value as a genome.
    pub fn from_json_value(value: &Value, origin: &str) -> Result<Genome, GenomeError> {
        genome_from_value(value).map_err(|problems| GenomeError::Invalid {
            origin: origin.to_string(),
            problems,
        })
    }

    /// Reads and validates the genome file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Genome, GenomeError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|error| GenomeError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let origin = path.display().to_string();
        match String::from_utf8(bytes) {
            Ok(text) => Genome::from_json_str(&text, &origin),
            Err(e) => Err(GenomeError::Invalid {
                origin,
                problems: vec![format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                )],
            }),
        }
    }

    /// The genome as a JSON value: `fields`, `couplings`, then the extra keys in their order.
    ///
    /// Non-finite numbers (which only an unvalidated genome can hold) come out as `null`.
    pub fn to_json_value(&self) -> Value {
        serde_json::to_value(self).unwrap_or(Value::Null)
    }

    /// The genome as pretty-printed JSON (no trailing newline; [`Genome::save`] adds one).
    /// Floats are written in their shortest exact form, so they load back bit for bit.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).unwrap_or_default()
    }

    /// Validates the genome and writes it to `path` atomically (temporary file, then rename),
    /// so a crash never leaves a half-written genome behind.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), GenomeError> {
        let path = path.as_ref();
        self.validate().map_err(|problems| GenomeError::Invalid {
            origin: path.display().to_string(),
            problems,
        })?;
        let text = self.to_json_pretty() + "\n";
        atomic::write(path, text.as_bytes())
            .map_err(|(path, error)| GenomeError::Io { path, error })
    }
}

impl Serialize for Genome {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let extra: Vec<_> = self
            .extra
            .iter()
            .filter(|(k, _)| !RESERVED_KEYS.contains(&k.as_str()))
            .collect();
        let interface = !self.interface.is_default();
        let mut map = serializer.serialize_map(Some(2 + usize::from(interface) + extra.len()))?;
        // The default interface is left out, so files of the packing task read as before.
        if interface {
            map.serialize_entry(INTERFACE_KEY, &self.interface)?;
        }
        map.serialize_entry("fields", &self.fields)?;
        map.serialize_entry("couplings", &self.couplings)?;
        for (key, value) in extra {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Genome {
    /// Goes through the full validation, so a genome embedded in another file is checked too.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = Value::deserialize(deserializer)?;
        genome_from_value(&value).map_err(|problems| serde::de::Error::custom(problems.join("; ")))
    }
}
