//! Jobs: every accepted duty cycle is a persisted run, every calibration
//! asked for a persisted calibration job; a worker pool bounded by the CPU
//! count claims queued jobs and runs them on blocking threads; fatigue per
//! asset and hot spot is carried across duty cycles in time order.

mod accept;
mod calibration;
mod execute;
mod fatigue;
mod job_lease;
mod machine_version;
mod run_artifacts;
#[cfg(test)]
mod tests_count_lock;
#[cfg(test)]
pub(crate) mod tests_life;
#[cfg(test)]
mod tests_wall_time;
mod worker;

pub use accept::accept_upload;
pub use calibration::{CalibrationOutcome, execute_calibration};
pub use execute::{RunLimits, RunOutcome, execute_run};
pub use fatigue::{CountError, Finished, count_and_finish, count_run_into_asset, recount_asset_in};
pub use job_lease::{Progress, keep_lease, report_progress};
pub use run_artifacts::{RunArtifacts, RunIdentity, RunRecordingError, recording_bytes, sensor_series};
pub use worker::{DEFAULT_LEASE, Jobs, Metrics, RUN_BUCKETS_S};
