//! The twin's tables on SQLite and PostgreSQL (`tests::stores`): machine
//! versions (numbering, the file version added once, the version valid for
//! a duty cycle), calibration jobs (one open per asset, claimed under a
//! lease, finished with the version they made, the runs from its start
//! queued again) and the recalibration policy.

use super::tests::{asset, duty, stores};
use super::*;

fn file_version<'a>(text: &'a str) -> NewMachineVersion<'a> {
    NewMachineVersion {
        origin: VersionOrigin::File,
        machine: "cmm-lift",
        calibration_id: None,
        valid_from_s: None,
        format: "toml",
        text,
    }
}

#[tokio::test]
async fn versions_number_up_and_the_file_is_added_once() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        let mut tx = store.pool().begin().await.unwrap();
        assert_eq!(
            add_file_version_if_changed_in(&mut tx, &a.id, &file_version("v = 1"))
                .await
                .unwrap(),
            Some(1)
        );
        assert_eq!(
            add_file_version_if_changed_in(&mut tx, &a.id, &file_version("v = 1"))
                .await
                .unwrap(),
            None,
            "the same file again adds nothing"
        );
        let calibrated = NewMachineVersion {
            origin: VersionOrigin::Calibration,
            calibration_id: Some("c1"),
            valid_from_s: Some(1000.0),
            ..file_version("v = 2")
        };
        assert_eq!(add_machine_version_in(&mut tx, &a.id, &calibrated).await.unwrap(), 2);
        // the latest file version is still the file: nothing to add
        assert_eq!(
            add_file_version_if_changed_in(&mut tx, &a.id, &file_version("v = 1"))
                .await
                .unwrap(),
            None
        );
        tx.commit().await.unwrap();
        let versions = store.machine_versions(&a.id).await.unwrap();
        assert_eq!(versions.len(), 2);
        assert_eq!(versions[1].text_sha256, sha256_hex("v = 2"));
        assert_eq!(version_for(&versions, 999.0).map(|v| v.version), Some(1));
        assert_eq!(version_for(&versions, 1000.0).map(|v| v.version), Some(2));
        let mut tx = store.pool().begin().await.unwrap();
        assert_eq!(
            add_file_version_if_changed_in(&mut tx, &a.id, &file_version("v = 3"))
                .await
                .unwrap(),
            Some(3),
            "a changed file is a new version"
        );
        tx.commit().await.unwrap();
        let versions = store.machine_versions(&a.id).await.unwrap();
        assert_eq!(
            version_for(&versions, 2000.0).map(|v| v.version),
            Some(3),
            "a file version valid from the start supersedes the calibration"
        );
        assert_eq!(store.machine_version(&a.id, 2).await.unwrap().unwrap().text, "v = 2");
        assert!(store.machine_version(&a.id, 9).await.unwrap().is_none());
    }
}

#[tokio::test]
async fn one_open_calibration_per_asset_claimed_finished_and_its_runs_queued_again() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        let lease = Lease::for_this_process(std::time::Duration::from_secs(30));
        let mut runs = Vec::new();
        for start_s in [100.0, 200.0, 300.0] {
            let (run, _) = store
                .accept_duty_cycle(&NewDutyCycle {
                    tenant: &tenant.id,
                    asset: &a.id,
                    start_s,
                    duty: &duty(),
                    idempotency: None,
                })
                .await
                .unwrap();
            assert!(store.claim_run(&run, &lease).await.unwrap());
            let mut conn = store.pool().acquire().await.unwrap();
            assert!(finish_run_in(&mut conn, &run, &lease.worker, "{}").await.unwrap());
            runs.push(run);
        }
        let duties = store.latest_duty_cycles(&a.id, 2).await.unwrap();
        assert_eq!(duties.len(), 2, "the latest two, oldest first");
        assert_eq!(
            store.duty_cycle_start(&duties[0]).await.unwrap().map(|d| d.1),
            Some(200.0)
        );
        let new = NewCalibration {
            tenant: &tenant.id,
            asset: &a.id,
            trigger: CalibrationTrigger::Request,
            duty_cycle_ids: &duties,
            parameters: &["fluid.bulk_modulus_mpa".to_string()],
            max_iterations: 15,
        };
        let id = store.queue_calibration(&new).await.unwrap();
        match store.queue_calibration(&new).await {
            Err(StoreError::Conflict(m)) => assert!(m.contains(&id), "{m}"),
            other => panic!("a second open calibration: {other:?}"),
        }
        assert_eq!(
            store.claim_next(JobTable::Calibrations, &lease).await.unwrap(),
            Some(id.clone())
        );
        store.set_calibration_base(&id, &lease.worker, 1).await.unwrap();
        store
            .set_job_progress(JobTable::Calibrations, &id, &lease.worker, 0.5)
            .await
            .unwrap();
        let mut tx = store.pool().begin().await.unwrap();
        assert!(renew_in(&mut tx, JobTable::Calibrations, &id, &lease).await.unwrap());
        assert_eq!(requeue_runs_from_in(&mut tx, &a.id, Some(200.0)).await.unwrap(), 2);
        let report = serde_json::json!({"iterations": 3});
        assert!(
            finish_calibration_in(&mut tx, &id, &lease.worker, &report, 2)
                .await
                .unwrap()
        );
        tx.commit().await.unwrap();
        let job = store.calibration(&tenant.id, &id).await.unwrap().unwrap();
        assert_eq!(job.status, RunStatus::Done);
        assert_eq!((job.base_version, job.result_version), (Some(1), Some(2)));
        assert_eq!(job.report, Some(report));
        assert_eq!(job.duty_cycle_ids, duties);
        assert!(
            store.calibration("other", &id).await.unwrap().is_none(),
            "tenants see only their own"
        );
        let mut now = Vec::new();
        for r in &runs {
            now.push(store.run_by_id(r).await.unwrap().unwrap().status);
        }
        assert_eq!(
            now,
            [RunStatus::Done, RunStatus::Queued, RunStatus::Queued],
            "the runs from 200 s on"
        );
        // another calibration may be queued now that none is open
        assert!(store.queue_calibration(&new).await.is_ok());
        assert_eq!(store.calibrations_of_asset(&a.id).await.unwrap().len(), 2);
    }
}

#[tokio::test]
async fn the_recalibration_policy_is_set_replaced_and_removed() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        assert_eq!(store.recalibration_policy(&a.id).await.unwrap(), None);
        let mut policy = RecalibrationPolicy {
            fit_ratio: 2.0,
            duty_cycles: 3,
            parameters: vec!["fluid.bulk_modulus_mpa".into()],
        };
        store.set_recalibration_policy(&a.id, Some(&policy)).await.unwrap();
        policy.fit_ratio = 3.0;
        store.set_recalibration_policy(&a.id, Some(&policy)).await.unwrap();
        assert_eq!(store.recalibration_policy(&a.id).await.unwrap(), Some(policy));
        store.set_recalibration_policy(&a.id, None).await.unwrap();
        assert_eq!(store.recalibration_policy(&a.id).await.unwrap(), None);
    }
}
