//! /api/v1/assets: a tenant's physical machines.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use hydrotwin_core::fatigue::CivilDate;
use hydrotwin_core::fatigue::coverage::RecordingMethod;

use super::json_object::JsonObject;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::machine_source::resolve_machine;
use crate::store::{Asset, NewAsset};
use crate::twin::follow_machine_file;

/// Longest serial number, characters.
pub const MAX_SERIAL_CHARS: usize = 100;
/// Commissioning years accepted.
pub const COMMISSIONED_YEARS: std::ops::RangeInclusive<i64> = 1900..=2200;
/// Largest prior or allowed Miner damage.
pub const MAX_DAMAGE: f64 = 10.0;

/// Checks an asset's fields; errors name the field and quote at most an
/// excerpt of what was sent.
async fn check(state: &AppState, tenant: &str, new: &NewAsset) -> Result<(), ApiError> {
    let quoted = |text: &str| crate::excerpt::excerpt(text).into_owned();
    if resolve_machine(&state.store, tenant, &new.machine).await?.is_none() {
        return Err(ApiError::invalid(format!(
            "machine: no machine {}",
            quoted(&new.machine)
        )));
    }
    let serial_chars = new.serial.chars().count();
    if new.serial.trim().is_empty() || serial_chars > MAX_SERIAL_CHARS || new.serial.chars().any(char::is_control) {
        return Err(ApiError::invalid(format!(
            "serial: 1 to {MAX_SERIAL_CHARS} characters without control characters, got {serial_chars} (`{}`)",
            quoted(&new.serial)
        )));
    }
    match CivilDate::parse(&new.commissioned) {
        None => {
            return Err(ApiError::invalid(format!(
                "commissioned: `{}` is not a date YYYY-MM-DD",
                quoted(&new.commissioned)
            )));
        }
        Some(date) if !COMMISSIONED_YEARS.contains(&date.year) => {
            return Err(ApiError::invalid(format!(
                "commissioned: year {} is not between {} and {}",
                date.year,
                COMMISSIONED_YEARS.start(),
                COMMISSIONED_YEARS.end()
            )));
        }
        Some(_) => {}
    }
    if !(new.prior_damage.is_finite() && (0.0..=MAX_DAMAGE).contains(&new.prior_damage)) {
        return Err(ApiError::invalid(format!(
            "prior_damage: must be between 0 and {MAX_DAMAGE}, got {:e}",
            new.prior_damage
        )));
    }
    if !(new.allowed_damage.is_finite() && new.allowed_damage > 0.0 && new.allowed_damage <= MAX_DAMAGE) {
        return Err(ApiError::invalid(format!(
            "allowed_damage: must be > 0 and at most {MAX_DAMAGE}, got {:e}",
            new.allowed_damage
        )));
    }
    if !(new.hours_per_day > 0.0 && new.hours_per_day <= 24.0) {
        return Err(ApiError::invalid("hours_per_day: must be in (0, 24]"));
    }
    if let Some(method) = &new.recording_method
        && RecordingMethod::parse(method).is_none()
    {
        let known: Vec<&str> = RecordingMethod::ALL.iter().map(|m| m.name()).collect();
        return Err(ApiError::invalid(format!(
            "recording_method: `{}` is not one of {}",
            crate::excerpt::excerpt(method),
            known.join(", ")
        )));
    }
    Ok(())
}

#[utoipa::path(get, path = "/api/v1/assets", responses((status = 200, body = Vec<Asset>)))]
pub async fn list(State(state): State<AppState>, Authed(tenant): Authed) -> Result<Json<Vec<Asset>>, ApiError> {
    Ok(Json(state.store.assets(&tenant.id).await?))
}

#[utoipa::path(post, path = "/api/v1/assets", request_body = NewAsset,
    responses((status = 201, body = Asset), (status = 422, body = crate::http::ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    JsonObject(new): JsonObject<NewAsset>,
) -> Result<(StatusCode, Json<Asset>), ApiError> {
    check(&state, &tenant.id, &new).await?;
    let asset = state.store.create_asset(&tenant.id, &new).await?;
    follow_machine_file(&state.store, &tenant.id, &asset).await?;
    Ok((StatusCode::CREATED, Json(asset)))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}", params(("id" = String, Path)),
    responses((status = 200, body = Asset), (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_one(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Asset>, ApiError> {
    let asset = state.store.asset(&tenant.id, &id).await?;
    asset
        .map(Json)
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))
}

#[utoipa::path(put, path = "/api/v1/assets/{id}", params(("id" = String, Path)), request_body = NewAsset,
    responses((status = 200, body = Asset), (status = 404, body = crate::http::ErrorBody)))]
pub async fn update(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(new): JsonObject<NewAsset>,
) -> Result<Json<Asset>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    check(&state, &tenant.id, &new).await?;
    state.store.update_asset(&tenant.id, &id, &new).await?;
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    // another machine: a new version for every duty cycle, whose runs are queued again
    if follow_machine_file(&state.store, &tenant.id, &asset).await?.is_some() {
        state.jobs.wake();
    }
    Ok(Json(asset))
}

#[utoipa::path(delete, path = "/api/v1/assets/{id}", params(("id" = String, Path)),
    responses((status = 204), (status = 404, body = crate::http::ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    if state.store.delete_asset(&tenant.id, &id).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::not_found(format!("asset {id}")))
    }
}
