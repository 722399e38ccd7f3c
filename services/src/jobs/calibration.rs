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
use super::machine_version::{VersionError, version_at};
use crate::store::{
    CalibrationJob, JobTable, Lease, NewMachineVersion, Store, StoreError, VersionOrigin, add_machine_version_in,
    finish_calibration_in, renew_in, requeue_runs_from_in, set_calibration_uncertainty_in,
};
use crate::twin::{CalibrationReport, version_format};

/// Why a calibration job failed; its text is the reason the job is marked
/// failed with.
#[derive(Debug, thiserror::Error)]
enum Failure {
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A transaction could not be begun or ended.
    #[error(transparent)]
    Database(#[from] sqlx::Error),
    /// The job or its asset was removed meanwhile.
    #[error("the {0} vanished")]
    Vanished(&'static str),
    #[error("duty cycle {duty} is not a duty cycle of asset {asset}")]
    NotOfAsset { duty: String, asset: String },
    #[error("no duty cycles to calibrate against")]
    NoDutyCycles,
    /// The machine version to calibrate from.
    #[error(transparent)]
    Version(#[from] VersionError),
    #[error("calibration: {0}")]
    Calibration(Box<CalibrationError>),
    /// The blocking task of the calibration panicked or was cancelled.
    #[error("the calibration stopped unexpectedly: {0}")]
    Stopped(tokio::task::JoinError),
    #[error(transparent)]
    Report(#[from] serde_json::Error),
}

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
        Err(failure) => match store
            .fail_job(JobTable::Calibrations, id, &lease.worker, &failure.to_string())
            .await
        {
            Ok(true) => CalibrationOutcome::Failed(failure.to_string()),
            Ok(false) => CalibrationOutcome::Stopped,
            Err(e) => {
                tracing::error!(calibration = id, error = %e, "cannot mark the calibration failed");
                CalibrationOutcome::Failed(failure.to_string())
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
) -> Result<Option<(i64, u64)>, Failure> {
    let job: CalibrationJob = store
        .calibration_by_id(id)
        .await?
        .ok_or(Failure::Vanished("calibration"))?;
    let (tenant, asset) = store
        .asset_by_id(&job.asset_id)
        .await?
        .ok_or(Failure::Vanished("asset"))?;
    let mut duties = Vec::new();
    for duty_id in &job.duty_cycle_ids {
        let duty = store
            .duty_cycle(duty_id)
            .await?
            .filter(|d| d.asset_id == asset.id)
            .ok_or_else(|| Failure::NotOfAsset {
                duty: duty_id.clone(),
                asset: asset.id.clone(),
            })?;
        duties.push(duty);
    }
    let (Some(first), Some(last)) = (
        duties.iter().map(|d| d.start_s).reduce(f64::min),
        duties.iter().map(|d| d.start_s).reduce(f64::max),
    ) else {
        return Err(Failure::NoDutyCycles);
    };
    let base = version_at(store, &tenant, &asset, last).await?;
    store.set_calibration_base(id, &lease.worker, base.version).await?;
    let description = MachineDescription::parse(&base.text, version_format(&base))
        .map_err(|source| VersionError::of(&base, source))?;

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
    let (calibration, uncertainty) = match result.map_err(Failure::Stopped)? {
        Ok(c) => c,
        Err(CalibrationError::Cancelled) => return Ok(None),
        Err(e) => return Err(Failure::Calibration(Box::new(e))),
    };
    let mut report = CalibrationReport::of(&calibration);
    report.stress_scale_uncertainty = uncertainty.iter().cloned().collect();
    let report = serde_json::to_value(report)?;
    let text = calibration.description.to_text(Format::Toml);

    let mut tx = store.pool().begin().await?;
    if !renew_in(&mut tx, JobTable::Calibrations, id, lease).await? {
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
    .await?;
    let requeued = requeue_runs_from_in(&mut tx, &asset.id, Some(first)).await?;
    for (hot_spot, u) in &uncertainty {
        set_calibration_uncertainty_in(&mut tx, &asset.id, hot_spot, *u).await?;
    }
    if !finish_calibration_in(&mut tx, id, &lease.worker, &report, version).await? {
        return Ok(None);
    }
    tx.commit().await?;
    tracing::info!(calibration = id, asset = %asset.id, version, requeued, "calibration done");
    Ok(Some((version, requeued)))
}
