//! /api/v1/assets/{id}/hour-meter: the asset's hour-meter readings, the
//! operating hours it declares beside its telemetry (ISO 12482 monitoring;
//! docs/life.md). A meter only counts up: a reading below an earlier one or
//! above a later one is refused, naming the field, and nothing is stored.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use hydrotwin_core::fatigue::CivilDate;

use super::json_object::JsonObject;
use crate::domain::today;
use crate::excerpt::excerpt;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::HourMeterReading;

/// Checks a reading against the asset's readings; errors name the field.
fn check(reading: &HourMeterReading, stored: &[HourMeterReading]) -> Result<(), ApiError> {
    let Some(day) = CivilDate::parse(&reading.read_on) else {
        return Err(ApiError::invalid(format!(
            "read_on: `{}` is not a date YYYY-MM-DD",
            excerpt(&reading.read_on)
        )));
    };
    if day > today() {
        return Err(ApiError::invalid(format!("read_on: {day} is in the future")));
    }
    if !(reading.hours.is_finite() && reading.hours >= 0.0) {
        return Err(ApiError::invalid("hours: must be finite and >= 0"));
    }
    for other in stored.iter().filter(|o| o.read_on != reading.read_on) {
        let earlier = other.read_on < reading.read_on;
        if earlier && other.hours > reading.hours {
            return Err(ApiError::invalid(format!(
                "hours: {} h on {} is below the reading of {} h on {}",
                reading.hours, reading.read_on, other.hours, other.read_on
            )));
        }
        if !earlier && other.hours < reading.hours {
            return Err(ApiError::invalid(format!(
                "hours: {} h on {} is above the later reading of {} h on {}",
                reading.hours, reading.read_on, other.hours, other.read_on
            )));
        }
    }
    Ok(())
}

#[utoipa::path(post, path = "/api/v1/assets/{id}/hour-meter", params(("id" = String, Path)),
    request_body = HourMeterReading,
    responses((status = 201, body = Vec<HourMeterReading>, description = "all readings of the asset, oldest first"),
        (status = 404, body = crate::http::ErrorBody), (status = 422, body = crate::http::ErrorBody)))]
pub async fn add(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(reading): JsonObject<HourMeterReading>,
) -> Result<(StatusCode, Json<Vec<HourMeterReading>>), ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    let stored = state.store.hour_meter_readings(&id).await?;
    check(&reading, &stored)?;
    state.store.put_hour_meter_reading(&id, &reading).await?;
    crate::alerts::evaluate_and_notify(&state.store, &tenant.id, &asset, today()).await;
    Ok((StatusCode::CREATED, Json(state.store.hour_meter_readings(&id).await?)))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/hour-meter", params(("id" = String, Path)),
    responses((status = 200, body = Vec<HourMeterReading>), (status = 404, body = crate::http::ErrorBody)))]
pub async fn list(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<HourMeterReading>>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    Ok(Json(state.store.hour_meter_readings(&id).await?))
}
