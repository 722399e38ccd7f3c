//! The view models of the dashboard pages: plain data, already in display
//! units (MPa, bar, mm, hours, damage as a fraction), serde-serializable so
//! the same values can be inspected as JSON. Pages are pure functions of
//! these structs; the data source (the store) fills them.

use serde::{Deserialize, Serialize};

use crate::domain::PayloadSummary;

/// The tenant whose dashboard is shown (the owner of the API key).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tenant {
    pub id: String,
    pub name: String,
}

/// State of a run, as the job queue reports it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    Queued,
    Running,
    Done,
    Failed,
}

impl RunStatus {
    /// The lower-case word shown on the page and used as CSS class.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Queued => "queued",
            RunStatus::Running => "running",
            RunStatus::Done => "done",
            RunStatus::Failed => "failed",
        }
    }
}

/// A link to a run with its state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunLink {
    pub run_id: String,
    pub status: RunStatus,
    /// When the run was accepted (RFC 3339).
    pub submitted_at: String,
}

/// The fleet page: every asset of the tenant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FleetView {
    pub tenant: Tenant,
    pub assets: Vec<FleetRow>,
}

/// One asset in the fleet table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FleetRow {
    pub asset_id: String,
    pub serial: String,
    pub machine: String,
    /// The hot spot with the least remaining life; `None` before the first run.
    pub worst_hot_spot: Option<String>,
    /// Accumulated damage of the worst hot spot (fraction, 1.0 = Miner sum 1).
    pub damage: Option<f64>,
    /// Allowed damage of the asset (fraction).
    pub allowed_damage: f64,
    /// Remaining life of the worst hot spot at the current usage.
    pub remaining_hours: Option<f64>,
    /// Expected end-of-life date of the worst hot spot (`YYYY-MM-DD`).
    pub end_of_life: Option<String>,
    /// The remaining life in calendar years at the asset's planned usage
    /// (infinite: no damage accrues).
    #[serde(default)]
    pub remaining_years: Option<f64>,
    pub last_run: Option<RunLink>,
}

/// The asset page: life per hot spot, damage history and the last run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AssetView {
    pub tenant: Tenant,
    pub asset_id: String,
    pub serial: String,
    pub machine: String,
    /// Commissioning date (`YYYY-MM-DD`).
    pub commissioned: String,
    pub usage_hours_per_day: f64,
    pub prior_damage: f64,
    pub allowed_damage: f64,
    pub hot_spots: Vec<HotSpotLife>,
    pub damage_history: Vec<DamageHistory>,
    pub last_run: Option<LastRunView>,
    /// Payload per lift over the asset's finished runs, in time order.
    #[serde(default)]
    pub lifts: Vec<LiftPoint>,
    /// The rated payload of the machine, kg (none without payloads).
    #[serde(default)]
    pub rated_payload_kg: Option<f64>,
    /// Sensors of the last finished run that the model does not follow
    /// (empty: it follows the machine to within the sensors' noise).
    #[serde(default)]
    pub unfollowed_sensors: Vec<String>,
    /// Hours seen against the hour meter, load spectrum and design working period.
    #[serde(default)]
    pub duty: Option<DutyView>,
    /// The day the figures are as of (`YYYY-MM-DD`, UTC).
    #[serde(default)]
    pub as_of: String,
    /// The asset's twin: machine versions, calibrations, fit per sensor.
    #[serde(default)]
    pub twin: TwinView,
}

/// The twin of an asset: which machine version it runs, how it was
/// calibrated over time (wear shows as a trend of the estimates), and how
/// well the model follows each sensor run by run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwinView {
    /// The version of the latest duty cycle's run, and where it came from
    /// (`file` or `calibration`).
    pub machine_version: Option<i64>,
    pub version_origin: Option<String>,
    pub versions: usize,
    /// The automatic recalibration: misfit ratio and duty cycles (none: off).
    pub recalibration: Option<(f64, i64)>,
    /// Oldest first.
    pub calibrations: Vec<CalibrationEntry>,
    /// Per sensor: RMS error over the noise in each finished run, in time order.
    pub sensor_fits: Vec<SensorFitHistory>,
}

/// One calibration of the asset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationEntry {
    pub id: String,
    /// `request` or `fit_degraded`.
    pub trigger: String,
    pub status: RunStatus,
    /// When it finished (else when it was asked for), Unix s.
    pub time_unix_s: f64,
    pub progress: f64,
    pub duty_cycles: usize,
    pub result_version: Option<i64>,
    pub reason: Option<String>,
    pub parameters: Vec<ParameterEstimate>,
    pub channels: Vec<ChannelFit>,
}

/// A calibrated parameter, in the unit of its field in the machine file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParameterEstimate {
    pub path: String,
    pub estimate: f64,
    pub standard_error: f64,
}

/// A channel's RMS error before and after a calibration, with its noise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelFit {
    pub channel: String,
    pub noise_sd: f64,
    pub rms_before: f64,
    pub rms_after: f64,
}

/// How well the model followed one sensor run by run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorFitHistory {
    pub sensor: String,
    /// `(duty cycle start, Unix s; RMS error / noise)`.
    pub points: Vec<(f64, f64)>,
}

/// Usage and duty classification of an asset (`GET /api/v1/assets/{id}/life`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DutyView {
    pub seen_hours: f64,
    pub declared_hours: Option<f64>,
    pub unseen_hours: f64,
    /// ISO 12482 4.2 method of the unseen duty and its f1.
    pub recording_method: String,
    pub f1: f64,
    /// ISO 4301-1 K_p and class of the lifts.
    pub spectrum_factor: Option<f64>,
    pub spectrum_class: Option<String>,
    /// Group of the declared design class and the share of its DWP used.
    pub design_group: Option<String>,
    pub working_period_used: Option<f64>,
}

