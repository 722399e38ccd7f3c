//! Issue 19.1: a duty cycle is telemetry, not a command to simulate
//! silence. A small upload with a long gap between two rows is split at the
//! gap (the machine is off in between), so the simulated time and the
//! stored bytes follow the samples received; epoch times in milliseconds
//! and a lone sample between gaps are 422 naming the line.

use axum::http::StatusCode;

use crate::testing::{TestApp, message};

/// `time_s,spool_lift_pct` rows at 100 Hz from `from_s` for `n` samples.
fn rows(from_s: f64, n: usize) -> String {
    (0..n)
        .map(|i| format!("{:.2},{}\n", from_s + i as f64 * 0.01, (i % 20) as f64))
        .collect()
}

/// 5 KB with a 3000 s gap between two rows: today one duty cycle of
/// 3000.5 s (113 s of work, 5 GB); split, two duty cycles of 0.49 s each,
/// the second 3000 s after the first, one run each.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_long_gap_splits_the_duty_cycle_and_bounds_the_simulated_time() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let csv = format!("time_s,spool_lift_pct\n{}{}", rows(0.0, 50), rows(3000.0, 50));
    let uri = format!("/api/v1/assets/{asset}/duty-cycles?start_s=1767592800");
    let (status, body) = app.post_csv(&uri, &csv).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    let stored = app.duty_cycles(&asset).await;
    let simulated: f64 = stored.iter().map(|(_, d)| d).sum();
    assert!(simulated < 1.0, "{simulated} s simulated for 100 samples: {stored:?}");
    assert_eq!(stored.len(), 2, "{stored:?}");
    assert!((stored[1].0 - stored[0].0 - 3000.0).abs() < 1e-6, "{stored:?}");
    let runs = body["runs"].as_array().expect("one run per duty cycle");
    assert_eq!(runs.len(), 2, "{body}");
    assert_eq!(body["run_id"], runs[0]["run_id"], "{body}");
    let bytes: i64 = sqlx::query_scalar("SELECT SUM(LENGTH(channels)) FROM duty_cycles WHERE asset_id = $1")
        .bind(&asset)
        .fetch_one(app.store.pool())
        .await
        .unwrap();
    assert!(
        bytes < 4 * csv.len() as i64,
        "{bytes} bytes stored for {} received",
        csv.len()
    );
}

/// Epoch times in milliseconds (`t` = 1767592800000, ...) are not 55 000
/// years from now: 422 naming line 2 and column `t`, nothing stored.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn epoch_milliseconds_are_refused_naming_the_line() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let csv: String = std::iter::once("t,spool_lift_pct\n".to_string())
        .chain((0..50).map(|i| format!("{},{}\n", 1_767_592_800_000_i64 + 10 * i, i % 7)))
        .collect();
    let (status, body) = app.post_csv(&format!("/api/v1/assets/{asset}/duty-cycles"), &csv).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let m = message(&body);
    assert!(
        m.contains("line 2") && m.contains("column \"t\"") && m.contains("milliseconds"),
        "{m}"
    );
    assert!(app.duty_cycles(&asset).await.is_empty());
}

/// A lone sample between two long gaps cannot be simulated: 422 naming its
/// line; nothing of the upload is stored.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_lone_sample_between_gaps_is_refused_naming_its_line() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let csv = format!(
        "time_s,spool_lift_pct\n{}{}{}",
        rows(0.0, 10),
        rows(100.0, 1),
        rows(200.0, 10)
    );
    let (status, body) = app.post_csv(&format!("/api/v1/assets/{asset}/duty-cycles"), &csv).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let m = message(&body);
    assert!(m.contains("line 12") && m.contains("gap"), "{m}");
    assert!(app.duty_cycles(&asset).await.is_empty());
}
