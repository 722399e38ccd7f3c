//! /api/v1/machines: the built-ins plus the tenant's uploaded machine files.

use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode};
use hydrotwin_core::machine::{Format, Machine, builtin};
use serde::Serialize;

use crate::http::auth::Authed;
use crate::http::{ApiError, AppState};
use crate::machine_source::{format_name, resolve_machine};

/// A machine in the list.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct MachineEntry {
    pub name: String,
    pub builtin: bool,
    pub summary: String,
}

/// A hot spot of a machine and the S-N curve it is counted on.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct MachineHotSpot {
    /// Hot-spot id (the `{hot_spot}` of the series and rainflow calls).
    pub hot_spot: String,
    /// S-N curve spec (`en1993:71`, `iiw:FAT90`, ...).
    pub curve: String,
}

/// One machine: its description and what telemetry and fatigue see of it.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct MachineDetail {
    pub name: String,
    pub builtin: bool,
    pub format: String,
    /// Channels that drive inputs.
    pub input_channels: Vec<String>,
    /// Channels compared with model quantities.
    pub sensor_channels: Vec<String>,
    /// Hot spots with their S-N curves.
    pub hot_spots: Vec<MachineHotSpot>,
    pub text: String,
}

fn detail(name: &str, builtin: bool, format: Format, text: &str, machine: &Machine) -> MachineDetail {
    MachineDetail {
        name: name.to_string(),
        builtin,
        format: format_name(format).to_string(),
        input_channels: machine.inputs.iter().filter_map(|i| i.channel.clone()).collect(),
        sensor_channels: machine.sensors.iter().map(|s| s.channel.clone()).collect(),
        hot_spots: machine
            .hot_spots
            .iter()
            .map(|h| MachineHotSpot {
                hot_spot: h.id.clone(),
                curve: h.curve.clone(),
            })
            .collect(),
        text: text.to_string(),
    }
}

#[utoipa::path(get, path = "/api/v1/machines", responses((status = 200, body = Vec<MachineEntry>)))]
pub async fn list(State(state): State<AppState>, Authed(tenant): Authed) -> Result<Json<Vec<MachineEntry>>, ApiError> {
    let mut out: Vec<MachineEntry> = builtin::BUILTINS
        .iter()
        .map(|b| MachineEntry {
            name: b.name.to_string(),
            builtin: true,
            summary: b.summary.to_string(),
        })
        .collect();
    for m in state.store.machines(&tenant.id).await? {
        out.push(MachineEntry {
            name: m.name,
            builtin: false,
            summary: format!("uploaded {} file", m.format),
        });
    }
    Ok(Json(out))
}

/// POST /api/v1/machines: a machine file (JSON or TOML; Content-Type
/// `application/json` or `application/toml`, else sniffed), validated; the
/// machine's `name` is its key.
#[utoipa::path(post, path = "/api/v1/machines", request_body(content((Object = "application/json"), (String = "application/toml"), (String = "text/plain")),
        description = "machine file (docs/machine-format.md); text/plain is sniffed"),
    responses((status = 201, body = MachineDetail), (status = 422, body = crate::http::ErrorBody)))]
pub async fn upload(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    headers: HeaderMap,
    body: Bytes,
) -> Result<(StatusCode, Json<MachineDetail>), ApiError> {
    let text = std::str::from_utf8(&body).map_err(|_| ApiError::bad_request("the machine file is not UTF-8"))?;
    let content_type = headers
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    let format = if content_type.contains("json") {
        Format::Json
    } else if content_type.contains("toml") {
        Format::Toml
    } else {
        Format::sniff(text)
    };
    // building a large machine takes seconds: off the runtime
    let machine = {
        let text = text.to_string();
        state
            .cpu
            .run(move || Machine::from_text(&text, format))
            .await?
            .map_err(|e| ApiError::invalid(format!("machine file: {e}")))?
    };
    let name = machine.description.name.clone();
    if builtin::find(&name).is_some() {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            "conflict",
            format!("{name} is a built-in machine; give the upload another name"),
        ));
    }
    state
        .store
        .put_machine(&tenant.id, &name, format_name(format), text)
        .await?;
    // the assets naming it keep the version they run until each is moved
    // explicitly (PUT /api/v1/assets/{id} makes the file as it is now a new version)
    Ok((StatusCode::CREATED, Json(detail(&name, false, format, text, &machine))))
}

#[utoipa::path(get, path = "/api/v1/machines/{name}", params(("name" = String, Path)),
    responses((status = 200, body = MachineDetail), (status = 404, body = crate::http::ErrorBody)))]
pub async fn get_one(
    State(state): State<AppState>,
    Authed(tenant): Authed,
    Path(name): Path<String>,
) -> Result<Json<MachineDetail>, ApiError> {
    let m = resolve_machine(&state.store, &tenant.id, &name)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("machine {name}")))?;
    let built = m.clone();
    let machine = state
        .cpu
        .run(move || built.build())
        .await?
        .map_err(ApiError::internal)?;
    Ok(Json(detail(&m.name, m.builtin, m.format, &m.text, &machine)))
}