/// The payload of one lift: when it was picked up (Unix s) and its mass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftPoint {
    pub time_unix_s: f64,
    pub mass_kg: f64,
    /// Standard error of an estimate, kg.
    pub standard_error_kg: Option<f64>,
    /// `estimated`, `load_cell` or `file`.
    pub source: String,
}

/// Fatigue life of one hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HotSpotLife {
    pub name: String,
    /// The S-N curve (detail category), e.g. `EC3 FAT 71`.
    pub curve: String,
    /// Damage counted so far, prior damage included (fraction): the closed
    /// cycles plus the open residue as half cycles, as `GET /api/v1/assets/{id}/life` reports it.
    pub damage: f64,
    /// The part of `damage` due to the open residue (it changes as later cycles close it).
    pub residue_damage: f64,
    pub remaining_hours: Option<f64>,
    pub end_of_life: Option<String>,
    /// The band, the mean life, the unseen hours' estimate and the class S.
    #[serde(default)]
    pub figures: LifeFigures,
}

/// What an engineer signs beside the design-curve life of a hot spot
/// (`GET /api/v1/assets/{id}/life`, docs/life.md).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LifeFigures {
    /// 95 % band of the damage from the stresses' uncertainty.
    pub damage_low: f64,
    pub damage_high: f64,
    /// 95 % band of the remaining hours (shorter, longer end).
    pub remaining_hours_low: Option<f64>,
    pub remaining_hours_high: Option<f64>,
    /// Remaining hours on the mean S-N curve (`None` for a user curve).
    pub mean_remaining_hours: Option<f64>,
    /// Part of the damage estimated for hours the telemetry did not see.
    pub damage_estimated: f64,
    /// EN 13001-3-1 class S of the history so far.
    pub stress_class: Option<String>,
    /// Relative standard uncertainty of the stress scale from the calibration (0: not set).
    pub calibration_stress_uncertainty: f64,
}

/// Cumulative damage of one hot spot after each run, in time order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamageHistory {
    pub hot_spot: String,
    pub points: Vec<DamagePoint>,
}

/// The cumulative damage (fraction) at a Unix time in seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamagePoint {
    pub time_unix_s: f64,
    pub damage: f64,
}

/// What the asset page shows of the asset's last finished run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LastRunView {
    pub run: RunLink,
    /// Hot-spot stress series (MPa), decimated with min/max per bucket.
    pub stress: Vec<DecimatedSeries>,
    /// Rainflow range histogram of the worst hot spot.
    pub rainflow: Option<RangeHistogram>,
    /// Measured vs model, one comparison per sensor (pressures in bar, strokes in mm).
    pub comparisons: Vec<SensorComparison>,
}

/// A time series after min/max decimation: per bucket its time, mean value
/// and the extremes, so peaks survive decimation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DecimatedSeries {
    pub name: String,
    pub unit: String,
    pub time_s: Vec<f64>,
    pub value: Vec<f64>,
    /// (min, max) per bucket; empty when the series was not decimated.
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

/// Rainflow cycle counts per stress-range bin of one hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RangeHistogram {
    pub hot_spot: String,
    pub unit: String,
    pub bins: Vec<RangeBin>,
}

/// `cycles` (half cycles count 0.5) with a range in `[lower, upper)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RangeBin {
    pub lower: f64,
    pub upper: f64,
    pub cycles: f64,
}

/// A measured channel beside the model's value of the same quantity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorComparison {
    pub sensor: String,
    /// `pressure` or `stroke` (the quantity's kind, for the axis title).
    pub quantity: String,
    pub unit: String,
    pub time_s: Vec<f64>,
    pub measured: Vec<f64>,
    pub model: Vec<f64>,
}

/// The run page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunView {
    pub tenant: Tenant,
    pub run: RunLink,
    pub asset_id: String,
    pub asset_serial: String,
    pub machine: String,
    /// Why the run failed, when it did.
    pub failure: Option<String>,
    /// Simulated fraction of the duty cycle, 0..=1.
    pub progress: f64,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    /// Simulated time of the duty cycle and wall time of the run.
    pub duty_cycle_s: Option<f64>,
    pub wall_time_s: Option<f64>,
    pub drive_modes: Vec<DriveModeRow>,
    pub fits: Vec<SensorFitRow>,
    pub hot_spots: Vec<HotSpotRunRow>,
    /// Payload per lift of the run.
    #[serde(default)]
    pub payloads: Vec<PayloadSummary>,
}

/// How one input of the machine was driven during the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriveModeRow {
    pub input: String,
    /// `valve`, `pressure`, `stroke`, `signal` or `scenario`.
    pub mode: String,
}

/// Model-vs-measured fit of one sensor over the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorFitRow {
    pub sensor: String,
    pub channel: String,
    pub unit: String,
    pub rms_error: f64,
    pub max_error: f64,
    pub samples: usize,
    /// The channel's noise estimated from its data, in `unit`.
    #[serde(default)]
    pub noise_sd: f64,
    /// The model follows the channel to within its noise.
    #[serde(default = "yes")]
    pub follows: bool,
}

fn yes() -> bool {
    true
}

/// The largest stress and the damage of one hot spot in the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HotSpotRunRow {
    pub name: String,
    pub max_stress_mpa: f64,
    pub min_stress_mpa: f64,
    /// Damage of the cycles this run closed (fraction).
    pub damage: f64,
}
