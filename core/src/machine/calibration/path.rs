//! Paths into a machine description (`fluid.bulk_modulus_mpa`,
//! `cylinders.lift-cylinder.friction.coulomb_n`): table keys, and array
//! entries selected by their `id`. Read and written through the serde
//! form of the description, so every field of the format is reachable
//! without a table of names, and a written value is checked like a loaded one.

use serde_json::Value;
use thiserror::Error;

use super::super::description::MachineDescription;
use super::super::value_path::walk_mut;

/// A path that does not lead to a number.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PathError {
    /// A segment names nothing.
    #[error("path {path}: {segment} is not a field or id here (known: {known})")]
    NotFound {
        /// The whole path.
        path: String,
        /// The segment that failed.
        segment: String,
        /// What the level holds.
        known: String,
    },
    /// The path ends at something other than a number.
    #[error("path {path} holds {found}, not a number")]
    NotANumber {
        /// The whole path.
        path: String,
        /// What is there.
        found: String,
    },
    /// The description with the new value is not valid.
    #[error("path {path}: the value {value} makes the file invalid: {message}")]
    Invalid {
        /// The whole path.
        path: String,
        /// The value.
        value: f64,
        /// Why.
        message: String,
    },
}

fn serialized(description: &MachineDescription) -> Value {
    serde_json::to_value(description).expect("a machine description serialises")
}

fn walk<'v>(root: &'v mut Value, path: &str) -> Result<&'v mut Value, PathError> {
    walk_mut(root, path).map_err(|e| PathError::NotFound {
        path: path.to_string(),
        segment: e.segment,
        known: e.known,
    })
}

/// The number at `path`.
pub fn get(description: &MachineDescription, path: &str) -> Result<f64, PathError> {
    let mut v = serialized(description);
    let at = walk(&mut v, path)?;
    at.as_f64().ok_or_else(|| PathError::NotANumber {
        path: path.to_string(),
        found: at.to_string(),
    })
}

/// The description with `value` at `path`.
pub fn set(description: &MachineDescription, path: &str, value: f64) -> Result<MachineDescription, PathError> {
    let mut v = serialized(description);
    let at = walk(&mut v, path)?;
    if !at.is_number() {
        return Err(PathError::NotANumber {
            path: path.to_string(),
            found: at.to_string(),
        });
    }
    let number = serde_json::Number::from_f64(value).ok_or_else(|| PathError::Invalid {
        path: path.to_string(),
        value,
        message: String::from("not a finite number"),
    })?;
    *at = Value::Number(number);
    serde_json::from_value(v).map_err(|e| PathError::Invalid {
        path: path.to_string(),
        value,
        message: e.to_string(),
    })
}
