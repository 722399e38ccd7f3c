//! `PUT /api/v1/assets/{id}/calibration-uncertainty`: the relative standard
//! uncertainty of each hot spot's stress scale that the asset's calibrated
//! parameters leave (from the calibration's parameter covariance), the
//! input u_cal of the life band (docs/life.md, section 2). A value must be
//! finite and in [0, 1); a bad one is a 422 naming the hot spot, and
//! nothing is stored.

use std::collections::BTreeMap;

use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};

use super::json_object::JsonObject;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};

/// Relative standard uncertainty of the stress scale per hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationUncertainty {
    /// Hot spot id -> relative standard uncertainty (0.03: +-3 %, one standard deviation).
    pub hot_spots: BTreeMap<String, f64>,
}

#[utoipa::path(put, path = "/api/v1/assets/{id}/calibration-uncertainty", params(("id" = String, Path)),
    request_body = CalibrationUncertainty,
    responses((status = 200, body = CalibrationUncertainty, description = "every hot spot's value now stored"),
        (status = 404, body = crate::http::ErrorBody), (status = 422, body = crate::http::ErrorBody)))]
pub async fn put(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    JsonObject(body): JsonObject<CalibrationUncertainty>,
) -> Result<Json<CalibrationUncertainty>, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    for (hot_spot, sd) in &body.hot_spots {
        if !(sd.is_finite() && (0.0..1.0).contains(sd)) {
            return Err(ApiError::invalid(format!(
                "hot_spots.{}: must be finite and in [0, 1), got {sd}",
                crate::excerpt::excerpt(hot_spot)
            )));
        }
    }
    for (hot_spot, sd) in &body.hot_spots {
        state.store.set_calibration_uncertainty(&id, hot_spot, *sd).await?;
    }
    let stored = state.store.calibration_uncertainties(&id).await?;
    Ok(Json(CalibrationUncertainty {
        hot_spots: stored.into_iter().collect(),
    }))
}
