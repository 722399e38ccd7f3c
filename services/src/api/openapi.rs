//! The OpenAPI document of /api/v1 (utoipa), served at /api/v1/openapi.json.
//!
//! utoipa writes the paths and schemas from the handlers' annotations;
//! [`document`] then adds what holds for every operation alike, so that no
//! annotation can forget it:
//! - the `bearer` security scheme (`Authorization: Bearer KEY`) required by
//!   every operation;
//! - the error answers every operation can give, each with the JSON error
//!   body: 400 and 401 everywhere, 404 where the path names a resource,
//!   413, 415 and 422 where there is a request body, 422 where there are
//!   query parameters (see [`ERRORS`]);
//! - a description on every answer (OpenAPI requires one) and a unique
//!   `operationId` (`assets_create`, `duty_cycles_upload`, ...) per operation,
//!   tagged by resource;
//! - links (OpenAPI 3.1, section 4.8.20) that chain asset -> duty-cycle upload
//!   -> run -> series, rainflow and sensors, so generated clients and
//!   stateful fuzzers can follow one resource to the next (see [`LINKS`]).

use std::sync::LazyLock;

use axum::http::header::CONTENT_TYPE;
use axum::response::{IntoResponse, Response};
use serde_json::{Map, Value, json};
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "Hydrotwin service",
        description = "Telemetry in; stress series, rainflow counts and remaining life out. \
        Every call needs `Authorization: Bearer KEY` (the scheme name in any letter case); \
        errors are `{\"error\": CODE, \"message\": TEXT}`."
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
        super::tenant_keys::list,
        super::tenant_keys::create,
        super::tenant_keys::revoke,
    ),
    components(schemas(crate::http::ErrorBody))
)]
pub struct ApiDoc;

/// Name of the security scheme in `components.securitySchemes`.
pub const SECURITY_SCHEME: &str = "bearer";

/// An error answer that operations give, and which ones give it.
pub struct ErrorAnswer {
    pub status: u16,
    pub description: &'static str,
    pub applies: fn(&Value, &str) -> bool,
}

/// Whether the operation has a request body.
fn has_body(operation: &Value, _path: &str) -> bool {
    operation.get("requestBody").is_some()
}

/// Whether the operation has a body or query parameters (both can be
/// syntactically fine and still out of range).
fn has_input(operation: &Value, path: &str) -> bool {
    has_body(operation, path) || parameters_in(operation, "query")
}

fn parameters_in(operation: &Value, place: &str) -> bool {
    operation["parameters"]
        .as_array()
        .is_some_and(|ps| ps.iter().any(|p| p["in"] == place))
}

/// The error answers documented on every operation they apply to.
pub const ERRORS: &[ErrorAnswer] = &[
    ErrorAnswer {
        status: 400,
        description: "Malformed request: a query string, path or header that does not parse, or a body that is not \
                      the JSON or text it must be",
        applies: |_, _| true,
    },
    ErrorAnswer {
        status: 401,
        description: "Missing, malformed or unknown API key (`Authorization: Bearer KEY`)",
        applies: |_, _| true,
    },
    ErrorAnswer {
        status: 429,
        description: "Too many failed authentications from this address (when the service limits them); \
                      `Retry-After` says when to try again",
        applies: |_, _| true,
    },
    ErrorAnswer {
        status: 404,
        description: "No such resource for this tenant",
        applies: |_, path| path.contains('{'),
    },
    ErrorAnswer {
        status: 413,
        description: "Request body larger than the service's limit",
        applies: has_body,
    },
    ErrorAnswer {
        status: 415,
        description: "Unsupported Content-Type for the request body",
        applies: has_body,
    },
    ErrorAnswer {
        status: 422,
        description: "Well-formed but invalid input; the message names the field, line or column",
        applies: has_input,
    },
];

/// A link from the answer of one operation to another.
pub struct LinkSpec {
    /// `operationId` of the operation whose answer holds the link.
    pub from: &'static str,
    /// Status of that answer.
    pub status: &'static str,
    pub name: &'static str,
    /// `operationId` of the operation it leads to.
    pub to: &'static str,
    /// The target's parameters: name and runtime expression.
    pub parameters: &'static [(&'static str, &'static str)],
    pub description: &'static str,
}

