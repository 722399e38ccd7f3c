//! Store tests on SQLite (always) and PostgreSQL (when
//! `HYDROTWIN_TEST_POSTGRES_URL` names a database; without it one `SKIPPED`
//! line says so, and under `CI` every store test fails).

use hydrotwin_core::twin::{Channel, DutyCycle};

use super::*;

/// The backends to test: a fresh SQLite file, and PostgreSQL when configured.
pub(crate) async fn stores() -> Vec<(Store, Option<tempdir::TempDir>)> {
    let dir = tempdir::TempDir::new();
    let mut out = vec![(
        Store::open(&format!("sqlite://{}", dir.path().join("t.db").display()))
            .await
            .unwrap(),
        Some(dir),
    )];
    if let Some(url) = postgres_url() {
        out.push((Store::open(&fresh_postgres_database(&url).await).await.unwrap(), None));
    }
    out
}

/// The PostgreSQL URL of the tests; without it the PostgreSQL half of the
/// store tests is reported as not run, once per test process (a failure
/// under `CI`).
fn postgres_url() -> Option<String> {
    static REPORTED: std::sync::Mutex<bool> = std::sync::Mutex::new(false);
    if let Ok(url) = std::env::var(crate::test_prerequisite::POSTGRES_URL_VAR)
        && !url.trim().is_empty()
    {
        return Some(url);
    }
    let mut reported = REPORTED.lock().unwrap_or_else(|e| e.into_inner());
    if !*reported || crate::test_prerequisite::under_ci() {
        *reported = true;
        crate::test_prerequisite::not_run(
            "the store tests on PostgreSQL (they ran on SQLite)",
            &format!(
                "need PostgreSQL: set {}=postgres://USER@HOST:PORT/DB (.ci/run starts a server)",
                crate::test_prerequisite::POSTGRES_URL_VAR
            ),
        );
    }
    None
}

/// A new, empty database on the PostgreSQL server of `url` (so that tests
/// running in parallel do not see each other's runs); its URL.
async fn fresh_postgres_database(url: &str) -> String {
    use sqlx::Connection;
    sqlx::any::install_default_drivers();
    let (server, _) = url.rsplit_once('/').expect("a database URL ends in /NAME");
    let name = format!("hydrotwin_store_{}", new_id());
    let mut admin = sqlx::AnyConnection::connect(url).await.unwrap();
    sqlx::raw_sql(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
        .execute(&mut admin)
        .await
        .unwrap();
    admin.close().await.unwrap();
    format!("{server}/{name}")
}

pub(super) mod tempdir {
    /// A temporary directory removed on drop.
    pub struct TempDir(std::path::PathBuf);
    impl TempDir {
        pub fn new() -> Self {
            let p = std::env::temp_dir().join(format!("hydrotwin-store-{}", super::new_id()));
            std::fs::create_dir_all(&p).unwrap();
            TempDir(p)
        }
        pub fn path(&self) -> &std::path::Path {
            &self.0
        }
    }
    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

pub(super) fn duty() -> DutyCycle {
    DutyCycle {
        time_s: vec![0.0, 0.5, 1.0],
        channels: vec![Channel {
            name: "spool_lift_pct".into(),
            values: vec![0.0, f64::NAN, 50.0],
        }],
    }
}

pub(super) async fn asset(store: &Store, tenant: &str) -> Asset {
    store
        .create_asset(tenant, &NewAsset::new("cmm-lift", "SN-1", "2024-01-01"))
        .await
        .unwrap()
}

/// Keys are stored hashed and resolve to their tenant only.
#[tokio::test]
async fn keys_resolve_to_their_tenant_and_are_stored_hashed() {
    for (store, _dir) in stores().await {
        let name = format!("t-{}", new_id());
        let (tenant, key) = store.create_key(&name).await.unwrap();
        assert_eq!(store.tenant_for_key(&key).await.unwrap(), Some(tenant.clone()));
        assert_eq!(store.tenant_for_key("ht_wrong").await.unwrap(), None);
        let stored: Vec<String> = sqlx::query_scalar("SELECT key_sha256 FROM api_keys WHERE tenant_id = $1")
            .bind(&tenant.id)
            .fetch_all(store.pool())
            .await
            .unwrap();
        assert_eq!(stored, vec![sha256_hex(&key)]);
    }
}

/// A series of awkward floats (subnormal, -0, extremes) comes back bit for bit,
/// across chunk boundaries.
#[tokio::test]
async fn series_round_trip_bit_exactly_across_chunks() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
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
        let mut values: Vec<f64> = (0..CHUNK_SAMPLES * 2 + 7)
            .map(|i| (i as f64 * 0.37).sin() * 1.234e8)
            .collect();
        values[3] = -0.0;
        values[5] = f64::MIN_POSITIVE / 3.0;
        values[7] = f64::MAX;
        store.put_series(&run, "hs:weld", &values).await.unwrap();
        let back = store.series(&run, "hs:weld").await.unwrap().unwrap();
        assert_eq!(back.len(), values.len());
        assert!(back.iter().zip(&values).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(store.series(&run, "hs:none").await.unwrap(), None);
    }
}

/// A retried upload with the same Idempotency-Key, asset and body returns the
/// first run and stores nothing new; the key with another body or on another
/// asset is refused; a run is claimed by one worker only.
#[tokio::test]
async fn idempotent_upload_and_single_claim() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        let d = duty();
        let new = NewDutyCycle {
            tenant: &tenant.id,
            asset: &a.id,
            start_s: 1.7e9,
            duty: &d,
            idempotency: Some(Idempotency {
                key: "k1",
                body_sha256: "h1",
            }),
        };
        let (first, fresh) = store.accept_duty_cycle(&new).await.unwrap();
        let (again, fresh_again) = store.accept_duty_cycle(&new).await.unwrap();
        assert!(fresh && !fresh_again);
        assert_eq!(first, again);
        let other_body = NewDutyCycle {
            idempotency: Some(Idempotency {
                key: "k1",
                body_sha256: "h2",
            }),
            ..new.clone()
        };
        let e = store.accept_duty_cycle(&other_body).await.unwrap_err();
        assert!(
            matches!(
                e,
                StoreError::IdempotencyKeyReused {
                    reuse: KeyReuse::OtherBody,
                    ..
                }
            ),
            "{e}"
        );
        let b = asset(&store, &tenant.id).await;
        let other_asset = NewDutyCycle {
            asset: &b.id,
            ..new.clone()
        };
        let e = store.accept_duty_cycle(&other_asset).await.unwrap_err();
        assert!(
            matches!(
                e,
                StoreError::IdempotencyKeyReused {
                    reuse: KeyReuse::OtherAsset,
                    ..
                }
            ),
            "{e}"
        );
        assert!(store.runs_of_asset(&tenant.id, &b.id).await.unwrap().is_empty());
        let run = store.run(&tenant.id, &first).await.unwrap().unwrap();
        assert_eq!(run.status, RunStatus::Queued);
        let stored = store.duty_cycle(&run.duty_cycle_id).await.unwrap().unwrap();
        assert_eq!(stored.duty.time_s, d.time_s);
        assert!(stored.duty.channels[0].values[1].is_nan());
        let claims = futures_claims(&store, &first).await;
        assert_eq!(claims, 1);
        assert_eq!(store.run_by_id(&first).await.unwrap().unwrap().attempts, 1);
    }
}

