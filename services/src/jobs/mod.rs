//! Jobs: every accepted duty cycle is a persisted run; a worker pool bounded
//! by the CPU count claims queued runs and simulates them on blocking
//! threads; fatigue per asset and hot spot is carried across duty cycles in
//! time order.

mod accept;
mod execute;
mod fatigue;
mod job_lease;
mod life;
mod run_artifacts;
mod summary;
#[cfg(test)]
mod tests_count_lock;
#[cfg(test)]
pub(crate) mod tests_life;
#[cfg(test)]
mod tests_wall_time;
mod worker;

pub use accept::accept_upload;
pub use execute::{RunLimits, RunOutcome, execute_run};
pub use fatigue::{
    DAMAGE_SLOPE_STEP, Finished, HYSTERESIS_MPA, count_and_finish, count_run_into_asset, duty_cycle_damage_slope,
    recount_asset_in, reference_curve, run_stress_uncertainty,
};
pub use job_lease::{Progress, keep_lease, report_progress};
pub use life::{
    AssetLife, HotSpotLife, LIFE_WINDOW_HOURS, LifeBand, LoadSpectrumView, MeanLife, StressHistoryView, UsageView,
    WorkingPeriodView, asset_life, asset_life_report, design_class_of,
};
pub use run_artifacts::{RunArtifacts, RunIdentity, recording_bytes, sensor_series};
pub use summary::{HotSpotSummary, LiftSummary, PayloadSummary, RunSummary, SensorSummary};
pub use worker::{DEFAULT_LEASE, Jobs, Metrics, RUN_BUCKETS_S};
