//! `hydrotwin serve`: the HTTP service (axum on tokio). Structured logs
//! (tracing), Bearer-key auth per tenant, JSON errors for every 4xx/5xx,
//! a request body limit, and a graceful shutdown on SIGTERM or ctrl-c that
//! finishes the requests in flight and leaves unfinished runs to resume.

pub mod demo;
mod demo_twin;
mod json_errors;
pub mod metrics;

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::get;
use tokio::sync::watch;

use crate::dashboard::StoreDashboardData;
use crate::http::auth_failures::AuthFailures;
use crate::http::{ApiError, AppState, AuthPolicy, CpuGate};
use crate::jobs::{Jobs, Metrics, RunLimits};
use crate::store::Store;
use crate::telemetry::UploadLimits;

/// Settings of `hydrotwin serve`.
#[derive(Clone, Debug)]
pub struct ServeConfig {
    pub addr: String,
    pub database: String,
    /// Runs at a time; 0 runs no jobs in this process.
    pub workers: usize,
    pub run_wall_time: Option<Duration>,
    pub limits: UploadLimits,
    /// Seed the demo tenant, assets and a processed duty cycle.
    pub demo: bool,
    /// Lease on each claimed run (renewed every third of it); a run whose
    /// lease expired is queued again for any replica.
    pub lease: Duration,
    /// Failed authentications allowed per client address and minute (`None`: no limit).
    pub max_auth_failures_per_minute: Option<u32>,
    /// The URL clients reach the service at (behind a proxy); an https one
    /// makes the dashboard's session cookie `Secure`.
    pub public_url: Option<String>,
}

/// The router of the whole service on `state`: the JSON API under /api/v1,
/// the dashboard at `/` (key login, one tenant per session), health and metrics.
pub fn router(state: AppState) -> Router {
    let body_limit = state.limits.max_body_bytes;
    let dashboard = Arc::new(StoreDashboardData::new(state.store.clone()));
    Router::new()
        .nest("/api/v1", crate::api::routes())
        .merge(crate::dashboard::router_with(
            dashboard,
            crate::dashboard::DashboardOptions {
                public_https: state.auth.public_https,
                failures: state.auth.failures.clone(),
            },
        ))
        .route("/healthz", get(healthz))
        .route("/metrics", get(metrics::metrics))
        .fallback(fallback)
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(axum::middleware::map_response(json_errors::json_errors))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            metrics::count_requests,
        ))
        .layer(tower_http::trace::TraceLayer::new_for_http().make_span_with(request_span))
        .with_state(state)
}

/// The span of a request: method and path, and the query with the value of
/// every `key` parameter (the dashboard's `?key=API_KEY` login) replaced, so
/// no API key reaches a log at any level.
fn request_span(request: &axum::http::Request<axum::body::Body>) -> tracing::Span {
    tracing::info_span!(
        "request",
        method = %request.method(),
        path = %request.uri().path(),
        query = %request.uri().query().map(redacted_query).unwrap_or_default(),
    )
}

/// `query` with the values of its `key` parameters replaced by `REDACTED`.
pub fn redacted_query(query: &str) -> String {
    query
        .split('&')
        .map(|pair| match pair.split_once('=') {
            Some((name, _)) if decoded(name).eq_ignore_ascii_case(b"key") => format!("{name}=REDACTED"),
            _ => pair.to_string(),
        })
        .collect::<Vec<_>>()
        .join("&")
}

/// A query-string name as the query extractor reads it: `%XX` and `+` decoded.
fn decoded(name: &str) -> Vec<u8> {
    let bytes = name.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = name.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(byte)) => {
                out.push(byte);
                i += 3;
            }
            (b'+', _) => {
                out.push(b' ');
                i += 1;
            }
            (byte, _) => {
                out.push(byte);
                i += 1;
            }
        }
    }
    out
}

async fn healthz(axum::extract::State(state): axum::extract::State<AppState>) -> Result<&'static str, ApiError> {
    sqlx::query("SELECT 1")
        .execute(state.store.pool())
        .await
        .map_err(crate::store::StoreError::from)?;
    Ok("ok")
}

async fn fallback(uri: axum::http::Uri) -> ApiError {
    ApiError::new(
        axum::http::StatusCode::NOT_FOUND,
        "not_found",
        format!("no route {}", uri.path()),
    )
}

