//! Issue 19.8: `--run-wall-time-s` bounds the whole run, not only the
//! solver. A run whose store is held by another writer for longer than its
//! wall-clock limit fails naming the limit (instead of waiting for the
//! store and finishing long after), and keeps nothing of its attempt.

use std::time::{Duration, Instant};

use hydrotwin_core::twin::CancelFlag;

use super::{RunLimits, RunOutcome, execute_run};
use crate::store::{Lease, NewAsset, NewDutyCycle, Store, new_id};
use crate::telemetry::parse_csv;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_wall_time_limit_bounds_the_stores_part_of_a_run() {
    let dir = std::env::temp_dir().join(format!("hydrotwin-wall-time-{}", new_id()));
    std::fs::create_dir_all(&dir).unwrap();
    let store = Store::open(&format!("sqlite://{}", dir.join("t.db").display()))
        .await
        .unwrap();
    let tenant = store.ensure_tenant("acme").await.unwrap();
    let asset = store
        .create_asset(&tenant.id, &NewAsset::new("cmm-lift", "SN-1", "2025-03-01"))
        .await
        .unwrap();
    let csv = std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/cmm-lift-duty-1.csv"))
        .unwrap();
    let parsed = parse_csv(&csv).unwrap();
    let (run, _) = store
        .accept_duty_cycle(&NewDutyCycle {
            tenant: &tenant.id,
            asset: &asset.id,
            start_s: parsed.start_s.unwrap(),
            duty: &parsed.duty,
            idempotency: None,
        })
        .await
        .unwrap();
    let lease = Lease::for_this_process(Duration::from_secs(600));
    assert!(store.claim_run(&run, &lease).await.unwrap());

    // another writer holds the database for 12 s
    let mut writer = store.pool().acquire().await.unwrap();
    sqlx::raw_sql("BEGIN IMMEDIATE").execute(&mut *writer).await.unwrap();
    let held = tokio::spawn(async move {
        tokio::time::sleep(Duration::from_secs(12)).await;
        sqlx::raw_sql("ROLLBACK").execute(&mut *writer).await.unwrap();
    });
    let limit = Duration::from_secs(2);
    let started = Instant::now();
    let outcome = execute_run(
        &store,
        &run,
        RunLimits { wall_time: Some(limit) },
        &lease,
        &CancelFlag::new(),
    )
    .await;
    held.await.unwrap();
    let RunOutcome::Failed(reason) = outcome else {
        panic!("{outcome:?} after {:?}", started.elapsed());
    };
    assert!(reason.contains("wall-clock limit of 2 s"), "{reason}");
    let stored = store.run_by_id(&run).await.unwrap().unwrap();
    assert_eq!(stored.reason.as_deref(), Some(reason.as_str()));
    assert_eq!(stored.summary, None);
    assert!(store.series_names(&run).await.unwrap().is_empty());
    assert_eq!(store.recording(&run).await.unwrap(), None);
    assert!(store.fatigue_rows(&asset.id).await.unwrap().is_empty());
    store.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}
