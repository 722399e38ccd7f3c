//! `JsonObject<T>`: a JSON request body that must be an object.
//!
//! serde's derived `Deserialize` of a struct also takes a JSON array of its
//! fields in order, so `[null, null]` would pass for
//! `{"damage_share": null, "remaining_hours": null}`: the API documents
//! objects and takes only objects (422 otherwise). Content type, syntax and
//! size are checked as by `axum::Json` (415, 400, 413).

use axum::Json;
use axum::extract::{FromRequest, Request};
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::http::ApiError;

/// A JSON request body that is an object deserializing to `T`.
#[derive(Clone, Debug)]
pub struct JsonObject<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequest<S> for JsonObject<T> {
    type Rejection = axum::response::Response;

    async fn from_request(request: Request, state: &S) -> Result<Self, Self::Rejection> {
        use axum::response::IntoResponse;
        let Json(value) = Json::<Value>::from_request(request, state)
            .await
            .map_err(IntoResponse::into_response)?;
        from_value(value).map(JsonObject).map_err(IntoResponse::into_response)
    }
}

/// `T` from a JSON value that must be an object.
fn from_value<T: DeserializeOwned>(value: Value) -> Result<T, ApiError> {
    let kind = match &value {
        Value::Object(_) => {
            return serde_json::from_value(value).map_err(|e| ApiError::invalid(capped(&e.to_string())));
        }
        Value::Array(_) => "an array",
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
    };
    Err(ApiError::invalid(format!("the body must be a JSON object, got {kind}")))
}

/// Longest serde message kept (it quotes the value it did not take).
const MAX_MESSAGE_CHARS: usize = 200;

fn capped(message: &str) -> String {
    match message.char_indices().nth(MAX_MESSAGE_CHARS) {
        Some((end, _)) => format!("{}...", &message[..end]),
        None => message.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[derive(Debug, serde::Deserialize, PartialEq)]
    struct Pair {
        a: Option<f64>,
        b: Option<f64>,
    }

    #[test]
    fn only_objects_are_taken() {
        assert_eq!(
            from_value::<Pair>(json!({"a": 1.0})).unwrap(),
            Pair { a: Some(1.0), b: None }
        );
        // serde alone takes the array form of the struct
        assert!(serde_json::from_value::<Pair>(json!([null, null])).is_ok());
        for value in [json!([null, null]), json!(null), json!(3), json!("x"), json!(true)] {
            let e = from_value::<Pair>(value.clone()).unwrap_err();
            assert_eq!(e.status, axum::http::StatusCode::UNPROCESSABLE_ENTITY, "{value}");
            assert!(e.message.contains("must be a JSON object"), "{value}: {}", e.message);
        }
        let e = from_value::<Pair>(json!({"a": "x"})).unwrap_err();
        assert!(e.message.contains("invalid type"), "{}", e.message);
        let e = from_value::<Pair>(json!({"a": "y".repeat(100_000)})).unwrap_err();
        assert!(
            e.message.len() < 300 && e.message.ends_with("..."),
            "{}",
            e.message.len()
        );
    }
}
