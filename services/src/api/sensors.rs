//! GET /api/v1/runs/{id}/sensors and /api/v1/runs/{id}/sensors/{sensor}/series:
//! a sensor's measured samples beside the model's value at the same times
//! (the samples its fit compares), in a time window, raw or decimated to
//! min/max per bucket like the stress series; JSON or CSV.

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::http::header::CONTENT_TYPE;
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::runs::tenant_run;
use super::series::{SeriesQuery, decimate, window};
use crate::domain::{RunSummary, SensorSummary};
use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::store::{RunStatus, SensorSeries};

/// Measured and model extremes of one bucket of samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct SensorBucket {
    pub t_start_s: f64,
    pub t_end_s: f64,
    pub measured_min: f64,
    pub measured_max: f64,
    pub model_min: f64,
    pub model_max: f64,
    pub samples: usize,
}

/// A sensor series answer; values in the channel's unit.
#[derive(Clone, Debug, Serialize, Deserialize, utoipa::ToSchema)]
pub struct SensorSeriesView {
    pub run_id: String,
    pub sensor: String,
    /// The duty-cycle channel measured.
    pub channel: String,
    /// The model quantity compared.
    pub quantity: String,
    pub unit: String,
    /// Raw samples (without `buckets`).
    pub time_s: Option<Vec<f64>>,
    pub measured: Option<Vec<f64>>,
    pub model: Option<Vec<f64>>,
    /// Decimated (with `buckets`).
    pub buckets: Option<Vec<SensorBucket>>,
}

/// At most `n` buckets of consecutive samples with the extremes of both columns.
pub fn decimate_sensor(time_s: &[f64], measured: &[f64], model: &[f64], n: usize) -> Vec<SensorBucket> {
    decimate(time_s, measured, n)
        .into_iter()
        .zip(decimate(time_s, model, n))
        .map(|(a, b)| SensorBucket {
            t_start_s: a.t_start_s,
            t_end_s: a.t_end_s,
            measured_min: a.min_pa,
            measured_max: a.max_pa,
            model_min: b.min_pa,
            model_max: b.max_pa,
            samples: a.samples,
        })
        .collect()
}

#[utoipa::path(get, path = "/api/v1/runs/{id}/sensors", params(("id" = String, Path)),
    responses((status = 200, description = "Ids of the sensors with stored series", body = Vec<String>),
        (status = 404, body = crate::http::ErrorBody)))]
pub async fn names(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(id): Path<String>,
) -> Result<Json<Vec<String>>, ApiError> {
    tenant_run(&state, &tenant.id, &id).await?;
    Ok(Json(state.store.sensor_series_names(&id).await?))
}

#[utoipa::path(get, path = "/api/v1/runs/{id}/sensors/{sensor}/series",
    params(("id" = String, Path), ("sensor" = String, Path), SeriesQuery),
    responses((status = 200, content((SensorSeriesView = "application/json"), (String = "text/csv")),
            description = "Measured and modelled series (`format=csv`: as CSV)"),
        (status = 404, body = crate::http::ErrorBody),
        (status = 409, description = "The run is not done yet", body = crate::http::ErrorBody)))]
pub async fn series(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path((id, sensor)): Path<(String, String)>,
    Query(query): Query<SeriesQuery>,
) -> Result<Response, ApiError> {
    let run = tenant_run(&state, &tenant.id, &id).await?;
    if run.status != RunStatus::Done {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            "not_ready",
            format!("run {id} is {:?}, its series exist when it is done", run.status),
        ));
    }
    let csv = match query.format.as_deref() {
        None | Some("json") => false,
        Some("csv") => true,
        Some(other) => return Err(ApiError::bad_request(format!("format: `{other}`, use json or csv"))),
    };
    let stored = state
        .store
        .sensor_series(&id, &sensor)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("sensor {sensor} in run {id}")))?;
    let fit = run
        .summary
        .as_deref()
        .and_then(|s| serde_json::from_str::<RunSummary>(s).ok())
        .and_then(|s| s.sensors.into_iter().find(|f| f.sensor == sensor));
    // cutting, decimating and writing a long series takes a while: off the runtime
    state
        .cpu
        .run(move || answer(id, sensor, &stored, fit, &query, csv))
        .await?
}

/// The answer over the window of `query`: raw or decimated, JSON or CSV.
fn answer(
    id: String,
    sensor: String,
    stored: &SensorSeries,
    fit: Option<SensorSummary>,
    query: &SeriesQuery,
    csv: bool,
) -> Result<Response, ApiError> {
    let range = window(&stored.time_s, query.from_s, query.to_s);
    let (time, measured, model) = (
        &stored.time_s[range.clone()],
        &stored.measured[range.clone()],
        &stored.model[range],
    );
    let buckets = query.buckets.map(|n| decimate_sensor(time, measured, model, n));
    if csv {
        let mut out = String::new();
        match &buckets {
            Some(b) => {
                out.push_str("t_start_s,t_end_s,measured_min,measured_max,model_min,model_max,samples\n");
                for b in b {
                    out.push_str(&format!(
                        "{},{},{},{},{},{},{}\n",
                        b.t_start_s, b.t_end_s, b.measured_min, b.measured_max, b.model_min, b.model_max, b.samples
                    ));
                }
            }
            None => {
                out.push_str("time_s,measured,model\n");
                for ((t, a), b) in time.iter().zip(measured).zip(model) {
                    out.push_str(&format!("{t},{a},{b}\n"));
                }
            }
        }
        return Ok(([(CONTENT_TYPE, "text/csv")], out).into_response());
    }
    let raw = buckets.is_none();
    let (channel, quantity, unit) = fit.map_or_else(Default::default, |f| (f.channel, f.quantity, f.unit));
    let view = SensorSeriesView {
        run_id: id,
        sensor,
        channel,
        quantity,
        unit,
        time_s: raw.then(|| time.to_vec()),
        measured: raw.then(|| measured.to_vec()),
        model: raw.then(|| model.to_vec()),
        buckets,
    };
    let body = serde_json::to_vec(&view).map_err(ApiError::internal)?;
    Ok(([(CONTENT_TYPE, "application/json")], body).into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each bucket carries the extremes of both columns over the same samples.
    #[test]
    fn sensor_decimation_keeps_both_columns_extremes() {
        let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
        let mut measured = vec![1.0; 100];
        let mut model = vec![2.0; 100];
        measured[42] = 7.0;
        model[43] = -3.0;
        let b = decimate_sensor(&t, &measured, &model, 4);
        assert_eq!(b.len(), 4);
        assert_eq!((b[1].measured_max, b[1].model_min), (7.0, -3.0));
        assert_eq!((b[0].measured_max, b[0].model_min), (1.0, 2.0));
        assert_eq!(b.iter().map(|b| b.samples).sum::<usize>(), 100);
    }
}
