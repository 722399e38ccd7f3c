//! Issue 19.5: inputs that were accepted but wrong are 422 naming the
//! field, line or column, and store nothing: telemetry with no channel that
//! drives an input (unless the caller asks for the machine's scenario),
//! duplicate channel names, absurd start times, unbounded asset fields.

use axum::http::StatusCode;
use serde_json::json;

use crate::testing::{TestApp, message};

const SPOOL: &str = "time_s,spool_lift_pct\n0,0\n0.01,10\n0.02,20\n";

/// Only a sensor channel: no input is driven, so the run would be the
/// machine's built-in scenario. 422 listing the channels that drive inputs,
/// unless `?scenario=true` asks for exactly that.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn telemetry_that_drives_no_input_is_refused_unless_the_scenario_is_asked_for() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let csv = "time_s,p_lift_a_bar\n0,100\n0.01,101\n0.02,102\n";
    let uri = format!("/api/v1/assets/{asset}/duty-cycles?start_s=1767592800");
    let (status, body) = app.post_csv(&uri, csv).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let m = message(&body);
    assert!(m.contains("no channel drives") && m.contains("spool_lift_pct"), "{m}");
    assert!(app.duty_cycles(&asset).await.is_empty());
    let (status, body) = app.post_csv(&format!("{uri}&scenario=true"), csv).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
}

/// Two columns of one name: 422 naming both columns of line 1 (CSV), or the
/// channel (JSON, where the parser would keep the last silently).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn duplicate_channel_names_are_refused() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let uri = format!("/api/v1/assets/{asset}/duty-cycles");
    let csv = "time_s,spool_lift_pct,p_lift_a_bar,spool_lift_pct\n0,0,100,0\n0.01,10,100,90\n";
    let (status, body) = app.post_csv(&uri, csv).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let m = message(&body);
    assert!(
        m.contains("line 1") && m.contains("columns 2 and 4") && m.contains("spool_lift_pct"),
        "{m}"
    );
    let json = r#"{"time_s":[0,0.01],"channels":{"spool_lift_pct":[0,1],"spool_lift_pct":[5,6]}}"#;
    let (status, body) = app
        .call("POST", &uri, "application/json", json.as_bytes().to_vec())
        .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let m = message(&body);
    assert!(m.contains("duplicate channel") && m.contains("spool_lift_pct"), "{m}");
    assert!(app.duty_cycles(&asset).await.is_empty());
}

/// Start times outside 1970..2200 (query, JSON, epoch column) are 422
/// naming where they came from.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn absurd_start_times_are_refused() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let uri = format!("/api/v1/assets/{asset}/duty-cycles");
    for start in ["1e308", "-1", "7258118400"] {
        let (status, body) = app.post_csv(&format!("{uri}?start_s={start}"), SPOOL).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "start_s={start}: {body}");
        let m = message(&body);
        assert!(m.contains("start_s") && m.contains("1970") && m.contains("2200"), "{m}");
    }
    let json = json!({"start_s": 1e300, "time_s": [0, 0.01], "channels": {"spool_lift_pct": [0, 1]}});
    let (status, body) = app
        .call("POST", &uri, "application/json", json.to_string().into_bytes())
        .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    assert!(message(&body).contains("start_s"), "{body}");
    let csv = "t,spool_lift_pct\n-5,0\n-4.99,1\n";
    let (status, body) = app.post_csv(&uri, csv).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    assert!(message(&body).contains("line 2, column \"t\""), "{body}");
    assert!(app.duty_cycles(&asset).await.is_empty());
    let (status, body) = app.post_csv(&format!("{uri}?start_s=1767592800"), SPOOL).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
}

/// Asset fields have limits: a 10 MB serial, year 0000 or 9999, a prior
/// damage of 1e308 are 422 naming the field in a short message; nothing is
/// stored.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn asset_fields_are_bounded() {
    let app = TestApp::new().await;
    let good = json!({"machine": "cmm-lift", "serial": "SN-1", "commissioned": "2025-03-01"});
    let cases = [
        ("serial", json!("S".repeat(10 << 20))),
        ("serial", json!("")),
        ("commissioned", json!("0000-01-01")),
        ("commissioned", json!("9999-12-31")),
        ("prior_damage", json!(1e308)),
        ("allowed_damage", json!(1e308)),
        ("machine", json!("m".repeat(1 << 20))),
    ];
    for (field, value) in cases {
        let mut asset = good.clone();
        asset[field] = value;
        let (status, body) = app.post_json("/api/v1/assets", &asset).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{field}: {}", message(&body));
        let m = message(&body);
        assert!(m.starts_with(&format!("{field}:")) && m.len() < 300, "{field}: {m}");
    }
    let (status, body) = app.call("GET", "/api/v1/assets", "application/json", Vec::new()).await;
    assert_eq!((status, body.as_array().map(Vec::len)), (StatusCode::OK, Some(0)));
    let (status, body) = app.post_json("/api/v1/assets", &good).await;
    assert_eq!(status, StatusCode::CREATED, "{body}");
}
