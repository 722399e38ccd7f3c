//! `extends` and `remove` in the JSON Schema of machine files. They are
//! keys of the file, not of the description it resolves to, so they are
//! added to the schema generated from [`MachineDescription`].
//!
//! [`MachineDescription`]: super::super::MachineDescription

use serde_json::{Value, json};

use super::{EXTENDS, REMOVE};

/// Adds the composition keys to the schema of a description; with
/// `extends`, `name` may come from the base.
pub(crate) fn add_composition_keys(schema: &mut Value) {
    let Some(root) = schema.as_object_mut() else {
        return;
    };
    if let Some(properties) = root.get_mut("properties").and_then(Value::as_object_mut) {
        properties.insert(
            EXTENDS.to_string(),
            json!({
                "description": "The machine this file extends: a built-in machine's name (`cmm-lift`) or a file path relative to this file. The base's `remove` paths are taken out, then this file's tables merge over it: tables key by key, arrays of tables entry by entry by `id` (new ids are appended), anything else replaces the base's value.",
                "type": "string"
            }),
        );
        properties.insert(
            REMOVE.to_string(),
            json!({
                "description": "Paths into the base to take out before this file merges over it: table keys and array entries by `id`, e.g. `cylinders.lift-cylinder`, `sensors.p-lift-a`, `calibration`. Needs `extends`.",
                "type": "array",
                "items": { "type": "string" }
            }),
        );
    }
    if let Some(required) = root.get_mut("required").and_then(Value::as_array_mut) {
        required.retain(|k| k != "name");
    }
    root.insert(
        "anyOf".to_string(),
        json!([{ "required": ["name"] }, { "required": [EXTENDS] }]),
    );
}