/// Asset -> duty-cycle upload -> run -> series (and its other results).
pub const LINKS: &[LinkSpec] = &[
    LinkSpec {
        from: "assets_create",
        status: "201",
        name: "upload_duty_cycle",
        to: "duty_cycles_upload",
        parameters: &[("id", "$response.body#/id")],
        description: "Upload telemetry of the new asset",
    },
    LinkSpec {
        from: "assets_create",
        status: "201",
        name: "get_asset",
        to: "assets_get_one",
        parameters: &[("id", "$response.body#/id")],
        description: "The new asset",
    },
    LinkSpec {
        from: "assets_create",
        status: "201",
        name: "asset_life",
        to: "life_life",
        parameters: &[("id", "$response.body#/id")],
        description: "The remaining life of the new asset",
    },
    LinkSpec {
        from: "assets_create",
        status: "201",
        name: "asset_runs",
        to: "runs_list_of_asset",
        parameters: &[("id", "$response.body#/id")],
        description: "The runs of the new asset",
    },
    LinkSpec {
        from: "duty_cycles_upload",
        status: "202",
        name: "get_run",
        to: "runs_get_one",
        parameters: &[("id", "$response.body#/run_id")],
        description: "The run simulating the first duty cycle of the upload",
    },
    LinkSpec {
        from: "runs_get_one",
        status: "200",
        name: "series_names",
        to: "series_names",
        parameters: &[("id", "$response.body#/id")],
        description: "The hot spots with a stress series in this run",
    },
    LinkSpec {
        from: "runs_get_one",
        status: "200",
        name: "sensor_names",
        to: "sensors_names",
        parameters: &[("id", "$response.body#/id")],
        description: "The sensors with a series in this run",
    },
    LinkSpec {
        from: "runs_get_one",
        status: "200",
        name: "recording",
        to: "recording_recording",
        parameters: &[("id", "$response.body#/id")],
        description: "The run's Rerun recording",
    },
    LinkSpec {
        from: "series_names",
        status: "200",
        name: "first_series",
        to: "series_series",
        parameters: &[("id", "$request.path.id"), ("hot_spot", "$response.body#/0")],
        description: "The stress series of the first hot spot",
    },
    LinkSpec {
        from: "series_names",
        status: "200",
        name: "first_rainflow",
        to: "rainflow_rainflow",
        parameters: &[("id", "$request.path.id"), ("hot_spot", "$response.body#/0")],
        description: "The rainflow count of the first hot spot",
    },
    LinkSpec {
        from: "sensors_names",
        status: "200",
        name: "first_sensor_series",
        to: "sensors_series",
        parameters: &[("id", "$request.path.id"), ("sensor", "$response.body#/0")],
        description: "The measured and modelled series of the first sensor",
    },
];

const METHODS: [&str; 8] = ["get", "put", "post", "delete", "options", "head", "patch", "trace"];

/// The whole document: utoipa's, hardened as the module says.
pub fn document() -> Value {
    let mut doc = serde_json::to_value(ApiDoc::openapi()).expect("the OpenAPI document serializes");
    harden(&mut doc);
    doc
}

/// Every operation of `doc`, with its path.
fn operations_mut(doc: &mut Value) -> impl Iterator<Item = (String, &mut Map<String, Value>)> {
    doc["paths"]
        .as_object_mut()
        .into_iter()
        .flat_map(|paths| paths.iter_mut())
        .flat_map(|(path, item)| {
            let path = path.clone();
            item.as_object_mut()
                .into_iter()
                .flat_map(|methods| methods.iter_mut())
                .filter(|(method, _)| METHODS.contains(&method.as_str()))
                .filter_map(move |(_, op)| op.as_object_mut().map(|op| (path.clone(), op)))
        })
}

fn harden(doc: &mut Value) {
    doc["components"]["securitySchemes"][SECURITY_SCHEME] = json!({
        "type": "http",
        "scheme": "bearer",
        "bearerFormat": "ht_...",
        "description": "An API key made by `hydrotwin keys create --tenant NAME`; it names the tenant.",
    });
    doc["security"] = json!([{ SECURITY_SCHEME: [] }]);
    let error_body = json!({"application/json": {"schema": {"$ref": "#/components/schemas/ErrorBody"}}});
    for (path, op) in operations_mut(doc) {
        // the handler's module is its resource: `super::duty_cycles` -> `duty_cycles`
        let tag = op["tags"][0]
            .as_str()
            .map(|t| t.rsplit("::").next().unwrap_or(t).to_string())
            .unwrap_or_else(|| "api".to_string());
        let id = op["operationId"].as_str().unwrap_or("call").to_string();
        op.insert("tags".into(), json!([tag]));
        op.insert("operationId".into(), json!(format!("{tag}_{id}")));
        let snapshot = Value::Object(op.clone());
        let responses = op
            .entry("responses")
            .or_insert_with(|| json!({}))
            .as_object_mut()
            .expect("responses is an object");
        for error in ERRORS.iter().filter(|e| (e.applies)(&snapshot, &path)) {
            let entry = responses.entry(error.status.to_string()).or_insert_with(|| json!({}));
            if entry.get("content").is_none() {
                entry["content"] = error_body.clone();
            }
            if entry
                .get("description")
                .is_none_or(|d| d.as_str().is_some_and(str::is_empty))
            {
                entry["description"] = json!(error.description);
            }
        }
        for (status, response) in responses.iter_mut() {
            if response
                .get("description")
                .is_none_or(|d| d.as_str().is_some_and(str::is_empty))
            {
                response["description"] = json!(reason(status));
            }
        }
    }
    add_links(doc);
}

fn reason(status: &str) -> &'static str {
    status
        .parse::<u16>()
        .ok()
        .and_then(|s| axum::http::StatusCode::from_u16(s).ok())
        .and_then(|s| s.canonical_reason())
        .unwrap_or("Answer")
}

