//! Paths into a machine file's value tree (`fluid.bulk_modulus_mpa`,
//! `cylinders.lift-cylinder.friction.coulomb_n`): a chain of table keys,
//! and of array entries selected by their `id`. Calibration parameters name
//! numbers by such paths, and `remove` of a composed file names what it
//! takes out of its base by them.

use serde_json::Value;

/// A segment of a path that names nothing at its level.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct SegmentNotFound {
    /// The segment.
    pub segment: String,
    /// What the level holds: its keys, or the ids of its entries.
    pub known: String,
}

/// What one level holds, for a message.
fn known(v: &Value) -> String {
    match v {
        Value::Object(m) => m.keys().cloned().collect::<Vec<_>>().join(", "),
        Value::Array(a) => a
            .iter()
            .filter_map(|e| e.get("id").and_then(Value::as_str).map(String::from))
            .collect::<Vec<_>>()
            .join(", "),
        _ => String::from("nothing"),
    }
}

/// The position of the entry with that `id` in an array.
fn entry(a: &[Value], id: &str) -> Option<usize> {
    a.iter().position(|e| e.get("id").and_then(Value::as_str) == Some(id))
}

fn not_found(at: &Value, segment: &str) -> SegmentNotFound {
    SegmentNotFound {
        segment: segment.to_string(),
        known: known(at),
    }
}

/// The value at `path` under `root`.
pub(crate) fn walk_mut<'v>(root: &'v mut Value, path: &str) -> Result<&'v mut Value, SegmentNotFound> {
    let mut at = root;
    for segment in path.split('.') {
        let index = match &*at {
            Value::Object(m) if m.contains_key(segment) => None,
            Value::Array(a) => match entry(a, segment) {
                Some(i) => Some(i),
                None => return Err(not_found(at, segment)),
            },
            _ => return Err(not_found(at, segment)),
        };
        at = match index {
            None => &mut at[segment],
            Some(i) => &mut at[i],
        };
    }
    Ok(at)
}

/// Takes the value at `path` out of `root` (a key out of its table, an
/// entry out of its array) and returns it.
pub(crate) fn remove(root: &mut Value, path: &str) -> Result<Value, SegmentNotFound> {
    let (parent, last) = match path.rsplit_once('.') {
        Some((parent, last)) => (walk_mut(root, parent)?, last),
        None => (root, path),
    };
    let removed = match parent {
        Value::Object(m) => m.remove(last),
        Value::Array(a) => entry(a, last).map(|i| a.remove(i)),
        _ => None,
    };
    removed.ok_or_else(|| not_found(parent, last))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn tree() -> Value {
        json!({"fluid": {"bulk_modulus_mpa": 1100.0}, "cylinders": [{"id": "lift", "friction": {"coulomb_n": 100.0}}]})
    }

    #[test]
    fn keys_and_ids_lead_to_a_value() {
        let mut v = tree();
        assert_eq!(
            *walk_mut(&mut v, "cylinders.lift.friction.coulomb_n").unwrap(),
            json!(100.0)
        );
        assert_eq!(*walk_mut(&mut v, "fluid.bulk_modulus_mpa").unwrap(), json!(1100.0));
    }

    #[test]
    fn an_unknown_segment_names_what_is_there() {
        let mut v = tree();
        let e = walk_mut(&mut v, "cylinders.tilt.friction").unwrap_err();
        assert_eq!(e.segment, "tilt");
        assert_eq!(e.known, "lift");
    }

    #[test]
    fn removal_takes_keys_and_entries_out() {
        let mut v = tree();
        assert_eq!(
            remove(&mut v, "cylinders.lift.friction").unwrap(),
            json!({"coulomb_n": 100.0})
        );
        assert_eq!(remove(&mut v, "cylinders.lift").unwrap(), json!({"id": "lift"}));
        assert_eq!(v["cylinders"], json!([]));
        assert_eq!(remove(&mut v, "fluid").unwrap(), json!({"bulk_modulus_mpa": 1100.0}));
        let e = remove(&mut v, "fluid").unwrap_err();
        assert_eq!((e.segment.as_str(), e.known.as_str()), ("fluid", "cylinders"));
    }
}
