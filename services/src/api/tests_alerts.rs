//! Alert thresholds, webhook and alerts through the router; the remaining
//! life gauge on /metrics for a counted asset.

use axum::http::StatusCode;
use serde_json::{Value, json};

use crate::testing::{call_text as call, router_on};

use crate::jobs::tests_life::{THREE_CYCLES_MPA, count_synthetic_run, store};
use crate::store::NewAsset;

/// Bad thresholds and webhooks are 422s naming the field; thresholds
/// crossed at once raise an alert that `GET /api/v1/alerts` lists;
/// /metrics carries the hot spot's remaining hours as the life report gives them.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn thresholds_alerts_webhook_and_metrics() {
    let (store, _dir) = store().await;
    let (tenant, key) = store.create_key("acme").await.unwrap();
    let asset = store
        .create_asset(
            &tenant.id,
            &NewAsset {
                allowed_damage: 1e-5,
                ..NewAsset::new("cmm-lift", "SN-3", "2025-01-15")
            },
        )
        .await
        .unwrap();
    count_synthetic_run(
        &store,
        &tenant.id,
        &asset,
        &THREE_CYCLES_MPA,
        1_767_592_800.0,
        "load_cell",
    )
    .await;
    let app = router_on(&store);
    let path = format!("/api/v1/assets/{}/alert-thresholds", asset.id);
    for (bad, field) in [
        (json!({"damage_share": -0.5}), "damage_share:"),
        (json!({"remaining_hours": -1.0}), "remaining_hours:"),
        (json!({"special_assessment_years": 0}), "special_assessment_years:"),
    ] {
        let (status, body) = call(&app, "PUT", &path, &key, Some(bad)).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
        assert!(body.contains(field), "{body}");
    }
    let (status, _) = call(&app, "GET", &path, &key, None).await;
    assert_eq!(status, StatusCode::NOT_FOUND, "nothing stored");
    for (bad, field) in [
        (
            json!({"url": "https://example.org/h", "secret": "0123456789abcdef"}),
            "url: must start with http://",
        ),
        (
            json!({"url": "http://127.0.0.1:9/h", "secret": "short"}),
            "secret: must have at least 16",
        ),
    ] {
        let (status, body) = call(&app, "PUT", "/api/v1/webhook", &key, Some(bad)).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
        assert!(body.contains(field), "{body}");
    }
    let (status, body) = call(&app, "PUT", &path, &key, Some(json!({"damage_share": 0.1}))).await;
    assert_eq!(status, StatusCode::OK, "{body}");
    let (_, alerts) = call(&app, "GET", "/api/v1/alerts", &key, None).await;
    let alerts: Value = serde_json::from_str(&alerts).unwrap();
    assert_eq!(alerts.as_array().unwrap().len(), 1);
    assert_eq!(alerts[0]["kind"], "damage_share");
    assert_eq!(alerts[0]["delivery"], "none");

    let (status, text) = call(&app, "GET", "/metrics", &key, None).await;
    assert_eq!(status, StatusCode::OK);
    let life = crate::domain::asset_life(&store, &asset, crate::domain::today())
        .await
        .unwrap();
    let line = format!(
        "hydrotwin_remaining_life_hours{{asset=\"{}\",hot_spot=\"lug\"}} {}",
        asset.id,
        life[0].remaining_hours.unwrap()
    );
    assert!(text.contains(&line), "{text}");
}