fn add_links(doc: &mut Value) {
    for link in LINKS {
        let Some((_, op)) = operations_mut(doc).find(|(_, op)| op["operationId"] == link.from) else {
            panic!("link {} starts at unknown operation {}", link.name, link.from);
        };
        let parameters: Map<String, Value> = link
            .parameters
            .iter()
            .map(|(name, expression)| (name.to_string(), json!(expression)))
            .collect();
        op["responses"][link.status]["links"][link.name] = json!({
            "operationId": link.to,
            "parameters": parameters,
            "description": link.description,
        });
    }
}

/// The document, made once.
static DOCUMENT: LazyLock<Vec<u8>> =
    LazyLock::new(|| serde_json::to_vec(&document()).expect("the OpenAPI document serializes"));

pub async fn openapi_json() -> Response {
    ([(CONTENT_TYPE, "application/json")], DOCUMENT.as_slice()).into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn operations(doc: &Value) -> Vec<(String, String, Value)> {
        let mut out = Vec::new();
        for (path, item) in doc["paths"].as_object().unwrap() {
            for (method, op) in item.as_object().unwrap() {
                if METHODS.contains(&method.as_str()) {
                    out.push((path.clone(), method.clone(), op.clone()));
                }
            }
        }
        out
    }

    #[test]
    fn every_operation_needs_the_bearer_key_and_documents_its_errors() {
        let doc = document();
        assert_eq!(doc["components"]["securitySchemes"]["bearer"]["scheme"], "bearer");
        assert_eq!(doc["security"], json!([{"bearer": []}]));
        for (path, method, op) in operations(&doc) {
            for status in ["400", "401"] {
                assert_eq!(
                    op["responses"][status]["content"]["application/json"]["schema"]["$ref"],
                    "#/components/schemas/ErrorBody",
                    "{method} {path} {status}"
                );
            }
            if path.contains('{') {
                assert!(op["responses"]["404"].is_object(), "{method} {path}");
            }
            if op.get("requestBody").is_some() {
                for status in ["413", "415", "422"] {
                    assert!(op["responses"][status].is_object(), "{method} {path} {status}");
                }
            }
            for (status, response) in op["responses"].as_object().unwrap() {
                assert!(
                    response["description"].as_str().is_some_and(|d| !d.is_empty()),
                    "{method} {path} {status}"
                );
            }
        }
        let conflict = &doc["paths"]["/api/v1/assets/{id}/duty-cycles"]["post"]["responses"]["409"];
        assert!(conflict.is_object(), "the overlap answer");
    }

    #[test]
    fn operation_ids_are_unique_and_links_lead_to_existing_operations() {
        let doc = document();
        let mut ids: Vec<String> = operations(&doc)
            .iter()
            .map(|(_, _, op)| op["operationId"].as_str().unwrap().to_string())
            .collect();
        let count = ids.len();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), count, "duplicate operationIds in {ids:?}");
        for link in LINKS {
            assert!(ids.iter().any(|id| id == link.to), "link {} to {}", link.name, link.to);
            let (path, _, target) = operations(&doc)
                .into_iter()
                .find(|(_, _, op)| op["operationId"] == link.to)
                .unwrap();
            for (name, _) in link.parameters {
                assert!(
                    target["parameters"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .any(|p| p["name"] == *name),
                    "link {} sets {name}, which {path} does not have",
                    link.name
                );
            }
        }
        let upload = &doc["paths"]["/api/v1/assets"]["post"]["responses"]["201"]["links"]["upload_duty_cycle"];
        assert_eq!(upload["operationId"], "duty_cycles_upload");
        assert_eq!(upload["parameters"]["id"], "$response.body#/id");
    }

    /// Query parameters are in the query: a generated client that put them in
    /// the path would never reach the handler.
    #[test]
    fn query_parameters_are_in_the_query_and_optional() {
        let doc = document();
        let params = doc["paths"]["/api/v1/assets/{id}/duty-cycles"]["post"]["parameters"]
            .as_array()
            .unwrap()
            .clone();
        for name in ["start_s", "replace", "scenario"] {
            let p = params.iter().find(|p| p["name"] == name).unwrap();
            assert_eq!(
                (p["in"].as_str(), p["required"].as_bool()),
                (Some("query"), Some(false)),
                "{p}"
            );
        }
        for (path, method, op) in operations(&doc) {
            for p in op["parameters"].as_array().into_iter().flatten() {
                let name = p["name"].as_str().unwrap();
                assert_eq!(
                    p["in"] == "path",
                    path.contains(&format!("{{{name}}}")),
                    "{method} {path}: {p}"
                );
            }
        }
    }

    /// No tuple schemas (`prefixItems`): validators and generated clients
    /// handle named objects only.
    #[test]
    fn no_tuple_schemas() {
        let text = serde_json::to_string(&document()).unwrap();
        assert!(!text.contains("prefixItems"), "a tuple schema is left");
        let hot_spot = &document()["components"]["schemas"]["MachineDetail"]["properties"]["hot_spots"]["items"];
        assert_eq!(hot_spot["$ref"], "#/components/schemas/MachineHotSpot", "{hot_spot}");
    }
}
