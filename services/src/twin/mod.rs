//! The twin of each asset: the versions of its machine description (the
//! file it names, then each calibration's estimates), the report of a
//! calibration over chosen duty cycles (its job runs in `jobs::calibration`),
//! and the automatic recalibration when a run's sensor fit degrades. A new version valid for duty cycles already simulated
//! queues their runs again, and their fatigue is recounted as for
//! duty cycles that arrive out of order (`jobs::fatigue`). See
//! docs/calibration.md, "The service's twin".

mod calibration_report;
mod recalibration;
#[cfg(test)]
mod tests;
mod versions;

pub use calibration_report::{CalibrationReport, ChannelFitReport, LiftReport, ParameterReport};
pub use recalibration::{DEFAULT_FIT_RATIO, fit_ratio, recalibrate_if_degraded};
pub use versions::{TwinError, asset_versions, follow_machine_file, version_format};
