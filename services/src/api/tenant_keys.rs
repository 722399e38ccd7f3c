//! /api/v1/keys: a tenant admin key lists, creates and revokes its tenant's
//! API keys (`hydrotwin keys create --admin` makes the first). Keys are
//! named by their public id, the first 16 hex digits of their SHA-256; a
//! key itself is shown once, when it is created.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};

use super::json_object::JsonObject;
use crate::http::auth::AdminAuthed;
use crate::http::{ApiError, AppState};
use crate::store::{KEY_ID_HEX, KeyInfo, sha256_hex};

/// A key to create.
#[derive(Clone, Debug, Default, Deserialize, utoipa::ToSchema)]
pub struct NewKey {
    /// A tenant admin key (default false).
    #[serde(default)]
    pub admin: bool,
}

/// A new key: shown only in this answer.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct CreatedKey {
    /// Its public id (`DELETE /api/v1/keys/{id}` revokes it).
    pub id: String,
    /// The key, for `Authorization: Bearer KEY`; it is not stored and cannot be shown again.
    pub key: String,
    pub admin: bool,
}

#[utoipa::path(get, path = "/api/v1/keys",
    responses((status = 200, body = Vec<KeyInfo>, description = "The tenant's keys, revoked ones included"),
        (status = 403, description = "Not a tenant admin key", body = crate::http::ErrorBody)))]
pub async fn list(
    State(state): State<AppState>,
    AdminAuthed(auth): AdminAuthed,
) -> Result<Json<Vec<KeyInfo>>, ApiError> {
    Ok(Json(state.store.keys(Some(&auth.tenant.id)).await?))
}

#[utoipa::path(post, path = "/api/v1/keys", request_body = NewKey,
    responses((status = 201, body = CreatedKey),
        (status = 403, description = "Not a tenant admin key", body = crate::http::ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    AdminAuthed(auth): AdminAuthed,
    JsonObject(new): JsonObject<NewKey>,
) -> Result<(StatusCode, Json<CreatedKey>), ApiError> {
    let (_, key) = state.store.create_key_with(&auth.tenant.name, new.admin).await?;
    let id = sha256_hex(&key)[..KEY_ID_HEX].to_string();
    Ok((
        StatusCode::CREATED,
        Json(CreatedKey {
            id,
            key,
            admin: new.admin,
        }),
    ))
}

#[utoipa::path(delete, path = "/api/v1/keys/{id}", params(("id" = String, Path, description = "The key's public id")),
    responses((status = 204, description = "Revoked: its calls and dashboard sessions stop at once"),
        (status = 403, description = "Not a tenant admin key", body = crate::http::ErrorBody),
        (status = 404, description = "No valid key of the tenant with that id", body = crate::http::ErrorBody)))]
pub async fn revoke(
    State(state): State<AppState>,
    AdminAuthed(auth): AdminAuthed,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    match state.store.revoke_key(Some(&auth.tenant.id), &id).await? {
        true => Ok(StatusCode::NO_CONTENT),
        false => Err(ApiError::not_found(format!(
            "valid key {}",
            crate::excerpt::excerpt(&id)
        ))),
    }
}
