//! In-process requests through the router for the service's tests: a JSON
//! body (or none) with the tenant's key, the status and the answer back.

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use serde_json::Value;
use tower::ServiceExt;

/// Status and body text of `method uri` with `key` and a JSON `body`.
pub(crate) async fn call_text(
    app: &axum::Router,
    method: &str,
    uri: &str,
    key: &str,
    body: Option<Value>,
) -> (StatusCode, String) {
    let request = Request::builder()
        .method(method)
        .uri(uri)
        .header(header::AUTHORIZATION, format!("Bearer {key}"))
        .header(header::CONTENT_TYPE, "application/json");
    let body = body.map_or(Body::empty(), |b| Body::from(b.to_string()));
    let response = app.clone().oneshot(request.body(body).unwrap()).await.unwrap();
    let status = response.status();
    let bytes = axum::body::to_bytes(response.into_body(), 1 << 26).await.unwrap();
    (status, String::from_utf8(bytes.to_vec()).unwrap())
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
