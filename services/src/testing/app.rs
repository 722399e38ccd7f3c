//! The service's router over a fresh SQLite store with one tenant, for the
//! tests that call it with `oneshot` (no jobs run unless a test starts them).

use axum::http::StatusCode;
use serde_json::Value;

use super::client::request;

use crate::http::AppState;
use crate::server::{app_state, router};
use crate::store::{Store, new_id};
use crate::telemetry::UploadLimits;

/// The state of a service on `store` with `workers` job workers (none
/// started) and the default upload limits.
pub(crate) fn state_on(store: &Store, workers: usize) -> AppState {
    app_state(store.clone(), workers, None, UploadLimits::default())
}

/// The whole service's router on `store`, without job workers.
pub(crate) fn router_on(store: &Store) -> axum::Router {
    router(state_on(store, 0))
}

/// A router, its store, a key of tenant `acme`, and the
/// directory of the database (removed on drop).
pub struct TestApp {
    pub router: axum::Router,
    pub store: Store,
    pub key: String,
    dir: Option<std::path::PathBuf>,
}

impl Drop for TestApp {
    fn drop(&mut self) {
        if let Some(dir) = &self.dir {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

impl TestApp {
    /// A new app with the default upload limits and no workers.
    pub async fn new() -> Self {
        let dir = std::env::temp_dir().join(format!("hydrotwin-api-test-{}", new_id()));
        std::fs::create_dir_all(&dir).unwrap();
        let store = Store::open(&format!("sqlite://{}", dir.join("t.db").display()))
            .await
            .unwrap();
        let mut app = Self::on(store).await;
        app.dir = Some(dir);
        app
    }

    /// A new app on `store` (a fresh database), with a new tenant.
    pub async fn on(store: Store) -> Self {
        let (_, key) = store.create_key(&format!("acme-{}", new_id())).await.unwrap();
        TestApp {
            router: router_on(&store),
            store,
            key,
            dir: None,
        }
    }

    /// Calls `method uri` with `body` of `content_type`; the status and the JSON answer.
    pub async fn call(&self, method: &str, uri: &str, content_type: &str, body: Vec<u8>) -> (StatusCode, Value) {
        let (status, bytes) = request(&self.router, method, uri, &self.key, content_type, body).await;
        (status, serde_json::from_slice(&bytes).unwrap_or(Value::Null))
    }

    /// POSTs JSON.
    pub async fn post_json(&self, uri: &str, body: &Value) -> (StatusCode, Value) {
        self.call("POST", uri, "application/json", body.to_string().into_bytes())
            .await
    }

    /// POSTs a CSV.
    pub async fn post_csv(&self, uri: &str, csv: &str) -> (StatusCode, Value) {
        self.call("POST", uri, "text/csv", csv.as_bytes().to_vec()).await
    }

    /// A new asset of `machine`; its id.
    pub async fn asset(&self, machine: &str) -> String {
        let (status, body) = self
            .post_json(
                "/api/v1/assets",
                &serde_json::json!({"machine": machine, "serial": "SN-1", "commissioned": "2025-03-01"}),
            )
            .await;
        assert_eq!(status, StatusCode::CREATED, "{body}");
        body["id"].as_str().unwrap().to_string()
    }

    /// `(start_s, duration_s)` of the asset's stored duty cycles, in time order.
    pub async fn duty_cycles(&self, asset: &str) -> Vec<(f64, f64)> {
        let rows: Vec<(f64, f64)> =
            sqlx::query_as("SELECT start_s, duration_s FROM duty_cycles WHERE asset_id = $1 ORDER BY start_s")
                .bind(asset)
                .fetch_all(self.store.pool())
                .await
                .unwrap();
        rows
    }
}

/// The message of an error answer.
pub fn message(body: &Value) -> &str {
    body["message"].as_str().unwrap_or_default()
}
