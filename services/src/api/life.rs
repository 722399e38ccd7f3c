//! GET /api/v1/assets/{id}/life: per hot spot the damage, remaining hours and
//! end-of-life date on the design curve, the mean life, the 95 % band from
//! the stresses' uncertainty, the estimate for unseen hours and the class S;
//! per asset the hours seen against the hour meter, the load spectrum and the
//! design working period used (domain::asset_life_report, docs/life.md); and
//! the damage after every duty cycle.

use axum::Json;
use axum::extract::{Path, State};
use serde::Serialize;

use crate::domain::{
    HotSpotLife, LoadSpectrumView, UsageView, WorkingPeriodView, asset_life_report, design_class_of, today,
};
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::DamagePoint;

/// Life of an asset.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct LifeView {
    pub asset_id: String,
    /// Today (UTC), the day the end-of-life dates count from.
    pub today: String,
    pub hot_spots: Vec<HotSpotLife>,
    /// Operating hours seen by telemetry against the hour meter, and the f1 of the unseen ones.
    pub usage: UsageView,
    /// Load spectrum of the asset's lifts (ISO 4301-1); absent without lifts.
    pub load_spectrum: Option<LoadSpectrumView>,
    /// Design working period used (ISO 12482); absent without a design class in the machine file.
    pub working_period: Option<WorkingPeriodView>,
    /// Damage per hot spot after every duty cycle, in time order (without prior damage).
    pub history: Vec<DamagePoint>,
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/life", params(("id" = String, Path)),
    responses((status = 200, body = LifeView), (status = 404, body = crate::http::ErrorBody)))]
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
    let design = design_class_of(&state.store, &tenant.id, &asset.fields.machine)
        .await
        .map_err(ApiError::internal)?;
    let report = asset_life_report(&state.store, &asset, design, today)
        .await
        .map_err(ApiError::internal)?;
    Ok(Json(LifeView {
        asset_id: id,
        today: today.to_string(),
        hot_spots: report.hot_spots,
        usage: report.usage,
        load_spectrum: report.load_spectrum,
        working_period: report.working_period,
        history: state.store.damage_history(&asset.id).await?,
    }))
}
