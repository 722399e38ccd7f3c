//! /api/v1/runs/{id}: status, progress and summary of a run.

use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};

use crate::domain::RunSummary;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::{Run, RunStatus};

/// A run as the API shows it.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct RunView {
    pub id: String,
    pub asset_id: String,
    /// The duty cycle it simulates (the id a calibration is asked over).
    pub duty_cycle_id: String,
    /// The asset's machine version it was last simulated with
    /// (`/api/v1/assets/{id}/machine-versions/{version}`).
    pub machine_version: Option<i64>,
    pub status: RunStatus,
    /// Why it failed.
    pub reason: Option<String>,
    /// 0..1.
    pub progress: f64,
    pub attempts: i64,
    pub created_ms: i64,
    pub started_ms: Option<i64>,
    pub finished_ms: Option<i64>,
    /// Drive modes, sensor fits, max stress and damage per hot spot (when done).
    pub summary: Option<RunSummary>,
}

/// The run id of a path.
#[derive(Clone, Debug, Deserialize)]
pub struct RunPath {
    pub id: String,
}

pub(super) fn view(run: Run) -> RunView {
    let summary = run
        .summary
        .as_deref()
        .filter(|_| run.status == RunStatus::Done)
        .and_then(|s| serde_json::from_str(s).ok());
    RunView {
        id: run.id,
        asset_id: run.asset_id,
        duty_cycle_id: run.duty_cycle_id,
        machine_version: run.machine_version,
        status: run.status,
        reason: run.reason,
        progress: run.progress,
        attempts: run.attempts,
        created_ms: run.created_ms,
        started_ms: run.started_ms,
        finished_ms: run.finished_ms,
        summary,
    }
}

/// The tenant's run or 404.
pub(super) async fn tenant_run(state: &AppState, tenant: &str, id: &str) -> Result<Run, ApiError> {
    state
        .store
        .run(tenant, id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("run {id}")))
}

#[utoipa::path(get, path = "/api/v1/runs/{id}", params(("id" = String, Path)),
    responses((status = 200, body = RunView), (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_one(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(path): Path<RunPath>,
) -> Result<Json<RunView>, ApiError> {
    Ok(Json(view(tenant_run(&state, &tenant.id, &path.id).await?)))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/runs", params(("id" = String, Path)),
    responses((status = 200, body = Vec<RunView>), (status = 404, body = crate::http::ErrorBody)))]
pub async fn list_of_asset(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<RunView>>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    let runs = state.store.runs_of_asset(&tenant.id, &id).await?;
    Ok(Json(runs.into_iter().map(view).collect()))
}
