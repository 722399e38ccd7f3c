//! Counting an asset's fatigue holds the database write lock (SQLite) for
//! its transaction; the reads it makes meanwhile (the run's summary and
//! stress series) go through that transaction's own connection. Read
//! through the pool instead, they waited for a connection that uploads
//! waiting for the write lock held: 50 concurrent uploads with two runs
//! counting ended in 500s after the pool's 30 s timeout (the service bench).

use std::time::Duration;

use super::count_run_into_asset;
use super::tests_life::{THREE_CYCLES_MPA, store_synthetic_run};
use crate::store::{NewAsset, NewDutyCycle, Store, lock_asset_fatigue_in, new_id};

fn new_asset() -> NewAsset {
    NewAsset {
        machine: "cmm-lift".into(),
        serial: "SN-1".into(),
        commissioned: "2025-01-15".into(),
        prior_damage: 0.0,
        allowed_damage: 1.0,
        hours_per_day: 8.0,
        recording_method: None,
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn counting_under_the_write_lock_needs_no_second_connection() {
    let dir = std::env::temp_dir().join(format!("hydrotwin-count-lock-{}", new_id()));
    std::fs::create_dir_all(&dir).unwrap();
    let store = Store::open(&format!("sqlite://{}", dir.join("t.db").display()))
        .await
        .unwrap();
    let tenant = store.ensure_tenant("acme").await.unwrap();
    let asset = store.create_asset(&tenant.id, &new_asset()).await.unwrap();
    let (run, _, _) = store_synthetic_run(&store, &tenant.id, &asset, &THREE_CYCLES_MPA, 1.7e9, "file").await;
    let mut others = Vec::new();
    for _ in 0..10 {
        others.push(store.create_asset(&tenant.id, &new_asset()).await.unwrap());
    }

    let duty_cycle = store.run_by_id(&run).await.unwrap().unwrap().duty_cycle_id;
    let duty = store.duty_cycle(&duty_cycle).await.unwrap().unwrap().duty;

    // the counting transaction takes the write lock ...
    let mut tx = store.pool().begin().await.unwrap();
    lock_asset_fatigue_in(&mut tx, &asset.id, "test", &run).await.unwrap();
    // ... while uploads take every other connection of the pool, waiting for it
    let uploads: Vec<_> = others
        .iter()
        .map(|other| {
            let (store, tenant, other, duty) = (store.clone(), tenant.id.clone(), other.id.clone(), duty.clone());
            tokio::spawn(async move {
                store
                    .accept_duty_cycle(&NewDutyCycle {
                        tenant: &tenant,
                        asset: &other,
                        start_s: 1.7e9,
                        duty: &duty,
                        idempotency: None,
                    })
                    .await
            })
        })
        .collect();
    tokio::time::sleep(Duration::from_millis(500)).await;
    // a read through the pool now waits (the fault: counting used to read so)
    let through_pool = tokio::time::timeout(
        Duration::from_secs(2),
        store.series(&run, &crate::domain::series_names::hot_spot_stress("lug")),
    )
    .await;
    assert!(
        through_pool.is_err(),
        "the pool had a connection free: {through_pool:?}"
    );
    let counted = tokio::time::timeout(Duration::from_secs(10), count_run_into_asset(&mut tx, &asset.id, &run)).await;
    assert!(matches!(counted, Ok(Ok(()))), "counting stalled or failed: {counted:?}");
    tx.commit().await.unwrap();
    for upload in uploads {
        upload.await.unwrap().unwrap();
    }
    assert_eq!(store.fatigue_rows(&asset.id).await.unwrap().len(), 1);
    store.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}
