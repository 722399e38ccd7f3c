//! `GET /api/v1/assets/{id}/machine-versions`: the versions of the machine
//! description an asset is simulated with (the file, then each
//! calibration), and `.../{version}`: one version's file, the exact text
//! its runs were simulated with.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::header;
use axum::response::IntoResponse;

use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::MachineVersion;
use crate::twin::asset_versions;

#[utoipa::path(get, path = "/api/v1/assets/{id}/machine-versions", params(("id" = String, Path)),
    responses((status = 200, body = Vec<MachineVersion>, description = "oldest first"),
        (status = 404, body = crate::http::ErrorBody)))]
pub async fn list(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<MachineVersion>>, ApiError> {
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    Ok(Json(asset_versions(&state.store, &tenant.id, &asset).await?))
}

#[utoipa::path(get, path = "/api/v1/assets/{id}/machine-versions/{version}",
    params(("id" = String, Path), ("version" = i64, Path)),
    responses((status = 200, content_type = "application/toml", body = String, description = "the machine file"),
        (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_one(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path((id, version)): Path<(String, i64)>,
) -> Result<impl IntoResponse, ApiError> {
    if state.store.asset(&tenant.id, &id).await?.is_none() {
        return Err(ApiError::not_found(format!("asset {id}")));
    }
    let v = state
        .store
        .machine_version(&id, version)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("version {version} of asset {id}")))?;
    let content_type = if v.format == "json" {
        "application/json"
    } else {
        "application/toml"
    };
    Ok(([(header::CONTENT_TYPE, content_type)], v.text))
}
