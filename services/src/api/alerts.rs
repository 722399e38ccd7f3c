//! Alerts (crate::alerts): `GET /api/v1/alerts` lists the tenant's alerts,
//! `PUT /api/v1/assets/{id}/alert-thresholds` sets when an asset's fire
//! (checked again at once), `PUT /api/v1/webhook` sets the tenant's webhook.

use axum::Json;
use axum::extract::{Path, Query, State};
use serde::Deserialize;

use super::json_object::JsonObject;
use crate::alerts::evaluate_and_notify;
use crate::alerts::webhook::check_url;
use crate::domain::today;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::{Alert, AlertThresholds, Webhook};

/// Query of `GET /api/v1/alerts`.
#[derive(Debug, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct AlertQuery {
    /// Also the cleared alerts (default: open ones only).
    #[serde(default)]
    pub all: bool,
}

#[utoipa::path(get, path = "/api/v1/alerts", params(AlertQuery),
    responses((status = 200, body = Vec<Alert>, description = "newest first")))]
pub async fn list(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Query(query): Query<AlertQuery>,
) -> Result<Json<Vec<Alert>>, ApiError> {
    Ok(Json(state.store.alerts(&tenant.id, !query.all).await?))
}

fn check(t: &AlertThresholds) -> Result<(), ApiError> {
    if let Some(s) = t.damage_share
        && !(s.is_finite() && s > 0.0)
    {
        return Err(ApiError::invalid("damage_share: must be finite and > 0"));
    }
    if let Some(h) = t.remaining_hours
        && !(h.is_finite() && h >= 0.0)
    {
        return Err(ApiError::invalid("remaining_hours: must be finite and >= 0"));
    }
    if t.assessment_notice_days.is_some_and(|d| d < 0) {
        return Err(ApiError::invalid("assessment_notice_days: must be >= 0"));
    }
    if !(1..=100).contains(&t.special_assessment_years) {
        return Err(ApiError::invalid("special_assessment_years: must be in 1..=100"));
    }
    Ok(())
}

#[utoipa::path(put, path = "/api/v1/assets/{id}/alert-thresholds", params(("id" = String, Path)),
    request_body = AlertThresholds,
    responses((status = 200, body = AlertThresholds), (status = 404, body = crate::http::ErrorBody),
        (status = 422, body = crate::http::ErrorBody)))]
pub async fn put_thresholds(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(thresholds): JsonObject<AlertThresholds>,
) -> Result<Json<AlertThresholds>, ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    check(&thresholds)?;
    state.store.put_alert_thresholds(&id, &thresholds).await?;
    evaluate_and_notify(&state.store, &tenant.id, &asset, today()).await;
    Ok(Json(thresholds))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/alert-thresholds", params(("id" = String, Path)),
    responses((status = 200, body = AlertThresholds), (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_thresholds(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<AlertThresholds>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    let t = state.store.alert_thresholds(&id).await?;
    t.map(Json)
        .ok_or_else(|| ApiError::not_found(format!("alert thresholds of asset {id}")))
}

#[utoipa::path(put, path = "/api/v1/webhook", request_body = Webhook,
    responses((status = 200, body = Webhook, description = "the url (the secret is not answered)"),
        (status = 422, body = crate::http::ErrorBody)))]
pub async fn put_webhook(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    JsonObject(hook): JsonObject<Webhook>,
) -> Result<Json<Webhook>, ApiError> {
    check_url(&hook.url).map_err(ApiError::invalid)?;
    if hook.secret.len() < 16 {
        return Err(ApiError::invalid("secret: must have at least 16 characters"));
    }
    state.store.put_webhook(&tenant.id, &hook).await?;
    Ok(Json(hook))
}
