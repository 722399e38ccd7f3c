//! `/metrics`: Prometheus text exposition of requests, runs, queue depth,
//! run durations and the remaining life of every hot spot of every asset
//! (`hydrotwin_remaining_life_hours{asset,hot_spot}`, design curve, as
//! `GET /api/v1/assets/{id}/life` gives it; `+Inf` when no damage accrues).

use std::fmt::Write;
use std::sync::atomic::Ordering;

use axum::extract::{Request, State};
use axum::http::header::CONTENT_TYPE;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::http::{ApiError, AppState};
use crate::jobs::Metrics;
use crate::jobs::RUN_BUCKETS_S;

/// Counts every request and every error answer.
pub async fn count_requests(State(state): State<AppState>, request: Request, next: Next) -> Response {
    state.metrics.requests.fetch_add(1, Ordering::Relaxed);
    let response = next.run(request).await;
    if response.status().is_client_error() || response.status().is_server_error() {
        state.metrics.errors.fetch_add(1, Ordering::Relaxed);
    }
    response
}

/// The exposition text.
pub fn render(metrics: &Metrics, queued: i64, running: i64) -> String {
    let mut s = String::new();
    let load = |a: &std::sync::atomic::AtomicU64| a.load(Ordering::Relaxed);
    let _ = writeln!(s, "# HELP hydrotwin_http_requests_total HTTP requests served.");
    let _ = writeln!(s, "# TYPE hydrotwin_http_requests_total counter");
    let _ = writeln!(s, "hydrotwin_http_requests_total {}", load(&metrics.requests));
    let _ = writeln!(
        s,
        "# HELP hydrotwin_http_errors_total HTTP answers with status 4xx or 5xx."
    );
    let _ = writeln!(s, "# TYPE hydrotwin_http_errors_total counter");
    let _ = writeln!(s, "hydrotwin_http_errors_total {}", load(&metrics.errors));
    let _ = writeln!(s, "# HELP hydrotwin_runs_total Runs finished by this process.");
    let _ = writeln!(s, "# TYPE hydrotwin_runs_total counter");
    let _ = writeln!(
        s,
        "hydrotwin_runs_total{{status=\"done\"}} {}",
        load(&metrics.runs_done)
    );
    let _ = writeln!(
        s,
        "hydrotwin_runs_total{{status=\"failed\"}} {}",
        load(&metrics.runs_failed)
    );
    let _ = writeln!(
        s,
        "# HELP hydrotwin_run_attempts_abandoned_total Run attempts this process gave up unfinished: lease lost to another worker, or stopped by cancellation (shutdown, lost lease); nothing of them was kept."
    );
    let _ = writeln!(s, "# TYPE hydrotwin_run_attempts_abandoned_total counter");
    let _ = writeln!(
        s,
        "hydrotwin_run_attempts_abandoned_total{{reason=\"lease_lost\"}} {}",
        load(&metrics.runs_lease_lost)
    );
    let _ = writeln!(
        s,
        "hydrotwin_run_attempts_abandoned_total{{reason=\"cancelled\"}} {}",
        load(&metrics.runs_cancelled)
    );
    let _ = writeln!(
        s,
        "# HELP hydrotwin_queue_depth Runs waiting or running (all replicas)."
    );
    let _ = writeln!(s, "# TYPE hydrotwin_queue_depth gauge");
    let _ = writeln!(s, "hydrotwin_queue_depth{{status=\"queued\"}} {queued}");
    let _ = writeln!(s, "hydrotwin_queue_depth{{status=\"running\"}} {running}");
    let _ = writeln!(s, "# HELP hydrotwin_run_duration_seconds Wall time of runs.");
    let _ = writeln!(s, "# TYPE hydrotwin_run_duration_seconds histogram");
    let mut cumulative = 0;
    for (b, count) in RUN_BUCKETS_S.iter().zip(&metrics.run_buckets) {
        cumulative += load(count);
        let _ = writeln!(s, "hydrotwin_run_duration_seconds_bucket{{le=\"{b}\"}} {cumulative}");
    }
    let total = load(&metrics.runs_done) + load(&metrics.runs_failed);
    let _ = writeln!(s, "hydrotwin_run_duration_seconds_bucket{{le=\"+Inf\"}} {total}");
    let _ = writeln!(
        s,
        "hydrotwin_run_duration_seconds_sum {}",
        load(&metrics.run_seconds_micros) as f64 * 1e-6
    );
    let _ = writeln!(s, "hydrotwin_run_duration_seconds_count {total}");
    s
}

/// A label value escaped for the exposition format (backslash, quote, newline).
fn label(value: &str) -> String {
    value.replace('\\', "\\\\").replace('"', "\\\"").replace('\n', "\\n")
}

/// The remaining-life gauge of `(asset id, hot spot, remaining hours)`.
pub fn render_remaining_life(lives: &[(String, String, Option<f64>)]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# HELP hydrotwin_remaining_life_hours Operating hours left per hot spot on the design S-N curve."
    );
    let _ = writeln!(s, "# TYPE hydrotwin_remaining_life_hours gauge");
    for (asset, hot_spot, hours) in lives {
        let value = hours.map_or("+Inf".to_string(), |h| h.to_string());
        let _ = writeln!(
            s,
            "hydrotwin_remaining_life_hours{{asset=\"{}\",hot_spot=\"{}\"}} {value}",
            label(asset),
            label(hot_spot)
        );
    }
    s
}

/// GET /metrics
pub async fn metrics(State(state): State<AppState>) -> Result<Response, ApiError> {
    let (queued, running) = state.store.queue_depth().await?;
    let mut lives = Vec::new();
    let today = crate::domain::today();
    for asset in state.store.all_assets().await? {
        for life in crate::domain::asset_life(&state.store, &asset, today)
            .await
            .map_err(ApiError::internal)?
        {
            lives.push((asset.id.clone(), life.hot_spot, life.remaining_hours));
        }
    }
    let mut text = render(&state.metrics, queued, running);
    text.push_str(&render_remaining_life(&lives));
    Ok(([(CONTENT_TYPE, "text/plain; version=0.0.4")], text).into_response())
}
