//! The service's domain, between the store and its users (jobs, API,
//! dashboard, alerts, twin): what a run's summary holds, how a hot spot's
//! stress is counted, an asset's remaining life, and the names of a run's
//! stored series. It reads the store and computes with `hydrotwin-core`;
//! it knows nothing of HTTP, pages or the job queue.

mod counting;
mod life;
mod rainflow;
pub mod series_names;
mod summary;
mod today;

pub use counting::{
    DAMAGE_SLOPE_STEP, HYSTERESIS_MPA, duty_cycle_damage_slope, reference_curve, run_stress_uncertainty,
};
pub use life::{
    AssetLife, HotSpotLife, LIFE_WINDOW_HOURS, LifeBand, LifeError, LoadSpectrumView, MeanLife, StressHistoryView,
    UsageView, WorkingPeriodView, asset_life, asset_life_report, design_class_of,
};
pub use rainflow::{cycles_of, range_histogram, range_top};
pub use summary::{HotSpotSummary, LiftSummary, PayloadSummary, RunSummary, SensorSummary, SummaryError};
pub use today::today;
