//! API errors: every 4xx and 5xx answers `{"error": CODE, "message": TEXT}`.

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use crate::store::{StoreError, new_id};

/// The JSON error body.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct ErrorBody {
    /// Machine-readable code (`not_found`, `invalid_input`, ...).
    pub error: String,
    /// What went wrong, for people.
    pub message: String,
}

/// An error answered to a client.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ApiError {
    pub status: StatusCode,
    pub code: &'static str,
    pub message: String,
    /// Seconds for a `Retry-After` header (429).
    pub retry_after_s: Option<u64>,
}

impl ApiError {
    pub fn new(status: StatusCode, code: &'static str, message: impl Into<String>) -> Self {
        ApiError {
            status,
            code,
            message: message.into(),
            retry_after_s: None,
        }
    }

    /// The same error, answered with `Retry-After` (whole seconds, at least 1).
    pub fn with_retry_after(mut self, wait: std::time::Duration) -> Self {
        self.retry_after_s = Some(wait.as_secs_f64().ceil().max(1.0) as u64);
        self
    }

    pub fn not_found(what: impl std::fmt::Display) -> Self {
        Self::new(StatusCode::NOT_FOUND, "not_found", format!("{what} not found"))
    }

    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_input", message)
    }

    pub fn bad_request(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "bad_request", message)
    }

    /// A failure of the service itself: `cause` is logged with a new request
    /// id and the client gets a generic message naming only that id (never
    /// the text of the store, the driver or a library).
    pub fn internal(cause: impl std::fmt::Display) -> Self {
        let request_id = new_id();
        tracing::error!(request_id = %request_id, error = %cause, "internal error");
        Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            format!("internal error; request id {request_id}"),
        )
    }
}

/// The error code of a status answered without an [`ApiError`] (framework rejections).
pub fn code_of(status: StatusCode) -> &'static str {
    match status {
        StatusCode::BAD_REQUEST => "bad_request",
        StatusCode::UNAUTHORIZED => "unauthorized",
        StatusCode::FORBIDDEN => "forbidden",
        StatusCode::TOO_MANY_REQUESTS => "too_many_requests",
        StatusCode::NOT_FOUND => "not_found",
        StatusCode::METHOD_NOT_ALLOWED => "method_not_allowed",
        StatusCode::CONFLICT => "conflict",
        StatusCode::PAYLOAD_TOO_LARGE => "payload_too_large",
        StatusCode::UNSUPPORTED_MEDIA_TYPE => "unsupported_media_type",
        StatusCode::UNPROCESSABLE_ENTITY => "invalid_input",
        StatusCode::REQUEST_TIMEOUT => "timeout",
        s if s.is_server_error() => "internal",
        _ => "error",
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = ErrorBody {
            error: self.code.to_string(),
            message: self.message,
        };
        let mut response = (self.status, Json(body)).into_response();
        if let Some(s) = self.retry_after_s {
            response
                .headers_mut()
                .insert(axum::http::header::RETRY_AFTER, axum::http::HeaderValue::from(s));
        }
        response
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::Conflict(m) => ApiError::new(StatusCode::CONFLICT, "conflict", m),
            StoreError::IdempotencyKeyReused { message, .. } => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "idempotency_key_reused", message)
            }
            StoreError::Overlap { message, .. } => ApiError::new(
                StatusCode::CONFLICT,
                "overlap",
                format!(
                    "{message}; send it with ?replace=true to replace what it overlaps (those runs and their \
                     damage are removed and the asset's fatigue recounted)"
                ),
            ),
            other => ApiError::internal(format_args!("store: {other}")),
        }
    }
}

/// A refused upload: 422, its fault as the message.
impl From<crate::telemetry::UploadError> for ApiError {
    fn from(e: crate::telemetry::UploadError) -> Self {
        ApiError::invalid(e.to_string())
    }
}

impl From<crate::twin::TwinError> for ApiError {
    fn from(e: crate::twin::TwinError) -> Self {
        match e {
            crate::twin::TwinError::Store(e) => e.into(),
            unknown @ crate::twin::TwinError::UnknownMachine(_) => ApiError::invalid(format!("machine: {unknown}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A driver error reaches the log only: the answer is a generic message
    /// with the request id.
    #[test]
    fn store_errors_answer_a_request_id_not_the_driver_text() {
        let e = ApiError::from(StoreError::Database(sqlx::Error::Protocol(
            "relation \"secret_table\" does not exist".into(),
        )));
        assert_eq!((e.status, e.code), (StatusCode::INTERNAL_SERVER_ERROR, "internal"));
        assert!(!e.message.contains("secret_table"), "{}", e.message);
        let id = e.message.strip_prefix("internal error; request id ").unwrap();
        assert_eq!(id.len(), 16, "{}", e.message);
        let again = ApiError::from(StoreError::Open("x".into()));
        assert_ne!(again.message, e.message, "every failure its own id");
    }
}
