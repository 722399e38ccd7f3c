//! GET /api/v1/assets/{id}/life: damage, remaining hours and end-of-life date
//! per hot spot (core::fatigue::life), and the damage after every duty cycle.

use axum::Json;
use axum::extract::{Path, State};
use hydrotwin_core::fatigue::CivilDate;
use serde::Serialize;

use crate::jobs::{HotSpotLife, asset_life};
use crate::server::auth::Authed;
use crate::server::{ApiError, AppState};
use crate::store::{DamagePoint, now_ms};

/// Life of an asset.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct LifeView {
    pub asset_id: String,
    /// Today (UTC), the day the end-of-life dates count from.
    pub today: String,
    pub hot_spots: Vec<HotSpotLife>,
    /// Damage per hot spot after every duty cycle, in time order (without prior damage).
    pub history: Vec<DamagePoint>,
}

/// Today's UTC date.
pub fn today() -> CivilDate {
    CivilDate::from_days_since_epoch(now_ms().div_euclid(86_400_000))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/life", params(("id" = String, Path)),
    responses((status = 200, body = LifeView), (status = 404, body = crate::server::ErrorBody)))]
pub async fn life(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<LifeView>, ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    let today = today();
    let hot_spots = asset_life(&state.store, &asset, today)
        .await
        .map_err(ApiError::internal)?;
    Ok(Json(LifeView {
        asset_id: id,
        today: today.to_string(),
        hot_spots,
        history: state.store.damage_history(&asset.id).await?,
    }))
}
