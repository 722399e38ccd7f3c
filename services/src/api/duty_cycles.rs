//! POST /api/v1/assets/{id}/duty-cycles: telemetry in, a queued run out.

use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
use serde::{Deserialize, Serialize};

use super::upload::{parse_csv, parse_json, validate};
use crate::machine_source::resolve_machine;
use crate::server::auth::Authed;
use crate::server::{ApiError, AppState};
use crate::store::{Idempotency, NewDutyCycle, now_ms, sha256_hex_of};

/// Query of an upload.
#[derive(Clone, Debug, Default, Deserialize, utoipa::IntoParams)]
pub struct UploadQuery {
    /// Start of the first sample, epoch s (CSV with `time_s`; default: the upload time).
    pub start_s: Option<f64>,
}

/// The answer to an accepted upload.
#[derive(Clone, Debug, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Accepted {
    pub run_id: String,
    /// False when the Idempotency-Key was seen before with the same asset and
    /// body (the earlier run is returned; another asset or body is a 422).
    pub created: bool,
}

/// Longest Idempotency-Key, characters.
const MAX_IDEMPOTENCY_KEY: usize = 200;

#[utoipa::path(post, path = "/api/v1/assets/{id}/duty-cycles", params(("id" = String, Path), UploadQuery),
    request_body(content = String, description = "CSV (text/csv) or JSON columns (application/json)"),
    responses((status = 202, body = Accepted), (status = 422, body = crate::server::ErrorBody),
        (status = 404, body = crate::server::ErrorBody)))]
pub async fn upload(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
    Query(query): Query<UploadQuery>,
    headers: HeaderMap,
    body: Bytes,
) -> Result<(StatusCode, Json<Accepted>), ApiError> {
    let received = std::time::Instant::now();
    let asset = state
        .store
        .asset(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("asset {id}")))?;
    let key = match headers.get("idempotency-key") {
        None => None,
        Some(v) => {
            let k = v
                .to_str()
                .map_err(|_| ApiError::bad_request("Idempotency-Key: not ASCII"))?;
            if k.is_empty() || k.len() > MAX_IDEMPOTENCY_KEY {
                return Err(ApiError::bad_request("Idempotency-Key: 1 to 200 characters"));
            }
            Some(k.to_string())
        }
    };
    let content_type = headers
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("text/csv");
    let parsed = if content_type.starts_with("application/json") {
        parse_json(&body)
    } else if content_type.starts_with("text/csv") || content_type.starts_with("text/plain") {
        parse_csv(&body)
    } else {
        return Err(ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported_media_type",
            format!("Content-Type {content_type}: send text/csv or application/json"),
        ));
    }
    .map_err(ApiError::invalid)?;
    let parsed_after = received.elapsed();
    let machine_text = resolve_machine(&state.store, &tenant.id, &asset.fields.machine)
        .await?
        .ok_or_else(|| ApiError::invalid(format!("asset {id}: machine {} is not known", asset.fields.machine)))?;
    let duty = parsed.duty;
    let limits = state.limits;
    let duty = tokio::task::spawn_blocking(move || -> Result<_, String> {
        let machine = machine_text.build()?;
        validate(&duty, &machine, &limits)?;
        Ok(duty)
    })
    .await
    .map_err(ApiError::internal)?
    .map_err(ApiError::invalid)?;
    let validated_after = received.elapsed();
    let start_s = parsed.start_s.or(query.start_s).unwrap_or(now_ms() as f64 * 1e-3);
    if !start_s.is_finite() {
        return Err(ApiError::invalid("start_s: not finite"));
    }
    let body_sha256 = sha256_hex_of(&body);
    let (run_id, created) = state
        .store
        .accept_duty_cycle(&NewDutyCycle {
            tenant: &tenant.id,
            asset: &asset.id,
            start_s,
            duty: &duty,
            idempotency: key.as_deref().map(|key| Idempotency {
                key,
                body_sha256: &body_sha256,
            }),
        })
        .await?;
    if created {
        state.jobs.wake();
    }
    tracing::debug!(
        run = %run_id,
        parse_ms = parsed_after.as_secs_f64() * 1e3,
        validate_ms = (validated_after - parsed_after).as_secs_f64() * 1e3,
        store_ms = (received.elapsed() - validated_after).as_secs_f64() * 1e3,
        "duty cycle accepted"
    );
    Ok((StatusCode::ACCEPTED, Json(Accepted { run_id, created })))
}