/// The state of a service on `store`.
pub fn app_state(store: Store, workers: usize, run_wall_time: Option<Duration>, limits: UploadLimits) -> AppState {
    let metrics = Arc::new(Metrics::default());
    let jobs = Jobs::new(
        store.clone(),
        metrics.clone(),
        RunLimits {
            wall_time: run_wall_time,
        },
        workers,
    );
    AppState {
        store,
        jobs,
        metrics,
        limits,
        cpu: CpuGate::per_cpu(),
        auth: AuthPolicy::default(),
    }
}

/// Runs the service until SIGTERM or ctrl-c. `ready` is told the bound
/// address and, with `demo`, the demo key.
pub async fn serve(config: ServeConfig, ready: impl FnOnce(SocketAddr, Option<&str>)) -> anyhow::Result<()> {
    let store = Store::open(&config.database).await?;
    let mut state = app_state(store.clone(), config.workers, config.run_wall_time, config.limits);
    state.jobs = state.jobs.with_lease(config.lease);
    state.auth = AuthPolicy {
        failures: config
            .max_auth_failures_per_minute
            .map(|n| Arc::new(AuthFailures::per_minute(n))),
        public_https: config
            .public_url
            .as_deref()
            .is_some_and(|u| u.trim().to_ascii_lowercase().starts_with("https://")),
    };
    let (stop_tx, stop_rx) = watch::channel(false);
    let pool = match config.workers {
        0 => None,
        _ => Some(state.jobs.start(stop_rx).await?),
    };
    let checkpoints = tokio::spawn(checkpoint_periodically(store.clone()));
    let listener = tokio::net::TcpListener::bind(&config.addr)
        .await
        .map_err(|e| anyhow::anyhow!("cannot listen on {}: {e}", config.addr))?;
    let addr = listener.local_addr()?;
    tracing::info!(%addr, database = %config.database, workers = config.workers, "serving");
    let demo_key = match config.demo {
        true => Some(demo::seed_demo(&state).await?),
        false => None,
    };
    ready(addr, demo_key.as_deref());
    axum::serve(
        listener,
        router(state.clone()).into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(shutdown_signal())
    .await?;
    tracing::info!("requests finished; stopping");
    let _ = stop_tx.send(true);
    if let Some(pool) = pool {
        let _ = tokio::time::timeout(Duration::from_secs(2), pool).await;
        let left = state.jobs.cancel_in_flight(Duration::from_secs(10)).await;
        if left > 0 {
            tracing::warn!(left, "runs still in flight at shutdown");
        }
        match state.jobs.release().await {
            Ok(0) => {}
            Ok(released) => tracing::info!(released, "runs in flight are queued again for another replica"),
            Err(e) => tracing::error!(error = %e, "cannot release the runs in flight"),
        }
    }
    checkpoints.abort();
    store.close().await;
    Ok(())
}

/// Interval of the background WAL checkpoint (SQLite connections do not
/// checkpoint when they commit, see [`Store::checkpoint`]): it bounds the WAL
/// of a process that takes uploads but runs no jobs (`--api-only`).
const CHECKPOINT_INTERVAL: Duration = Duration::from_secs(10);

async fn checkpoint_periodically(store: Store) {
    loop {
        tokio::time::sleep(CHECKPOINT_INTERVAL).await;
        if let Err(e) = store.checkpoint().await {
            tracing::warn!(error = %e, "cannot checkpoint the database");
        }
    }
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
    tracing::info!("shutdown requested");
}

#[cfg(test)]
mod tests {
    use super::redacted_query;

    #[test]
    fn the_key_parameter_is_redacted_however_it_is_spelled() {
        assert_eq!(redacted_query("key=ht_1"), "key=REDACTED");
        assert_eq!(redacted_query("a=1&key=ht_1&b=2"), "a=1&key=REDACTED&b=2");
        assert_eq!(redacted_query("%6Bey=ht_1"), "%6Bey=REDACTED");
        assert_eq!(redacted_query("k%65y=ht_1&from_s=3"), "k%65y=REDACTED&from_s=3");
        assert_eq!(redacted_query("keys=1&monkey=2"), "keys=1&monkey=2");
    }
}