/// Eight concurrent claims of one run by eight workers: exactly one succeeds.
async fn futures_claims(store: &Store, run: &str) -> usize {
    let mut handles = Vec::new();
    for _ in 0..8 {
        let (s, r) = (store.clone(), run.to_string());
        let lease = Lease::for_this_process(std::time::Duration::from_secs(30));
        handles.push(tokio::spawn(async move { s.claim_run(&r, &lease).await.unwrap() }));
    }
    let mut n = 0;
    for h in handles {
        n += usize::from(h.await.unwrap());
    }
    n
}

/// Lease life cycle: a run claimed by a worker that stops renewing is queued
/// again once its lease has expired and taken by another worker; the first
/// worker can then neither store output, nor finish, fail or report progress
/// on it, while the new holder can. A live lease is never requeued.
#[tokio::test]
async fn expired_lease_is_requeued_and_its_old_holder_is_locked_out() {
    use std::time::Duration;
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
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
        let stalled = Lease::for_this_process(Duration::from_millis(50));
        let live = Lease::for_this_process(Duration::from_secs(60));
        assert_ne!(stalled.worker, live.worker);
        // the oldest queued run of this asset is ours (other tests' runs may be queued too)
        assert!(store.claim_run(&run, &stalled).await.unwrap());
        assert_eq!(
            store.run_lease(&run).await.unwrap().unwrap().0.as_deref(),
            Some(&*stalled.worker)
        );
        assert!(
            !store.claim_run(&run, &live).await.unwrap(),
            "a held run is not claimable"
        );
        tokio::time::sleep(Duration::from_millis(120)).await;
        assert!(store.requeue_expired().await.unwrap() >= 1);
        let queued = store.run_by_id(&run).await.unwrap().unwrap();
        assert_eq!((queued.status, queued.attempts), (RunStatus::Queued, 1));
        assert!(store.claim_run(&run, &live).await.unwrap());
        store.requeue_expired().await.unwrap();
        assert_eq!(
            store.run_by_id(&run).await.unwrap().unwrap().status,
            RunStatus::Running,
            "live lease kept"
        );

        let values = [1.0, 2.0];
        let series = [("hs:x".to_string(), &values[..])];
        assert!(!store.put_run_output(&run, &stalled, &series, "{}").await.unwrap());
        assert_eq!(store.series(&run, "hs:x").await.unwrap(), None);
        assert!(!store.renew_lease(&run, &stalled).await.unwrap());
        assert!(!store.fail_run(&run, &stalled.worker, "late").await.unwrap());
        store.set_progress(&run, &stalled.worker, 0.5).await.unwrap();
        let mut conn = store.pool().acquire().await.unwrap();
        assert!(!finish_run_in(&mut conn, &run, &stalled.worker, "{}").await.unwrap());
        let still = store.run_by_id(&run).await.unwrap().unwrap();
        assert_eq!((still.status, still.progress), (RunStatus::Running, 0.0));

        assert!(store.renew_lease(&run, &live).await.unwrap());
        assert!(store.put_run_output(&run, &live, &series, "{}").await.unwrap());
        assert!(finish_run_in(&mut conn, &run, &live.worker, "{}").await.unwrap());
        let done = store.run_by_id(&run).await.unwrap().unwrap();
        assert_eq!((done.status, done.attempts), (RunStatus::Done, 2));
        assert_eq!(store.series(&run, "hs:x").await.unwrap(), Some(values.to_vec()));
        // a finished run is not queued again, and its lease cannot be renewed
        assert!(!store.renew_lease(&run, &live).await.unwrap());
        store.requeue_expired().await.unwrap();
        assert_eq!(store.run_by_id(&run).await.unwrap().unwrap().status, RunStatus::Done);
    }
}

