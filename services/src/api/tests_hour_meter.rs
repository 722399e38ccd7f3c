//! Hour-meter readings and the asset's recording method through the router:
//! bad input is a 422 naming the field and stores nothing; the life report
//! declares the hours between the first and the latest reading.

use axum::http::StatusCode;
use serde_json::{Value, json};

use crate::testing::{call, router_on};

use crate::store::{Store, new_id};

struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

async fn app() -> (axum::Router, String, TempDir) {
    let dir = TempDir(std::env::temp_dir().join(format!("hydrotwin-hour-meter-{}", new_id())));
    std::fs::create_dir_all(&dir.0).unwrap();
    let store = Store::open(&format!("sqlite://{}", dir.0.join("t.db").display()))
        .await
        .unwrap();
    let (_, key) = store.create_key("acme").await.unwrap();
    (router_on(&store), key, dir)
}

fn asset(method: Option<&str>) -> Value {
    let mut a = json!({"machine": "cmm-lift", "serial": "SN-1", "commissioned": "2025-03-01"});
    if let Some(m) = method {
        a["recording_method"] = json!(m);
    }
    a
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn recording_method_is_checked_and_stored() {
    let (app, key, _dir) = app().await;
    let (status, body) = call(&app, "POST", "/api/v1/assets", &key, Some(asset(Some("logger")))).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    let message = body["message"].as_str().unwrap();
    assert!(
        message.starts_with("recording_method: `logger` is not one of automatic, counters"),
        "{message}"
    );
    let (_, assets) = call(&app, "GET", "/api/v1/assets", &key, None).await;
    assert_eq!(assets.as_array().unwrap().len(), 0, "nothing stored");
    let (status, created) = call(
        &app,
        "POST",
        "/api/v1/assets",
        &key,
        Some(asset(Some("site_production"))),
    )
    .await;
    assert_eq!(status, StatusCode::CREATED);
    assert_eq!(created["recording_method"], "site_production");
}

/// Readings 2026-01-01 100 h and 2026-02-01 150 h declare 50 h; a reading
/// below an earlier one, a bad date or negative hours are refused and leave
/// the readings as they were.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn hour_meter_readings_count_up_and_declare_hours() {
    let (app, key, _dir) = app().await;
    let (_, created) = call(&app, "POST", "/api/v1/assets", &key, Some(asset(Some("counters")))).await;
    let path = format!("/api/v1/assets/{}/hour-meter", created["id"].as_str().unwrap());
    let (status, readings) = call(
        &app,
        "POST",
        &path,
        &key,
        Some(json!({"read_on": "2026-01-01", "hours": 100.0})),
    )
    .await;
    assert_eq!(status, StatusCode::CREATED);
    assert_eq!(readings, json!([{"read_on": "2026-01-01", "hours": 100.0}]));
    for (bad, field) in [
        (
            json!({"read_on": "2026-02-01", "hours": 90.0}),
            "hours: 90 h on 2026-02-01 is below",
        ),
        (
            json!({"read_on": "2025-12-01", "hours": 120.0}),
            "hours: 120 h on 2025-12-01 is above",
        ),
        (
            json!({"read_on": "2026-13-01", "hours": 120.0}),
            "read_on: `2026-13-01` is not a date",
        ),
        (
            json!({"read_on": "2026-02-01", "hours": -1.0}),
            "hours: must be finite and >= 0",
        ),
        (
            json!({"read_on": "2999-01-01", "hours": 200.0}),
            "read_on: 2999-01-01 is in the future",
        ),
    ] {
        let (status, body) = call(&app, "POST", &path, &key, Some(bad)).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
        assert!(body["message"].as_str().unwrap().starts_with(field), "{body}");
    }
    let (_, readings) = call(&app, "GET", &path, &key, None).await;
    assert_eq!(readings.as_array().unwrap().len(), 1, "nothing stored");
    let (status, _) = call(
        &app,
        "POST",
        &path,
        &key,
        Some(json!({"read_on": "2026-02-01", "hours": 150.0})),
    )
    .await;
    assert_eq!(status, StatusCode::CREATED);
    let life_path = format!("/api/v1/assets/{}/life", created["id"].as_str().unwrap());
    let (status, life) = call(&app, "GET", &life_path, &key, None).await;
    assert_eq!(status, StatusCode::OK);
    let usage = &life["usage"];
    assert_eq!(usage["declared_hours"], 50.0);
    assert_eq!(usage["unseen_hours"], 50.0);
    assert_eq!(
        (usage["recording_method"].as_str(), usage["f1"].as_f64()),
        (Some("counters"), Some(1.0))
    );
    let (status, _) = call(&app, "GET", "/api/v1/assets/nope/hour-meter", &key, None).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let (_, doc) = call(&app, "GET", "/api/v1/openapi.json", &key, None).await;
    assert!(doc["paths"]["/api/v1/assets/{id}/hour-meter"]["post"].is_object());
}

/// The calibration's stress-scale uncertainty per hot spot: a bad value names
/// its hot spot and stores nothing; a good one reaches the life band's input.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn calibration_uncertainty_is_checked_and_stored() {
    let (app, key, _dir) = app().await;
    let (_, created) = call(&app, "POST", "/api/v1/assets", &key, Some(asset(None))).await;
    let path = format!(
        "/api/v1/assets/{}/calibration-uncertainty",
        created["id"].as_str().unwrap()
    );
    let (status, body) = call(
        &app,
        "PUT",
        &path,
        &key,
        Some(json!({"hot_spots": {"lug": 0.03, "root": 1.5}})),
    )
    .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        body["message"]
            .as_str()
            .unwrap()
            .starts_with("hot_spots.root: must be finite and in [0, 1)")
    );
    let (status, body) = call(&app, "PUT", &path, &key, Some(json!({"hot_spots": {"lug": 0.03}}))).await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(
        body,
        json!({"hot_spots": {"lug": 0.03}}),
        "only the good request stored"
    );
}
