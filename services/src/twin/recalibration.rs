//! Automatic recalibration: a run whose worst sensor misfit exceeds the
//! asset's policy queues a calibration over the asset's latest duty cycles,
//! once per duty cycle (a duty cycle a calibration has already been fitted
//! to, or failed on, never triggers another, so a misfit no calibration can
//! remove does not loop).

use hydrotwin_core::twin::calibration::MIN_SIGMA_SHARE;

use super::TwinError;
use crate::domain::RunSummary;
use crate::store::{Asset, CalibrationTrigger, NewCalibration, Store, StoreError};

/// Default threshold of the misfit ratio: an RMS error of twice the noise
/// (the fit the calibration is validated to reach, docs/validation.md).
pub const DEFAULT_FIT_RATIO: f64 = 2.0;

/// Levenberg-Marquardt iterations of an automatic calibration.
const MAX_ITERATIONS: i64 = 15;

/// A run's worst sensor misfit: the largest RMS error over the channel's
/// noise, the noise floored as the calibration floors a channel's weight
/// (`core::twin::calibration::MIN_SIGMA_SHARE` of its range); `None`
/// without sensor channels.
pub fn fit_ratio(summary: &RunSummary) -> Option<f64> {
    summary
        .sensors
        .iter()
        .filter(|s| s.samples > 0)
        .map(|s| {
            let floor = (MIN_SIGMA_SHARE * s.measured_range).max(f64::MIN_POSITIVE);
            s.rms_error / s.noise_sd.max(floor)
        })
        .reduce(f64::max)
}

/// Queues a calibration of `asset` when the run's fit is worse than its
/// policy allows and its duty cycle is among the latest ones the policy
/// calibrates over; returns the calibration's id.
pub async fn recalibrate_if_degraded(
    store: &Store,
    tenant: &str,
    asset: &Asset,
    run_id: &str,
    summary: &RunSummary,
) -> Result<Option<String>, TwinError> {
    let Some(policy) = store.recalibration_policy(&asset.id).await? else {
        return Ok(None);
    };
    if fit_ratio(summary).is_none_or(|r| r <= policy.fit_ratio) {
        return Ok(None);
    }
    let Some(run) = store.run_by_id(run_id).await? else {
        return Ok(None);
    };
    let tried = store
        .calibrations_of_asset(&asset.id)
        .await?
        .iter()
        .any(|c| c.duty_cycle_ids.contains(&run.duty_cycle_id));
    if tried {
        return Ok(None);
    }
    let duty_cycles = store.latest_duty_cycles(&asset.id, policy.duty_cycles).await?;
    if !duty_cycles.contains(&run.duty_cycle_id) {
        return Ok(None);
    }
    match store
        .queue_calibration(&NewCalibration {
            tenant,
            asset: &asset.id,
            trigger: CalibrationTrigger::FitDegraded,
            duty_cycle_ids: &duty_cycles,
            parameters: &policy.parameters,
            max_iterations: MAX_ITERATIONS,
        })
        .await
    {
        Ok(id) => {
            tracing::info!(asset = %asset.id, run = run_id, calibration = %id, "fit degraded: recalibration queued");
            Ok(Some(id))
        }
        // one is queued or running already
        Err(StoreError::Conflict(_)) => Ok(None),
        Err(e) => Err(e.into()),
    }
}
