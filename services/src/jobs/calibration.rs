//! One calibration job: the asset's machine version valid at the latest of
//! the chosen duty cycles, calibrated against them on a blocking thread
//! (`core::twin::calibration`), under a lease renewed while it runs; the
//! result becomes a new machine version valid from the earliest of them,
//! and the runs of the duty cycles from that instant on are queued again,
//! all in one transaction, with the uncertainty the estimates leave in each
//! hot spot's stresses (the life band's u_cal).

use hydrotwin_core::machine::{Format, MachineDescription};
use hydrotwin_core::twin::CancelFlag;
use hydrotwin_core::twin::calibration::{
    CalibrationError, CalibrationOptions, calibrate_observed, stress_scale_uncertainty,
};

use super::job_lease::{Progress, keep_lease, report_progress};
use crate::store::{
    CalibrationJob, JobTable, Lease, NewMachineVersion, Store, VersionOrigin, add_machine_version_in,
    finish_calibration_in, renew_in, requeue_runs_from_in, set_calibration_uncertainty_in, version_for,
};
use crate::twin::{CalibrationReport, asset_versions, version_format};

/// How a claimed calibration ended for this worker.
#[derive(Clone, Debug, PartialEq)]
pub enum CalibrationOutcome {
    /// A new machine version, with the runs it changes queued again.
    Done { version: i64, requeued_runs: u64 },
    /// Marked failed with this reason.
    Failed(String),
    /// The lease was lost or the flag raised: nothing was kept.
    Stopped,
}

/// Runs the calibration `id` claimed under `lease` to its end.
pub async fn execute_calibration(store: &Store, id: &str, lease: &Lease, cancel: &CancelFlag) -> CalibrationOutcome {
    let renewal = keep_lease(store, JobTable::Calibrations, id, lease, cancel);
    let outcome = calibrate_and_store(store, id, lease, cancel).await;
    renewal.abort();
    match outcome {
        Ok(Some((version, requeued_runs))) => CalibrationOutcome::Done { version, requeued_runs },
        Ok(None) => CalibrationOutcome::Stopped,
        Err(reason) => match store.fail_job(JobTable::Calibrations, id, &lease.worker, &reason).await {
            Ok(true) => CalibrationOutcome::Failed(reason),
            Ok(false) => CalibrationOutcome::Stopped,
            Err(e) => {
                tracing::error!(calibration = id, error = %e, "cannot mark the calibration failed");
                CalibrationOutcome::Failed(reason)
            }
        },
    }
}

/// `Some((version, requeued runs))` when done, `None` when stopped.
async fn calibrate_and_store(
    store: &Store,
    id: &str,
    lease: &Lease,
    cancel: &CancelFlag,
) -> Result<Option<(i64, u64)>, String> {
    let db = |e: crate::store::StoreError| e.to_string();
    let job: CalibrationJob = store
        .calibration_by_id(id)
        .await
        .map_err(db)?
        .ok_or("the calibration vanished")?;
    let (tenant, asset) = store
        .asset_by_id(&job.asset_id)
        .await
        .map_err(db)?
        .ok_or("the asset vanished")?;
    let mut duties = Vec::new();
    for duty_id in &job.duty_cycle_ids {
        let duty = store
            .duty_cycle(duty_id)
            .await
            .map_err(db)?
            .filter(|d| d.asset_id == asset.id)
            .ok_or_else(|| format!("duty cycle {duty_id} is not a duty cycle of asset {}", asset.id))?;
        duties.push(duty);
    }
    let (Some(first), Some(last)) = (
        duties.iter().map(|d| d.start_s).reduce(f64::min),
        duties.iter().map(|d| d.start_s).reduce(f64::max),
    ) else {
        return Err("no duty cycles to calibrate against".into());
    };
    let versions = asset_versions(store, &tenant, &asset)
        .await
        .map_err(|e| e.to_string())?;
    let base = version_for(&versions, last)
        .ok_or_else(|| format!("asset {} has no machine version", asset.id))?
        .clone();
    store
        .set_calibration_base(id, &lease.worker, base.version)
        .await
        .map_err(db)?;
    let description = MachineDescription::parse(&base.text, version_format(&base))
        .map_err(|e| format!("machine {} version {}: {e}", base.machine, base.version))?;

    let progress = Progress::default();
    let reporter = report_progress(store, JobTable::Calibrations, id, &lease.worker, &progress);
    let options = CalibrationOptions {
        parameters: job.parameters.clone(),
        max_iterations: usize::try_from(job.max_iterations).unwrap_or(15),
        cancel: Some(cancel.clone()),
        ..CalibrationOptions::default()
    };
    // the stress uncertainty is taken over the latest duty cycle
    duties.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
    let named: Vec<(String, _)> = duties.into_iter().map(|d| (d.id, d.duty)).collect();
    let fraction = progress.clone();
    let result = tokio::task::spawn_blocking(move || {
        let c = calibrate_observed(&description, &named, &options, &mut |p| fraction.set(p.fraction()))?;
        let latest = &named.last().expect("at least one duty cycle").1;
        let u = stress_scale_uncertainty(&c, latest).map_err(|source| CalibrationError::Run {
            duty: named.last().map_or_else(String::new, |n| n.0.clone()),
            source,
        })?;
        Ok::<_, CalibrationError>((c, u))
    })
    .await;
    reporter.abort();
    let (calibration, uncertainty) = match result {
        Ok(Ok(c)) => c,
        Ok(Err(CalibrationError::Cancelled)) => return Ok(None),
        Ok(Err(e)) => return Err(format!("calibration: {e}")),
        Err(join) => return Err(format!("the calibration stopped unexpectedly: {join}")),
    };
    let mut report = CalibrationReport::of(&calibration);
    report.stress_scale_uncertainty = uncertainty.iter().cloned().collect();
    let report = serde_json::to_value(report).map_err(|e| e.to_string())?;
    let text = calibration.description.to_text(Format::Toml);

    let mut tx = store.pool().begin().await.map_err(|e| e.to_string())?;
    if !renew_in(&mut tx, JobTable::Calibrations, id, lease).await.map_err(db)? {
        return Ok(None);
    }
    let version = add_machine_version_in(
        &mut tx,
        &asset.id,
        &NewMachineVersion {
            origin: VersionOrigin::Calibration,
            machine: &base.machine,
            calibration_id: Some(id),
            valid_from_s: Some(first),
            format: "toml",
            text: &text,
        },
    )
    .await
    .map_err(db)?;
    let requeued = requeue_runs_from_in(&mut tx, &asset.id, Some(first))
        .await
        .map_err(db)?;
    for (hot_spot, u) in &uncertainty {
        set_calibration_uncertainty_in(&mut tx, &asset.id, hot_spot, *u)
            .await
            .map_err(db)?;
    }
    if !finish_calibration_in(&mut tx, id, &lease.worker, &report, version)
        .await
        .map_err(db)?
    {
        return Ok(None);
    }
    tx.commit().await.map_err(|e| e.to_string())?;
    tracing::info!(calibration = id, asset = %asset.id, version, requeued, "calibration done");
    Ok(Some((version, requeued)))
}
