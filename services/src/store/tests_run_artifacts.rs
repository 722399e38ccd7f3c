//! Store tests of a run's recording and sensor series, on SQLite and (when
//! configured) PostgreSQL.

use super::tests::{asset, duty, stores};
use super::*;

/// A queued run of a new asset of a new tenant.
async fn queued_run(store: &Store) -> (String, String) {
    let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
    let a = asset(store, &tenant.id).await;
    let (run, _) = store
        .accept_duty_cycle(&NewDutyCycle {
            tenant: &tenant.id,
            asset: &a.id,
            start_s: 1.7e9,
            duty: &duty(),
            idempotency: None,
        })
        .await
        .unwrap();
    (a.id, run)
}

/// A recording longer than two chunks reads back byte for byte, a second
/// one replaces it, a run without one reads `None`, and deleting the asset
/// deletes the recording with its run.
#[tokio::test]
async fn recording_round_trips_in_chunks_and_goes_with_its_run() {
    for (store, _dir) in stores().await {
        let (asset_id, run) = queued_run(&store).await;
        assert_eq!(store.recording(&run).await.unwrap(), None);
        let bytes: Vec<u8> = (0..RECORDING_CHUNK_BYTES * 2 + 123)
            .map(|i| (i.wrapping_mul(2_654_435_761) >> 7) as u8)
            .collect();
        store.put_recording(&run, &bytes).await.unwrap();
        let chunks: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM run_recordings WHERE run_id = $1")
            .bind(&run)
            .fetch_one(store.pool())
            .await
            .unwrap();
        assert_eq!(chunks, 3);
        assert_eq!(store.recording(&run).await.unwrap().as_deref(), Some(&bytes[..]));
        store.put_recording(&run, b"RRF2 short").await.unwrap();
        assert_eq!(
            store.recording(&run).await.unwrap().as_deref(),
            Some(&b"RRF2 short"[..])
        );
        let tenant: String = sqlx::query_scalar("SELECT tenant_id FROM assets WHERE id = $1")
            .bind(&asset_id)
            .fetch_one(store.pool())
            .await
            .unwrap();
        assert!(store.delete_asset(&tenant, &asset_id).await.unwrap());
        assert_eq!(store.recording(&run).await.unwrap(), None);
    }
}

/// Sensor series read back bit for bit under their sensor id (ids with `:`
/// included); columns of different lengths are refused.
#[tokio::test]
async fn sensor_series_round_trip_bit_for_bit() {
    for (store, _dir) in stores().await {
        let (_, run) = queued_run(&store).await;
        let n = CHUNK_SAMPLES + 5;
        let series = SensorSeries {
            sensor: "p:lift-a".into(),
            time_s: (0..n).map(|i| i as f64 * 0.01).collect(),
            measured: (0..n).map(|i| 100.0 + (i as f64 * 0.1).sin() / 3.0).collect(),
            model: (0..n).map(|i| 100.0 + (i as f64 * 0.1).cos() / 7.0).collect(),
        };
        store.put_sensor_series(&run, &series).await.unwrap();
        store.put_series(&run, "hs:weld", &[1.0, 2.0]).await.unwrap();
        let back = store.sensor_series(&run, "p:lift-a").await.unwrap().unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.time_s), bits(&series.time_s));
        assert_eq!(bits(&back.measured), bits(&series.measured));
        assert_eq!(bits(&back.model), bits(&series.model));
        assert_eq!(store.sensor_series_names(&run).await.unwrap(), vec!["p:lift-a"]);
        assert_eq!(store.sensor_series(&run, "p:lift-b").await.unwrap(), None);
        let mut bad = series.clone();
        bad.model.pop();
        let error = store.put_sensor_series(&run, &bad).await.unwrap_err();
        assert!(error.to_string().contains("p:lift-a"), "{error}");
    }
}

/// SQLite connections run in WAL mode at `synchronous = NORMAL` and leave
/// checkpoints to [`Store::checkpoint`] (SQLite documentation, "Write-Ahead
/// Logging": commits append to the WAL; a checkpoint copies it into the
/// file): a stored recording of 3 MiB sits in the WAL until the checkpoint
/// copies every frame into the database file, and reads back byte for byte
/// before and after.
#[tokio::test]
async fn sqlite_recording_waits_in_the_wal_until_the_checkpoint() {
    let (store, dir) = stores().await.swap_remove(0);
    let dir = dir.expect("the first store is a SQLite file");
    let pragma = |name: &'static str| {
        let pool = store.pool().clone();
        async move { sqlx::query_scalar::<_, i64>(name).fetch_one(&pool).await.unwrap() }
    };
    assert_eq!(pragma("PRAGMA synchronous").await, 1, "NORMAL");
    assert_eq!(pragma("PRAGMA wal_autocheckpoint").await, 0);
    let mode: String = sqlx::query_scalar("PRAGMA journal_mode")
        .fetch_one(store.pool())
        .await
        .unwrap();
    assert_eq!(mode, "wal");

    let (_, run) = queued_run(&store).await;
    let bytes: Vec<u8> = (0..3 * RECORDING_CHUNK_BYTES)
        .map(|i| (i.wrapping_mul(2_246_822_519) >> 9) as u8)
        .collect();
    let file_len = || std::fs::metadata(dir.path().join("t.db")).unwrap().len();
    let before = file_len();
    store.put_recording(&run, &bytes).await.unwrap();
    let wal = std::fs::metadata(dir.path().join("t.db-wal")).unwrap().len();
    assert!(wal > bytes.len() as u64, "WAL of {wal} bytes");
    assert!(file_len() < before + bytes.len() as u64, "not yet copied into the file");
    assert_eq!(store.recording(&run).await.unwrap().as_deref(), Some(&bytes[..]));

    store.checkpoint().await.unwrap();
    assert!(file_len() >= before + bytes.len() as u64, "copied into the file");
    let (busy, frames, copied): (i64, i64, i64) = sqlx::query_as("PRAGMA wal_checkpoint(PASSIVE)")
        .fetch_one(store.pool())
        .await
        .unwrap();
    assert_eq!((busy, frames), (0, copied), "every WAL frame is in the file");
    assert_eq!(store.recording(&run).await.unwrap().as_deref(), Some(&bytes[..]));
}
