//! Calls of the service's HTTP API and dashboard login as a client makes
//! them: `Authorization: Bearer KEY`, on a new connection each time (no
//! pooled connection outlives a server), the status and the JSON (or text)
//! answer back whatever the status.

use std::path::Path;

use serde_json::Value;

use super::server::Server;

/// An agent that returns error statuses as answers and keeps no idle connection.
pub fn agent() -> ureq::Agent {
    ureq::Agent::new_with_config(
        ureq::config::Config::builder()
            .http_status_as_error(false)
            .max_idle_connections(0)
            .build(),
    )
}

/// Status and body (JSON or text) of a request.
pub fn call(
    method: &str,
    url: &str,
    key: Option<&str>,
    body: Option<(&str, Vec<u8>)>,
    idem: Option<&str>,
) -> (u16, Value) {
    let agent = agent();
    let auth = key.map(|k| format!("Bearer {k}"));
    let response = match method {
        "GET" => {
            let mut r = agent.get(url);
            if let Some(a) = &auth {
                r = r.header("Authorization", a);
            }
            r.call()
        }
        "DELETE" => {
            let mut r = agent.delete(url);
            if let Some(a) = &auth {
                r = r.header("Authorization", a);
            }
            r.call()
        }
        _ => {
            let mut r = agent.post(url);
            if let Some(a) = &auth {
                r = r.header("Authorization", a);
            }
            if let Some(k) = idem {
                r = r.header("Idempotency-Key", k);
            }
            let (content_type, bytes) = body.unwrap_or(("application/json", b"{}".to_vec()));
            r.header("Content-Type", content_type).send(&bytes[..])
        }
    }
    .unwrap_or_else(|e| panic!("{method} {url}: {e}"));
    let status = response.status().as_u16();
    let text = response.into_body().read_to_string().unwrap();
    (status, serde_json::from_str(&text).unwrap_or(Value::String(text)))
}

pub fn get(server: &Server, path: &str, key: &str) -> (u16, Value) {
    call("GET", &format!("{}{path}", server.base), Some(key), None, None)
}

pub fn post_json(server: &Server, path: &str, key: &str, body: Value) -> (u16, Value) {
    let bytes = serde_json::to_vec(&body).unwrap();
    call(
        "POST",
        &format!("{}{path}", server.base),
        Some(key),
        Some(("application/json", bytes)),
        None,
    )
}

/// POSTs the file `file` as text/csv, with an Idempotency-Key if given.
pub fn post_csv(server: &Server, path: &str, key: &str, file: &Path, idem: Option<&str>) -> (u16, Value) {
    let bytes = std::fs::read(file).unwrap();
    call(
        "POST",
        &format!("{}{path}", server.base),
        Some(key),
        Some(("text/csv", bytes)),
        idem,
    )
}

/// Status, content type and bytes of `GET url` with `key`.
pub fn get_bytes(url: &str, key: &str) -> (u16, String, Vec<u8>) {
    let response = agent()
        .get(url)
        .header("Authorization", &format!("Bearer {key}"))
        .call()
        .unwrap_or_else(|e| panic!("GET {url}: {e}"));
    let status = response.status().as_u16();
    let content_type = response
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or_default()
        .to_string();
    let bytes = response.into_body().read_to_vec().unwrap();
    (status, content_type, bytes)
}

/// The `Cookie` header of a new dashboard session opened with `key`
/// (`/?key=KEY`, whose redirect sets the session cookie).
pub fn session_cookie(server: &Server, key: &str) -> String {
    let response = login_response(server, key, &[]);
    assert_eq!(response.status().as_u16(), 303, "login with the key");
    let set = response.headers()["set-cookie"].to_str().unwrap();
    set.split(';').next().unwrap().to_string()
}

/// The answer to `/?key=KEY` (not followed), with extra request headers.
pub fn login_response(server: &Server, key: &str, headers: &[(&str, &str)]) -> ureq::http::Response<ureq::Body> {
    let agent = ureq::Agent::new_with_config(
        ureq::config::Config::builder()
            .http_status_as_error(false)
            .max_redirects(0)
            .build(),
    );
    let mut request = agent.get(format!("{}/?key={key}", server.base));
    for (name, value) in headers {
        request = request.header(*name, *value);
    }
    request.call().unwrap()
}
