//! `/api/v1/assets/{id}/recalibration`: when the service recalibrates an
//! asset by itself (a run's worst sensor misfit above `fit_ratio` times the
//! noise queues a calibration over its latest duty cycles). PUT sets it,
//! DELETE turns it off, GET reads it (404 when off).

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use hydrotwin_core::machine::MachineDescription;

use super::calibrations::{MAX_DUTY_CYCLES, check_parameters};
use super::json_object::JsonObject;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::RecalibrationPolicy;
use crate::twin::{asset_versions, version_format};

#[utoipa::path(get, path = "/api/v1/assets/{id}/recalibration", params(("id" = String, Path)),
    responses((status = 200, body = RecalibrationPolicy),
        (status = 404, body = crate::http::ErrorBody, description = "no such asset, or no automatic recalibration")))]
pub async fn get_policy(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<RecalibrationPolicy>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    state
        .store
        .recalibration_policy(&id)
        .await?
        .map(Json)
        .ok_or_else(|| ApiError::not_found(format!("automatic recalibration of asset {id}")))
}

#[utoipa::path(put, path = "/api/v1/assets/{id}/recalibration", params(("id" = String, Path)),
    request_body = RecalibrationPolicy,
    responses((status = 200, body = RecalibrationPolicy), (status = 404, body = crate::http::ErrorBody),
        (status = 422, body = crate::http::ErrorBody)))]
pub async fn put_policy(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(policy): JsonObject<RecalibrationPolicy>,
) -> Result<Json<RecalibrationPolicy>, ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    if !(policy.fit_ratio.is_finite() && policy.fit_ratio >= 1.0) {
        return Err(ApiError::invalid(
            "fit_ratio: must be finite and at least 1 (an RMS error of one noise is a perfect fit)",
        ));
    }
    if !(1..=MAX_DUTY_CYCLES as i64).contains(&policy.duty_cycles) {
        return Err(ApiError::invalid(format!(
            "duty_cycles: must be 1 to {MAX_DUTY_CYCLES}"
        )));
    }
    let versions = asset_versions(&state.store, &tenant.id, &asset).await?;
    let latest = versions
        .last()
        .ok_or_else(|| ApiError::internal("an asset without a version"))?;
    let description = MachineDescription::parse(&latest.text, version_format(latest)).map_err(ApiError::internal)?;
    check_parameters(&description, &policy.parameters, "parameters")?;
    state.store.set_recalibration_policy(&id, Some(&policy)).await?;
    Ok(Json(policy))
}

#[utoipa::path(delete, path = "/api/v1/assets/{id}/recalibration", params(("id" = String, Path)),
    responses((status = 204), (status = 404, body = crate::http::ErrorBody)))]
pub async fn delete_policy(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    state.store.set_recalibration_policy(&id, None).await?;
    Ok(StatusCode::NO_CONTENT)
}
