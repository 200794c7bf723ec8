//! Errors of the controller crate.

use thiserror::Error;

/// What can be wrong when building or driving an architecture.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControllerError {
    /// A numerical setting is out of its range.
    #[error("setting `{name}` = {value} {why}")]
    Setting {
        name: String,
        value: f64,
        why: String,
    },
    /// A settings file is not TOML of the settings, or holds an unusable setting.
    #[error("DNF settings {origin}: {message}")]
    SettingsFile { origin: String, message: String },
    /// A field's parameter is unusable.
    #[error("field {field}: `{name}` = {value} {why}")]
    FieldParameter {
        field: u32,
        name: String,
        value: f64,
        why: String,
    },
    /// A kernel's parameter is unusable.
    #[error("{owner}: kernel `{name}` = {value} {why}")]
    KernelParameter {
        owner: String,
        name: String,
        value: f64,
        why: String,
    },
    /// A coupling names a field index the architecture does not have.
    #[error("coupling {coupling}: field index {index} does not exist (the architecture has {count} fields)")]
    CouplingIndex {
        coupling: usize,
        index: usize,
        count: usize,
    },
    /// A stimulus or read-out names a field id the architecture does not have.
    #[error("no field with id {0}")]
    UnknownField(u32),
    /// A stimulus names a field the architecture does not have, among those it has.
    #[error("stimulus {field}:{position}: the genome has fields {fields:?}")]
    StimulusField {
        /// The field named.
        field: u32,
        /// The stimulus's position.
        position: f64,
        /// The architecture's field ids.
        fields: Vec<u32>,
    },
    /// A stimulus lies outside its field; the field is periodic, so it would act elsewhere.
    #[error("stimulus {field}:{position}: the position is outside the field (0 to {extent}); the field is periodic, so it would act at {wraps_to}")]
    StimulusOutside {
        /// The field.
        field: u32,
        /// The position given.
        position: f64,
        /// The field's extent.
        extent: f64,
        /// Where the position wraps to.
        wraps_to: f64,
    },
    /// A stimulus parameter is unusable.
    #[error("stimulus on field {field}: `{name}` = {value} {why}")]
    StimulusParameter {
        field: u32,
        name: String,
        value: f64,
        why: String,
    },
}
