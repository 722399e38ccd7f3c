//! Issue 19.4: an asset's telemetry is a timeline. A duty cycle that
//! overlaps time already accepted for the asset is 409 naming the overlap;
//! with `?replace=true` the duty cycles it overlaps are removed with their
//! runs and damage, and the asset's fatigue is recounted in time order.

use std::time::Duration;

use axum::http::StatusCode;
use hydrotwin_core::twin::CancelFlag;
use serde_json::Value;

use crate::jobs::{RunLimits, RunOutcome, execute_run};
use crate::store::Lease;
use crate::testing::{TestApp, message};

fn data(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

/// The `t` file shifted by `offset_s`.
fn shifted(csv: &str, offset_s: f64) -> String {
    let mut lines = csv.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let (t, rest) = line.split_once(',').unwrap();
        out.push_str(&format!("{:.2},{rest}\n", t.parse::<f64>().unwrap() + offset_s));
    }
    out
}

/// Simulates and counts a queued run.
async fn process(app: &TestApp, run: &str) {
    let lease = Lease::for_this_process(Duration::from_secs(300));
    assert!(app.store.claim_run(run, &lease).await.unwrap());
    let outcome = execute_run(
        &app.store,
        run,
        RunLimits { wall_time: None },
        &lease,
        &CancelFlag::new(),
    )
    .await;
    assert_eq!(outcome, RunOutcome::Done);
}

/// Damage per hot spot, in hot-spot order.
async fn damage(app: &TestApp, asset: &str) -> Vec<(String, f64)> {
    let rows = app.store.fatigue_rows(asset).await.unwrap();
    rows.into_iter().map(|r| (r.hot_spot, r.damage)).collect()
}

fn run_id(body: &Value) -> String {
    body["run_id"].as_str().unwrap().to_string()
}

/// The same epoch-timed file twice without a key: the second is 409 naming
/// the duty cycle and run it overlaps (not counted twice); a file that
/// overlaps it by part is 409 too; one that starts where it ends is taken.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_overlapping_duty_cycle_is_a_conflict_naming_the_overlap() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let uri = format!("/api/v1/assets/{asset}/duty-cycles");
    let duty = data("cmm-lift-duty-1.csv");
    let (status, first) = app.post_csv(&uri, &duty).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{first}");
    let (status, body) = app.post_csv(&uri, &duty).await;
    assert_eq!(status, StatusCode::CONFLICT, "{body}");
    assert_eq!(body["error"], "overlap", "{body}");
    let m = message(&body);
    assert!(
        m.contains(&run_id(&first)) && m.contains("2026-01-05T06:00:00") && m.contains("replace=true"),
        "{m}"
    );
    let (status, body) = app.post_csv(&uri, &shifted(&duty, 1.0)).await;
    assert_eq!(status, StatusCode::CONFLICT, "{body}");
    assert_eq!(app.duty_cycles(&asset).await.len(), 1);
    let (status, body) = app.post_csv(&uri, &shifted(&duty, 1.5)).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    assert_eq!(app.duty_cycles(&asset).await.len(), 2);
}

/// Uploads that do not say when they were recorded (`time_s` without
/// `start_s`) go on the end of the asset's timeline: two of them back to
/// back never overlap.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn uploads_without_a_start_time_are_appended_to_the_timeline() {
    let app = TestApp::new().await;
    let asset = app.asset("cmm-lift").await;
    let uri = format!("/api/v1/assets/{asset}/duty-cycles");
    let csv = "time_s,spool_lift_pct\n0,0\n0.5,10\n1,20\n";
    for _ in 0..3 {
        let (status, body) = app.post_csv(&uri, csv).await;
        assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    }
    let stored = app.duty_cycles(&asset).await;
    assert_eq!(stored.len(), 3);
    for w in stored.windows(2) {
        assert!(w[1].0 >= w[0].0 + w[0].1, "{stored:?}");
    }
}

/// Two duty cycles counted, then the first replaced by the same telemetry:
/// right away its run and damage are gone and the asset's damage is the
/// second's alone; once the new run is done, the damage is again the two
/// counted in time order. On SQLite and (when configured) PostgreSQL.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn replace_removes_the_old_run_and_recounts_the_asset_in_order() {
    for (store, _dir) in crate::store::tests::stores().await {
        replace_and_recount(&TestApp::on(store).await).await;
    }
}

async fn replace_and_recount(app: &TestApp) {
    let asset = app.asset("cmm-lift").await;
    let uri = format!("/api/v1/assets/{asset}/duty-cycles");
    let (one, two) = (data("cmm-lift-duty-1.csv"), data("cmm-lift-duty-2.csv"));
    let (_, a) = app.post_csv(&uri, &one).await;
    let (_, b) = app.post_csv(&uri, &two).await;
    process(app, &run_id(&a)).await;
    process(app, &run_id(&b)).await;
    let both = damage(app, &asset).await;
    assert!(both.iter().any(|(_, d)| *d > 0.0), "{both:?}");

    let (status, again) = app.post_csv(&format!("{uri}?replace=true"), &one).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{again}");
    assert_eq!(again["replaced"][0]["run_id"], a["run_id"], "{again}");
    let (status, _) = app
        .call(
            "GET",
            &format!("/api/v1/runs/{}", run_id(&a)),
            "application/json",
            Vec::new(),
        )
        .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert_eq!(app.duty_cycles(&asset).await.len(), 2);
    let history = app.store.damage_history(&asset).await.unwrap();
    assert!(history.iter().all(|p| p.run_id == run_id(&b)), "{history:?}");
    let alone = damage(app, &asset).await;
    for ((h, d_alone), (_, d_both)) in alone.iter().zip(&both) {
        assert!(*d_alone <= *d_both, "{h}: {d_alone} > {d_both}");
    }
    assert_ne!(alone, both);

    process(app, &run_id(&again)).await;
    let recounted = damage(app, &asset).await;
    for ((h, d), (_, d_both)) in recounted.iter().zip(&both) {
        assert!((d - d_both).abs() <= 1e-9 * d_both.abs(), "{h}: {d} vs {d_both}");
    }
}
