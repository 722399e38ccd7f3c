//! Calibrations of an asset's twin: `POST /api/v1/assets/{id}/calibrations`
//! queues a job over chosen duty cycles (202, then poll
//! `GET /api/v1/calibrations/{id}` for its progress and result); the asset's
//! history at `GET /api/v1/assets/{id}/calibrations`. A done calibration
//! made a new machine version valid from the earliest of its duty cycles,
//! and the runs it changes are simulated again.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use hydrotwin_core::machine::MachineDescription;
use serde::{Deserialize, Serialize};

use super::json_object::JsonObject;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::{CalibrationJob, CalibrationTrigger, NewCalibration, RunStatus, version_for};
use crate::twin::{CalibrationReport, asset_versions, version_format};

/// Most duty cycles one calibration is fitted to (each is run about six times with its sensitivities).
pub const MAX_DUTY_CYCLES: usize = 20;

/// Duty cycles a calibration takes when the request names none: the asset's latest.
pub const DEFAULT_DUTY_CYCLES: i64 = 3;

/// What a client asks to calibrate.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationRequest {
    /// Duty cycle ids of the asset (see `duty_cycle_id` of its runs); absent: its latest three.
    #[serde(default)]
    pub duty_cycles: Vec<String>,
    /// Paths listed in the machine's `[[calibration.parameters]]`; absent: all of them.
    #[serde(default)]
    pub parameters: Vec<String>,
    /// Levenberg-Marquardt iterations before giving up (1 to 50, default 15).
    #[serde(default)]
    pub max_iterations: Option<i64>,
}

/// A calibration as the API shows it.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct CalibrationView {
    pub id: String,
    pub asset_id: String,
    pub status: RunStatus,
    pub trigger: CalibrationTrigger,
    pub duty_cycles: Vec<String>,
    /// Paths fitted (empty: every parameter the machine lists).
    pub parameters: Vec<String>,
    /// 0..1; the number of evaluations is not known in advance, so it grows
    /// against a typical six and reaches 1 only at the end.
    pub progress: f64,
    /// Why it failed.
    pub reason: Option<String>,
    /// The machine version it started from and the one it made.
    pub base_version: Option<i64>,
    pub result_version: Option<i64>,
    pub attempts: i64,
    pub created_ms: i64,
    pub started_ms: Option<i64>,
    pub finished_ms: Option<i64>,
    /// Estimates with their standard errors, fits per channel before and after (when done).
    pub report: Option<CalibrationReport>,
}

pub(crate) fn view(job: CalibrationJob) -> CalibrationView {
    CalibrationView {
        report: job.report.and_then(|r| serde_json::from_value(r).ok()),
        id: job.id,
        asset_id: job.asset_id,
        status: job.status,
        trigger: job.trigger,
        duty_cycles: job.duty_cycle_ids,
        parameters: job.parameters,
        progress: job.progress,
        reason: job.reason,
        base_version: job.base_version,
        result_version: job.result_version,
        attempts: job.attempts,
        created_ms: job.created_ms,
        started_ms: job.started_ms,
        finished_ms: job.finished_ms,
    }
}

