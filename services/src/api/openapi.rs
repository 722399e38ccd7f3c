//! The OpenAPI document of /api/v1 (utoipa), served at /api/v1/openapi.json.

use axum::Json;
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "Hydrotwin service",
        description = "Telemetry in; stress series, rainflow counts and remaining life out. \
        Every call needs `Authorization: Bearer KEY`; errors are `{\"error\": CODE, \"message\": TEXT}`."
    ),
    paths(
        super::machines::list,
        super::machines::upload,
        super::machines::get_one,
        super::assets::list,
        super::assets::create,
        super::assets::get_one,
        super::assets::update,
        super::assets::delete,
        super::duty_cycles::upload,
        super::runs::get_one,
        super::runs::list_of_asset,
        super::series::names,
        super::series::series,
        super::rainflow::rainflow,
        super::sensors::names,
        super::sensors::series,
        super::recording::recording,
        super::life::life,
        super::hour_meter::add,
        super::hour_meter::list,
        super::alerts::list,
        super::alerts::put_thresholds,
        super::alerts::get_thresholds,
        super::alerts::put_webhook,
        super::calibration_uncertainty::put,
        super::calibrations::create,
        super::calibrations::list,
        super::calibrations::get_one,
        super::machine_versions::list,
        super::machine_versions::get_one,
        super::recalibration::get_policy,
        super::recalibration::put_policy,
        super::recalibration::delete_policy,
    ),
    components(schemas(crate::server::ErrorBody))
)]
pub struct ApiDoc;

pub async fn openapi_json() -> Json<utoipa::openapi::OpenApi> {
    Json(ApiDoc::openapi())
}
