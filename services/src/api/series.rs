//! GET /api/v1/runs/{id}/series/{hot_spot}: a hot spot's stress series, in a
//! time window, raw (exactly as computed) or decimated to min/max per bucket
//! so peaks survive; JSON or CSV.

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::header::CONTENT_TYPE;
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::runs::tenant_run;
use crate::domain::series_names::{TIME_S, hot_spot_of, hot_spot_stress};
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::RunStatus;

/// Window, decimation and format.
#[derive(Clone, Debug, Default, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SeriesQuery {
    /// Start of the window, s from the start of the duty cycle.
    pub from_s: Option<f64>,
    /// End of the window, s.
    pub to_s: Option<f64>,
    /// At most this many buckets (min/max each); without it every sample.
    pub buckets: Option<usize>,
    /// `json` (default) or `csv`.
    pub format: Option<String>,
}

/// Min and max of one bucket of samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Bucket {
    pub t_start_s: f64,
    pub t_end_s: f64,
    pub min_pa: f64,
    pub max_pa: f64,
    pub samples: usize,
}

/// A series answer.
#[derive(Clone, Debug, Serialize, Deserialize, utoipa::ToSchema)]
pub struct SeriesView {
    pub run_id: String,
    pub hot_spot: String,
    pub unit: String,
    /// Raw samples (without `buckets`).
    pub time_s: Option<Vec<f64>>,
    pub stress_pa: Option<Vec<f64>>,
    /// Decimated (with `buckets`).
    pub buckets: Option<Vec<Bucket>>,
}

/// The indices of the sorted times within `[from_s, to_s]` (open ends: no limit).
pub fn window(time_s: &[f64], from_s: Option<f64>, to_s: Option<f64>) -> std::ops::Range<usize> {
    let from = from_s.unwrap_or(f64::NEG_INFINITY);
    let to = to_s.unwrap_or(f64::INFINITY);
    let lo = time_s.partition_point(|t| *t < from);
    let hi = time_s.partition_point(|t| *t <= to).max(lo);
    lo..hi
}

/// Splits samples into at most `n` buckets of consecutive samples, min/max each.
pub fn decimate(time_s: &[f64], values: &[f64], n: usize) -> Vec<Bucket> {
    if values.is_empty() || n == 0 {
        return Vec::new();
    }
    let per = values.len().div_ceil(n);
    time_s
        .chunks(per)
        .zip(values.chunks(per))
        .map(|(t, v)| Bucket {
            t_start_s: t[0],
            t_end_s: t[t.len() - 1],
            min_pa: v.iter().copied().fold(f64::INFINITY, f64::min),
            max_pa: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            samples: v.len(),
        })
        .collect()
}

#[utoipa::path(get, path = "/api/v1/runs/{id}/series", params(("id" = String, Path)),
    responses((status = 200, body = Vec<String>), (status = 404, body = crate::http::ErrorBody)))]
pub async fn names(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<String>>, ApiError> {
    tenant_run(&state, &tenant.id, &id).await?;
    let names = state.store.series_names(&id).await?;
    Ok(Json(
        names
            .iter()
            .filter_map(|n| hot_spot_of(n).map(str::to_string))
            .collect(),
    ))
}

#[utoipa::path(get, path = "/api/v1/runs/{id}/series/{hot_spot}",
    params(("id" = String, Path), ("hot_spot" = String, Path), SeriesQuery),
    responses((status = 200, content((SeriesView = "application/json"), (String = "text/csv")),
            description = "The series (`format=csv`: as CSV)"),
        (status = 404, body = crate::http::ErrorBody),
        (status = 409, description = "The run is not done yet", body = crate::http::ErrorBody)))]
pub async fn series(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path((id, hot_spot)): Path<(String, String)>,
    Query(query): Query<SeriesQuery>,
) -> Result<Response, ApiError> {
    let run = tenant_run(&state, &tenant.id, &id).await?;
    if run.status != RunStatus::Done {
        return Err(ApiError::new(
            axum::http::StatusCode::CONFLICT,
            "not_ready",
            format!("run {id} is {:?}, its series exist when it is done", run.status),
        ));
    }
    let stress = state
        .store
        .series(&id, &hot_spot_stress(&hot_spot))
        .await?
        .ok_or_else(|| ApiError::not_found(format!("hot spot {hot_spot} in run {id}")))?;
    let time = state.store.series(&id, TIME_S).await?.unwrap_or_default();
    // cutting, decimating and writing a long series takes a while: off the runtime
    state
        .cpu
        .run(move || answer(id, hot_spot, &time, &stress, &query))
        .await?
}

/// The answer over the window of `query`: raw or decimated, JSON or CSV.
fn answer(
    id: String,
    hot_spot: String,
    time: &[f64],
    stress: &[f64],
    query: &SeriesQuery,
) -> Result<Response, ApiError> {
    let range = window(time, query.from_s, query.to_s);
    let (time, stress) = (
        &time[range.clone()],
        &stress[range.start.min(stress.len())..range.end.min(stress.len())],
    );
    let csv = match query.format.as_deref() {
        None | Some("json") => false,
        Some("csv") => true,
        Some(other) => return Err(ApiError::bad_request(format!("format: `{other}`, use json or csv"))),
    };
    let buckets = query.buckets.map(|n| decimate(time, stress, n));
    if csv {
        let mut out = String::new();
        match &buckets {
            Some(b) => {
                out.push_str("t_start_s,t_end_s,min_pa,max_pa,samples\n");
                for b in b {
                    out.push_str(&format!(
                        "{},{},{},{},{}\n",
                        b.t_start_s, b.t_end_s, b.min_pa, b.max_pa, b.samples
                    ));
                }
            }
            None => {
                out.push_str("time_s,stress_pa\n");
                for (t, s) in time.iter().zip(stress) {
                    out.push_str(&format!("{t},{s}\n"));
                }
            }
        }
        return Ok(([(CONTENT_TYPE, "text/csv")], out).into_response());
    }
    let raw = buckets.is_none();
    let view = SeriesView {
        run_id: id,
        hot_spot,
        unit: "Pa".into(),
        time_s: raw.then(|| time.to_vec()),
        stress_pa: raw.then(|| stress.to_vec()),
        buckets,
    };
    let body = serde_json::to_vec(&view).map_err(ApiError::internal)?;
    Ok(([(CONTENT_TYPE, "application/json")], body).into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single spike inside a bucket survives decimation as that bucket's max.
    #[test]
    fn decimation_keeps_peaks() {
        let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let mut v = vec![0.0; 1000];
        v[517] = 9.0;
        v[3] = -4.0;
        let b = decimate(&t, &v, 10);
        assert_eq!(b.len(), 10);
        assert_eq!(b[5].max_pa, 9.0);
        assert_eq!(b[0].min_pa, -4.0);
        assert_eq!(b.iter().map(|b| b.samples).sum::<usize>(), 1000);
        assert_eq!(b[9].t_end_s, t[999]);
    }
}
