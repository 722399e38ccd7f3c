//! How an extending file's values land on its base's: tables merge key by
//! key, arrays of tables with an `id` merge entry by entry (an entry with a
//! new id is appended), and anything else (a number, a string, a list of
//! numbers, an array of tables without ids) replaces the base's value. A
//! table that names a different kind than the base's (`type`, `kind`,
//! `model`, `shape` or `source`, the tags of the format's variants)
//! replaces it whole: `friction = { model = "tanh", ... }` over a LuGre
//! friction keeps none of the LuGre fields.

use serde_json::{Map, Value};

/// The keys that name which variant a table is.
const TAGS: [&str; 5] = ["type", "kind", "model", "shape", "source"];

fn id(v: &Value) -> Option<&str> {
    v.get("id").and_then(Value::as_str)
}

/// True when `over` names another variant than `base`.
fn retagged(base: &Map<String, Value>, over: &Map<String, Value>) -> bool {
    TAGS.iter()
        .any(|tag| matches!((base.get(*tag), over.get(*tag)), (Some(b), Some(o)) if b != o))
}

/// Merges `over` into `base`.
pub(crate) fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Object(b), Value::Object(o)) if !retagged(b, &o) => {
            for (key, value) in o {
                match b.get_mut(&key) {
                    Some(at) => merge(at, value),
                    None => {
                        b.insert(key, value);
                    }
                }
            }
        }
        (Value::Array(b), Value::Array(o)) if o.iter().all(|e| id(e).is_some()) => {
            for entry in o {
                match b.iter().position(|e| id(e).is_some() && id(e) == id(&entry)) {
                    Some(i) => merge(&mut b[i], entry),
                    None => b.push(entry),
                }
            }
        }
        (base, over) => *base = over,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn merged(mut base: Value, over: Value) -> Value {
        merge(&mut base, over);
        base
    }

    #[test]
    fn tables_merge_key_by_key() {
        let v = merged(
            json!({"fluid": {"density_kg_m3": 780.0, "bulk_modulus_mpa": 1100.0}, "name": "a"}),
            json!({"fluid": {"bulk_modulus_mpa": 900.0}, "name": "b"}),
        );
        assert_eq!(
            v,
            json!({"fluid": {"density_kg_m3": 780.0, "bulk_modulus_mpa": 900.0}, "name": "b"})
        );
    }

    #[test]
    fn entries_with_an_id_merge_by_id_and_new_ones_are_appended() {
        let v = merged(
            json!({"nodes": [{"id": "a", "volume_l": 1.0}, {"id": "b"}]}),
            json!({"nodes": [{"id": "b", "volume_l": 2.0}, {"id": "c"}]}),
        );
        assert_eq!(
            v,
            json!({"nodes": [{"id": "a", "volume_l": 1.0}, {"id": "b", "volume_l": 2.0}, {"id": "c"}]})
        );
    }

    #[test]
    fn lists_without_ids_are_replaced() {
        let v = merged(
            json!({"position_m": [0.0, 1.0, 0.0], "supports": [{"node": "a"}, {"node": "b"}]}),
            json!({"position_m": [2.0, 1.0, 0.0], "supports": [{"node": "c"}]}),
        );
        assert_eq!(v, json!({"position_m": [2.0, 1.0, 0.0], "supports": [{"node": "c"}]}));
    }

    #[test]
    fn a_table_of_another_kind_replaces_the_base_table() {
        let lugre = json!({"model": "lugre", "static_n": 1000.0, "bristle_stiffness_n_m": 8e6});
        let v = merged(
            json!({"friction": lugre.clone()}),
            json!({"friction": {"model": "tanh", "static_n": 500.0}}),
        );
        assert_eq!(v, json!({"friction": {"model": "tanh", "static_n": 500.0}}));
        let v = merged(json!({"friction": lugre}), json!({"friction": {"static_n": 900.0}}));
        assert_eq!(v["friction"]["static_n"], json!(900.0));
        assert_eq!(v["friction"]["model"], json!("lugre"));
    }
}
