//! The JSON API under /api/v1 (one file per resource); OpenAPI document at
//! /api/v1/openapi.json.

mod alerts;
mod assets;
mod calibration_uncertainty;
mod calibrations;
mod duty_cycles;
mod hour_meter;
mod json_object;
mod life;
mod machine_versions;
mod machines;
mod openapi;
mod rainflow;
mod recalibration;
mod recording;
mod runs;
mod sensors;
mod series;
mod tenant_keys;
#[cfg(test)]
mod tests_alerts;
#[cfg(test)]
mod tests_gaps;
#[cfg(test)]
mod tests_hour_meter;
#[cfg(test)]
mod tests_inputs;
#[cfg(test)]
mod tests_overlap;

use axum::Router;
use axum::routing::{get, post, put};

use crate::http::AppState;

pub use openapi::ApiDoc;
pub use series::decimate;

/// The /api/v1 routes.
pub fn routes() -> Router<AppState> {
    Router::new()
        .route("/openapi.json", get(openapi::openapi_json))
        .route("/machines", get(machines::list).post(machines::upload))
        .route("/machines/{name}", get(machines::get_one))
        .route("/assets", get(assets::list).post(assets::create))
        .route(
            "/assets/{id}",
            get(assets::get_one).put(assets::update).delete(assets::delete),
        )
        .route("/assets/{id}/duty-cycles", post(duty_cycles::upload))
        .route("/assets/{id}/runs", get(runs::list_of_asset))
        .route("/assets/{id}/life", get(life::life))
        .route("/assets/{id}/hour-meter", get(hour_meter::list).post(hour_meter::add))
        .route(
            "/assets/{id}/alert-thresholds",
            get(alerts::get_thresholds).put(alerts::put_thresholds),
        )
        .route(
            "/assets/{id}/calibration-uncertainty",
            put(calibration_uncertainty::put),
        )
        .route(
            "/assets/{id}/calibrations",
            get(calibrations::list).post(calibrations::create),
        )
        .route("/calibrations/{id}", get(calibrations::get_one))
        .route("/assets/{id}/machine-versions", get(machine_versions::list))
        .route(
            "/assets/{id}/machine-versions/{version}",
            get(machine_versions::get_one),
        )
        .route(
            "/assets/{id}/recalibration",
            get(recalibration::get_policy)
                .put(recalibration::put_policy)
                .delete(recalibration::delete_policy),
        )
        .route("/keys", get(tenant_keys::list).post(tenant_keys::create))
        .route("/keys/{id}", axum::routing::delete(tenant_keys::revoke))
        .route("/alerts", get(alerts::list))
        .route("/webhook", put(alerts::put_webhook))
        .route("/runs/{id}", get(runs::get_one))
        .route("/runs/{id}/series", get(series::names))
        .route("/runs/{id}/series/{hot_spot}", get(series::series))
        .route("/runs/{id}/rainflow/{hot_spot}", get(rainflow::rainflow))
        .route("/runs/{id}/sensors", get(sensors::names))
        .route("/runs/{id}/sensors/{sensor}/series", get(sensors::series))
        .route("/runs/{id}/recording.rrd", get(recording::recording))
}
