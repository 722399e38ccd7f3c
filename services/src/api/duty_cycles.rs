//! POST /api/v1/assets/{id}/duty-cycles: telemetry in, queued runs out. The
//! body is parsed, checked against the asset's machine and the limits, and
//! split where its samples stop, all off the async runtime; then placed on
//! the asset's timeline (an overlap is a 409 unless `replace=true`).

use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
use serde::{Deserialize, Serialize};

use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::machine_source::{MachineText, resolve_machine};
use crate::store::{Idempotency, NewUpload, StoredChannels, TimelineEntry, UploadSegment, sha256_hex_of};
use crate::telemetry::check_epoch_span;
use crate::telemetry::{ParsedUpload, UploadLimits, parse_csv, parse_json, split, validate};

/// Query of an upload.
#[derive(Clone, Debug, Default, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct UploadQuery {
    /// Start of the first sample, epoch s, 1970..2200 (CSV with `time_s`;
    /// default: the end of the asset's timeline, i.e. the upload time or
    /// after the asset's latest duty cycle).
    pub start_s: Option<f64>,
    /// Replace the duty cycles this one overlaps (their runs and damage are
    /// removed and the asset's fatigue recounted) instead of answering 409.
    #[serde(default)]
    pub replace: bool,
    /// Accept telemetry that drives none of the machine's inputs (they run
    /// the machine's own scenario) instead of answering 422.
    #[serde(default)]
    pub scenario: bool,
}

/// The answer to an accepted upload.
#[derive(Clone, Debug, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Accepted {
    /// The run of the first duty cycle.
    pub run_id: String,
    /// False when the Idempotency-Key was seen before with the same asset and
    /// body (the earlier runs are returned; another asset or body is a 422).
    pub created: bool,
    /// Every duty cycle of the upload (one per stretch of samples between
    /// gaps longer than the limit) and its run, in time order.
    pub runs: Vec<TimelineEntry>,
    /// The duty cycles it replaced (with `replace=true`), now removed.
    pub replaced: Vec<TimelineEntry>,
}

/// Longest Idempotency-Key, characters.
const MAX_IDEMPOTENCY_KEY: usize = 200;

/// The body's format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BodyFormat {
    Csv,
    Json,
}

/// An upload parsed, checked and split, ready to store.
struct Prepared {
    /// Epoch s of the first sample, when the data or the caller says.
    start_s: Option<f64>,
    segments: Vec<UploadSegment>,
    body_sha256: String,
}

/// The CPU-bound part of an upload: parse, check, split, encode, hash.
fn prepare(
    body: &[u8],
    format: BodyFormat,
    machine: &MachineText,
    limits: &UploadLimits,
    query: &UploadQuery,
) -> Result<Prepared, ApiError> {
    let parsed: ParsedUpload = match format {
        BodyFormat::Csv => parse_csv(body)?,
        BodyFormat::Json => parse_json(body)?,
    };
    let machine = machine.build().map_err(ApiError::invalid)?;
    validate(&parsed.duty, &machine, limits, query.scenario)?;
    let start_s = parsed.start_s.or(query.start_s);
    if let Some(start) = start_s {
        let span = parsed.duty.end_time().unwrap_or(0.0);
        check_epoch_span(start, span).map_err(|e| ApiError::invalid(format!("start_s: {e}")))?;
    }
    let segments = split(&parsed, &machine, limits, query.scenario)?
        .iter()
        .map(|s| {
            Ok(UploadSegment {
                offset_s: s.offset_s,
                duration_s: s.duty.end_time().unwrap_or(0.0),
                channels_json: StoredChannels::json_of(&s.duty).map_err(|e| ApiError::invalid(e.to_string()))?,
            })
        })
        .collect::<Result<Vec<_>, ApiError>>()?;
    Ok(Prepared {
        start_s,
        segments,
        body_sha256: sha256_hex_of(body),
    })
}

#[utoipa::path(post, path = "/api/v1/assets/{id}/duty-cycles", params(("id" = String, Path), UploadQuery),
    request_body(content((String = "text/csv"), (Object = "application/json")),
        description = "CSV (text/csv: `time_s` or `t`, then channels `<what>_<unit>`) or JSON columns \
        (application/json: `{\"time_s\": [...], \"channels\": {\"p_lift_a_bar\": [...]}}`)"),
    responses((status = 202, body = Accepted), (status = 422, body = crate::http::ErrorBody),
        (status = 404, body = crate::http::ErrorBody), (status = 409, body = crate::http::ErrorBody)))]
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
    let format = if content_type.starts_with("application/json") {
        BodyFormat::Json
    } else if content_type.starts_with("text/csv") || content_type.starts_with("text/plain") {
        BodyFormat::Csv
    } else {
        return Err(ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported_media_type",
            format!("Content-Type {content_type}: send text/csv or application/json"),
        ));
    };
    let machine = resolve_machine(&state.store, &tenant.id, &asset.fields.machine)
        .await?
        .ok_or_else(|| ApiError::invalid(format!("asset {id}: machine {} is not known", asset.fields.machine)))?;
    let limits = state.limits;
    let prepared = {
        let query = query.clone();
        state
            .cpu
            .run(move || prepare(&body, format, &machine, &limits, &query))
            .await??
    };
    let prepared_after = received.elapsed();
    let accepted = crate::jobs::accept_upload(
        &state.store,
        &NewUpload {
            tenant: &tenant.id,
            asset: &asset.id,
            start_s: prepared.start_s,
            segments: &prepared.segments,
            idempotency: key.as_deref().map(|key| Idempotency {
                key,
                body_sha256: &prepared.body_sha256,
            }),
            replace: query.replace,
        },
    )
    .await?;
    if accepted.created {
        state.jobs.wake();
    }
    let first = accepted
        .runs
        .first()
        .ok_or_else(|| ApiError::internal("an upload without runs"))?;
    tracing::debug!(
        run = %first.run_id,
        duty_cycles = accepted.runs.len(),
        replaced = accepted.replaced.len(),
        prepare_ms = prepared_after.as_secs_f64() * 1e3,
        store_ms = (received.elapsed() - prepared_after).as_secs_f64() * 1e3,
        "upload accepted"
    );
    Ok((
        StatusCode::ACCEPTED,
        Json(Accepted {
            run_id: first.run_id.clone(),
            created: accepted.created,
            runs: accepted.runs,
            replaced: accepted.replaced,
        }),
    ))
}