/// Claiming the next run: N concurrent claimers over N queued runs each get a
/// different run (`FOR UPDATE SKIP LOCKED` / the atomic SQLite update), and
/// release queues a worker's runs again.
#[tokio::test]
async fn concurrent_claim_next_hands_out_each_run_once() {
    use std::collections::BTreeSet;
    use std::time::Duration;
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        let mut runs = BTreeSet::new();
        for k in 0..6 {
            let (run, _) = store
                .accept_duty_cycle(&NewDutyCycle {
                    tenant: &tenant.id,
                    asset: &a.id,
                    start_s: 1.7e9 + k as f64,
                    duty: &duty(),
                    idempotency: None,
                })
                .await
                .unwrap();
            runs.insert(run);
        }
        let lease = Lease::for_this_process(Duration::from_secs(60));
        let mut handles = Vec::new();
        for _ in 0..12 {
            let (s, l) = (store.clone(), lease.clone());
            handles.push(tokio::spawn(async move { s.claim_next_run(&l).await.unwrap() }));
        }
        let mut claimed = Vec::new();
        for h in handles {
            claimed.extend(h.await.unwrap());
        }
        let distinct: BTreeSet<String> = claimed.iter().cloned().collect();
        assert_eq!(distinct.len(), claimed.len(), "a run was claimed twice: {claimed:?}");
        // other tests' queued runs may be claimed too; all of ours are
        assert!(runs.is_subset(&distinct), "{runs:?} not all in {distinct:?}");
        assert!(store.release_claims(&lease.worker).await.unwrap() >= runs.len() as u64);
        for run in &runs {
            let r = store.run_by_id(run).await.unwrap().unwrap();
            assert_eq!((r.status, r.attempts), (RunStatus::Queued, 1));
        }
    }
}

/// Another tenant sees neither the asset nor the run.
#[tokio::test]
async fn other_tenant_sees_nothing() {
    for (store, _dir) in stores().await {
        let owner = store.ensure_tenant(&format!("a-{}", new_id())).await.unwrap();
        let other = store.ensure_tenant(&format!("b-{}", new_id())).await.unwrap();
        let a = asset(&store, &owner.id).await;
        let (run, _) = store
            .accept_duty_cycle(&NewDutyCycle {
                tenant: &owner.id,
                asset: &a.id,
                start_s: 0.0,
                duty: &duty(),
                idempotency: None,
            })
            .await
            .unwrap();
        assert!(store.asset(&owner.id, &a.id).await.unwrap().is_some());
        assert!(store.asset(&other.id, &a.id).await.unwrap().is_none());
        assert!(store.run(&other.id, &run).await.unwrap().is_none());
        assert!(store.assets(&other.id).await.unwrap().is_empty());
        assert!(!store.delete_asset(&other.id, &a.id).await.unwrap());
    }
}