#[utoipa::path(post, path = "/api/v1/assets/{id}/calibrations", params(("id" = String, Path)),
    request_body = CalibrationRequest,
    responses((status = 202, body = CalibrationView, description = "queued; poll Location"),
        (status = 404, body = crate::http::ErrorBody), (status = 409, body = crate::http::ErrorBody,
        description = "a calibration of the asset is queued or running"),
        (status = 422, body = crate::http::ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(request): JsonObject<CalibrationRequest>,
) -> Result<(StatusCode, HeaderMap, Json<CalibrationView>), ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    let duty_cycles = if request.duty_cycles.is_empty() {
        state.store.latest_duty_cycles(&id, DEFAULT_DUTY_CYCLES).await?
    } else {
        request.duty_cycles.clone()
    };
    if duty_cycles.is_empty() {
        return Err(ApiError::invalid(format!(
            "duty_cycles: asset {id} has no duty cycles yet; upload telemetry first"
        )));
    }
    if duty_cycles.len() > MAX_DUTY_CYCLES {
        return Err(ApiError::invalid(format!(
            "duty_cycles: {} given, at most {MAX_DUTY_CYCLES}",
            duty_cycles.len()
        )));
    }
    let mut latest = f64::NEG_INFINITY;
    for (k, duty_id) in duty_cycles.iter().enumerate() {
        if duty_cycles[..k].contains(duty_id) {
            return Err(ApiError::invalid(format!(
                "duty_cycles[{k}]: {} is listed twice",
                crate::excerpt::excerpt(duty_id)
            )));
        }
        match state.store.duty_cycle_start(duty_id).await? {
            Some((asset_id, start_s)) if asset_id == id => latest = latest.max(start_s),
            _ => {
                return Err(ApiError::invalid(format!(
                    "duty_cycles[{k}]: {} is not a duty cycle of asset {id}",
                    crate::excerpt::excerpt(duty_id)
                )));
            }
        }
    }
    let max_iterations = request.max_iterations.unwrap_or(15);
    if !(1..=50).contains(&max_iterations) {
        return Err(ApiError::invalid("max_iterations: must be 1 to 50"));
    }
    let versions = asset_versions(&state.store, &tenant.id, &asset).await?;
    let base = version_for(&versions, latest).ok_or_else(|| ApiError::internal("an asset without a version"))?;
    let description = MachineDescription::parse(&base.text, version_format(base)).map_err(ApiError::internal)?;
    check_parameters(&description, &request.parameters, "parameters")?;
    let calibration = state
        .store
        .queue_calibration(&NewCalibration {
            tenant: &tenant.id,
            asset: &id,
            trigger: CalibrationTrigger::Request,
            duty_cycle_ids: &duty_cycles,
            parameters: &request.parameters,
            max_iterations,
        })
        .await?;
    state.jobs.wake();
    let job = state
        .store
        .calibration(&tenant.id, &calibration)
        .await?
        .ok_or_else(|| ApiError::internal("a queued calibration vanished"))?;
    let mut headers = HeaderMap::new();
    if let Ok(location) = HeaderValue::from_str(&format!("/api/v1/calibrations/{calibration}")) {
        headers.insert(header::LOCATION, location);
    }
    Ok((StatusCode::ACCEPTED, headers, Json(view(job))))
}

/// Checks that the machine lists calibration parameters and that every
/// path in `paths` is one of them; errors name `field`.
pub(crate) fn check_parameters(
    description: &MachineDescription,
    paths: &[String],
    field: &str,
) -> Result<(), ApiError> {
    let listed: Vec<&str> = description
        .calibration
        .parameters
        .iter()
        .map(|p| p.path.as_str())
        .collect();
    if listed.is_empty() {
        return Err(ApiError::invalid(format!(
            "machine {} lists no [[calibration.parameters]]; add them to its file to calibrate it",
            description.name
        )));
    }
    for (k, path) in paths.iter().enumerate() {
        if !listed.contains(&path.as_str()) {
            return Err(ApiError::invalid(format!(
                "{field}[{k}]: {} is not listed in the machine's [[calibration.parameters]] (listed: {})",
                crate::excerpt::excerpt(path),
                listed.join(", ")
            )));
        }
    }
    Ok(())
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/calibrations", params(("id" = String, Path)),
    responses((status = 200, body = Vec<CalibrationView>, description = "oldest first"),
        (status = 404, body = crate::http::ErrorBody)))]
pub async fn list(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<CalibrationView>>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    let jobs = state.store.calibrations_of_asset(&id).await?;
    Ok(Json(jobs.into_iter().map(view).collect()))
}

#[utoipa::path(get, path = "/api/v1/calibrations/{id}", params(("id" = String, Path)),
    responses((status = 200, body = CalibrationView), (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_one(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<CalibrationView>, ApiError> {
    state
        .store
        .calibration(&tenant.id, &id)
        .await?
        .map(|j| Json(view(j)))
        .ok_or_else(|| ApiError::not_found(format!("calibration {id}")))
}
