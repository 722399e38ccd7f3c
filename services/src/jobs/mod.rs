//! Jobs: every accepted duty cycle is a persisted run; a worker pool bounded
//! by the CPU count claims queued runs and simulates them on blocking
//! threads; fatigue per asset and hot spot is carried across duty cycles in
//! time order.

mod execute;
mod fatigue;
mod run_artifacts;
mod summary;
mod worker;

pub use execute::{RunLimits, RunOutcome, execute_run};
pub use fatigue::{
    Finished, HYSTERESIS_MPA, HotSpotLife, LIFE_WINDOW_HOURS, asset_life, count_and_finish, count_run_into_asset,
};
pub use run_artifacts::{RunArtifacts, RunIdentity, recording_bytes, sensor_series};
pub use summary::{HotSpotSummary, LiftSummary, PayloadSummary, RunSummary, SensorSummary};
pub use worker::{DEFAULT_LEASE, Jobs, Metrics, RUN_BUCKETS_S};
