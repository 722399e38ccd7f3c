//! In-process requests through the router for the service's tests: a body
//! of a content type (or none) with the tenant's key, the status and the
//! answer back. `app::TestApp` wraps it with a store and a tenant.

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use serde_json::Value;
use tower::ServiceExt;

/// Status and body bytes of `method uri` with `key` and `body` of `content_type`.
pub(crate) async fn request(
    app: &axum::Router,
    method: &str,
    uri: &str,
    key: &str,
    content_type: &str,
    body: Vec<u8>,
) -> (StatusCode, Vec<u8>) {
    let request = Request::builder()
        .method(method)
        .uri(uri)
        .header(header::AUTHORIZATION, format!("Bearer {key}"))
        .header(header::CONTENT_TYPE, content_type)
        .body(Body::from(body))
        .unwrap();
    let response = app.clone().oneshot(request).await.unwrap();
    let status = response.status();
    let bytes = axum::body::to_bytes(response.into_body(), 1 << 26).await.unwrap();
    (status, bytes.to_vec())
}

/// Status and body text of `method uri` with `key` and a JSON `body`.
pub(crate) async fn call_text(
    app: &axum::Router,
    method: &str,
    uri: &str,
    key: &str,
    body: Option<Value>,
) -> (StatusCode, String) {
    let bytes = body.map_or_else(Vec::new, |b| b.to_string().into_bytes());
    let (status, answer) = request(app, method, uri, key, "application/json", bytes).await;
    (status, String::from_utf8(answer).unwrap())
}

/// [`call_text`] with the body parsed as JSON (a JSON string when it is not JSON).
pub(crate) async fn call(
    app: &axum::Router,
    method: &str,
    uri: &str,
    key: &str,
    body: Option<Value>,
) -> (StatusCode, Value) {
    let (status, text) = call_text(app, method, uri, key, body).await;
    (status, serde_json::from_str(&text).unwrap_or(Value::String(text)))
}
