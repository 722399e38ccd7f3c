//! GET /api/v1/runs/{id}/recording.rrd: the run's Rerun recording (the
//! deformed structure coloured by weld stress, every series, the input
//! events), as stored by the worker; open it with `rerun FILE.rrd`.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::http::header::{CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::response::{IntoResponse, Response};

use super::runs::tenant_run;
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};

#[utoipa::path(get, path = "/api/v1/runs/{id}/recording.rrd", params(("id" = String, Path)),
    responses(
        (status = 200, description = "The run's Rerun recording (.rrd)", body = [u8],
            content_type = "application/octet-stream"),
        (status = 404, description = "No such run of the tenant (`not_found`), or its recording is not \
            (yet) available (`not_available`)", body = crate::http::ErrorBody)))]
pub async fn recording(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let run = tenant_run(&state, &tenant.id, &id).await?;
    let bytes = state.store.recording(&run.id).await?.ok_or_else(|| {
        ApiError::new(
            StatusCode::NOT_FOUND,
            "not_available",
            format!(
                "the recording of run {} is not available (the run is {:?})",
                run.id, run.status
            )
            .to_lowercase(),
        )
    })?;
    Ok((
        [
            (CONTENT_TYPE, "application/octet-stream".to_string()),
            (
                CONTENT_DISPOSITION,
                format!("attachment; filename=\"run-{}.rrd\"", run.id),
            ),
        ],
        bytes,
    )
        .into_response())
}
