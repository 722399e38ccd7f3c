//! The remaining life of an asset as an engineer signs it (docs/life.md):
//! per hot spot the characteristic life (design curve), the mean life (the
//! curve's mean, `core::fatigue::scatter`), the band from the stresses'
//! uncertainty (`core::fatigue::band`), the damage of operating hours the
//! telemetry did not see (`core::fatigue::coverage`, ISO 12482 f1) and the
//! stress history class (EN 13001-3-1); per asset the load spectrum of its
//! lifts (ISO 4301-1) and the design working period used (ISO 12482).

use hydrotwin_core::fatigue::band::{DamageShare, Z_95, damage_band};
use hydrotwin_core::fatigue::coverage::{Coverage, RecordingMethod};
use hydrotwin_core::fatigue::design_working_period::{DesignClass, DutyPeriod, UtilizationClass, working_period_use};
use hydrotwin_core::fatigue::load_spectrum::{LoadSpectrum, load_spectrum};
use hydrotwin_core::fatigue::scatter::Scatter;
use hydrotwin_core::fatigue::stress_history::stress_history;
use hydrotwin_core::fatigue::{
    CivilDate, DamageModel, FatigueAccumulator, FatigueError, RemainingLife, UsageLog, UsagePeriod, catalogue,
    remaining_life,
};
use hydrotwin_core::machine::{MachineDescription, MachineError};
use serde::Serialize;

use super::counting::reference_curve;
use super::summary::RunSummary;
use crate::machine_source::resolve_machine;
use crate::store::{Asset, DamagePoint, FatigueRow, HourMeterReading, Store, StoreError, done_runs_in_time_order_in};

/// Operating hours over which the damage rate for the remaining life is taken.
pub const LIFE_WINDOW_HOURS: f64 = 1000.0;

/// Why an asset's life could not be reckoned.
#[derive(Debug, thiserror::Error)]
pub enum LifeError {
    /// The store could not be read.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A figure is out of its domain (a curve, a band, a spectrum).
    #[error(transparent)]
    Fatigue(#[from] FatigueError),
    /// The asset's machine file does not parse.
    #[error(transparent)]
    Machine(#[from] MachineError),
    /// A stored run summary is not one this service writes.
    #[error(transparent)]
    Summary(#[from] serde_json::Error),
    /// The asset names a recording method this service does not know.
    #[error("recording method {0} is not known")]
    UnknownRecordingMethod(String),
}

/// The 95 % band of a hot spot's life from the uncertainty of its stresses.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct LifeBand {
    /// Standard deviation of ln D: payload estimates and calibration, propagated linearly.
    pub sd_ln_damage: f64,
    /// Relative standard uncertainty of the stress scale from the calibrated parameters (an input, 0 until set).
    pub calibration_stress_uncertainty: f64,
    pub damage_low: f64,
    pub damage_high: f64,
    /// Remaining hours at the high damage and rate (the shorter end).
    pub remaining_hours_low: Option<f64>,
    /// Remaining hours at the low damage and rate (the longer end).
    pub remaining_hours_high: Option<f64>,
    pub end_of_life_low: Option<String>,
    pub end_of_life_high: Option<String>,
}

/// The life on the mean S-N curve (50 % survival).
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct MeanLife {
    /// N_mean / N_design = 10^(k s).
    pub life_factor: f64,
    pub damage: f64,
    pub remaining_hours: Option<f64>,
    pub end_of_life: Option<String>,
    /// The catalogue's statement of the scatter of log N.
    pub source: String,
}

/// EN 13001-3-1 stress history parameter and class of a hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct StressHistoryView {
    /// Slope m of the detail (the curve's first slope).
    pub slope: f64,
    pub max_range_mpa: f64,
    /// Cycles counted (seen).
    pub cycles: f64,
    /// k_m of the seen history.
    pub spectrum_factor: f64,
    /// s_m of the seen history.
    pub parameter_seen: f64,
    /// s_m with the unseen hours at the seen rate (f1 applied).
    pub parameter: f64,
    /// Class S of `parameter` (EN 13001-1).
    pub class: String,
}

/// Life of one hot spot of an asset.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct HotSpotLife {
    pub hot_spot: String,
    pub curve: String,
    /// Miner damage on the design curve: prior damage, damage counted from
    /// telemetry and the estimate for unseen hours.
    pub damage: f64,
    /// Damage counted from telemetry (closed cycles and residue).
    pub damage_seen: f64,
    /// Estimated damage of operating hours the telemetry did not see (f1 applied).
    pub damage_estimated: f64,
    pub cycles: f64,
    pub allowed_damage: f64,
    pub remaining_damage: f64,
    /// Damage per operating hour over the last [`LIFE_WINDOW_HOURS`] seen.
    pub damage_rate_per_hour: f64,
    /// `None` when no damage accrues.
    pub remaining_hours: Option<f64>,
    /// Expected end-of-life date (YYYY-MM-DD) at the asset's hours per day.
    pub end_of_life: Option<String>,
    /// Operating hours counted.
    pub operating_hours: f64,
    pub band: LifeBand,
    /// `None` for a user curve (no stated scatter).
    pub mean: Option<MeanLife>,
    /// `None` for a state counted before the reference count was kept.
    pub stress_history: Option<StressHistoryView>,
}

/// Hours seen by telemetry against the hour meter.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct UsageView {
    pub seen_hours: f64,
    /// Latest hour-meter reading minus the first (`None` with fewer than two readings).
    pub declared_hours: Option<f64>,
    pub unseen_hours: f64,
    /// seen / declared.
    pub coverage: Option<f64>,
    /// ISO 12482 4.2 method of the unseen duty.
    pub recording_method: String,
    /// Set for the asset (else chosen by coverage).
    pub recording_method_declared: bool,
    /// ISO 12482 Table 1 factor on the estimated duty.
    pub f1: f64,
    pub hour_meter_readings: Vec<HourMeterReading>,
}

/// Load spectrum of the asset's lifts (ISO 4301-1).
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct LoadSpectrumView {
    /// Lifts in the run summaries.
    pub working_cycles_seen: f64,
    /// Lifts of the unseen hours at the seen rate.
    pub working_cycles_estimated: f64,
    /// K_p of the seen lifts.
    pub spectrum_factor: f64,
    /// Q1 .. Q4 (`None` above 1: lifts above the rated load).
    pub class: Option<String>,
    /// Class of utilization of the working cycles so far.
    pub utilization_so_far: String,
}

/// The design working period used (ISO 12482 clause 5).
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct WorkingPeriodView {
    pub design_utilization: String,
    pub design_load_spectrum: String,
    pub group: String,
    /// S_design, rated-load working cycles.
    pub design_duty: f64,
    /// S, rated-load working cycles (estimated hours with f1).
    pub used_duty: f64,
    pub used_share: f64,
    /// Operating hours to the end of the DWP at the seen duty per hour.
    pub remaining_hours: Option<f64>,
}

/// Everything about an asset's life.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct AssetLife {
    pub hot_spots: Vec<HotSpotLife>,
    pub usage: UsageView,
    /// `None` without lifts.
    pub load_spectrum: Option<LoadSpectrumView>,
    /// `None` without a design class in the machine file or without lifts.
    pub working_period: Option<WorkingPeriodView>,
}

/// The design class of the machine `machine` of `tenant`, if its file declares one.
pub async fn design_class_of(store: &Store, tenant: &str, machine: &str) -> Result<Option<DesignClass>, LifeError> {
    let Some(text) = resolve_machine(store, tenant, machine).await? else {
        return Ok(None);
    };
    let description = MachineDescription::parse(&text.text, text.format)?;
    Ok(description.design_class)
}

/// Declared operating hours: the latest reading minus the first.
fn declared_hours(readings: &[HourMeterReading]) -> Option<f64> {
    match (readings.first(), readings.last()) {
        (Some(first), Some(last)) if readings.len() > 1 => Some((last.hours - first.hours).max(0.0)),
        _ => None,
    }
}

fn date(life: &RemainingLife) -> Option<String> {
    life.end_of_life.map(|d| d.to_string())
}

/// The life of every counted hot spot of the asset, as of `today`.
pub async fn asset_life(store: &Store, asset: &Asset, today: CivilDate) -> Result<Vec<HotSpotLife>, LifeError> {
    Ok(asset_life_report(store, asset, None, today).await?.hot_spots)
}

/// The whole life report of an asset (`design`: its machine's design class).
pub async fn asset_life_report(
    store: &Store,
    asset: &Asset,
    design: Option<DesignClass>,
    today: CivilDate,
) -> Result<AssetLife, LifeError> {
    let rows = store.fatigue_rows(&asset.id).await?;
    let history = store.damage_history(&asset.id).await?;
    let readings = store.hour_meter_readings(&asset.id).await?;
    let calibration = store.calibration_uncertainties(&asset.id).await?;
    let method = asset
        .fields
        .recording_method
        .as_deref()
        .map(|m| RecordingMethod::parse(m).ok_or_else(|| LifeError::UnknownRecordingMethod(m.to_string())))
        .transpose()?;
    // seen hours: every counted duty cycle once (the hot spots share them)
    let mut runs_seen: Vec<(&str, f64)> = history.iter().map(|p| (p.run_id.as_str(), p.operating_hours)).collect();
    runs_seen.sort_by(|a, b| a.0.cmp(b.0));
    runs_seen.dedup_by(|a, b| a.0 == b.0);
    let seen_hours: f64 = runs_seen.iter().map(|r| r.1).sum();
    let coverage = Coverage::new(seen_hours, declared_hours(&readings), method)?;
    let mut hot_spots = Vec::with_capacity(rows.len());
    for r in &rows {
        let points: Vec<&DamagePoint> = history.iter().filter(|p| p.hot_spot == r.hot_spot).collect();
        let u_cal = calibration
            .iter()
            .find(|(h, _)| *h == r.hot_spot)
            .map_or(0.0, |(_, sd)| *sd);
        hot_spots.push(hot_spot_life(asset, r, &points, &coverage, u_cal, today)?);
    }
    let (load_spectrum, working_period) = duty(store, asset, &coverage, design).await?;
    Ok(AssetLife {
        hot_spots,
        usage: UsageView {
            seen_hours,
            declared_hours: coverage.declared_hours,
            unseen_hours: coverage.unseen_hours,
            coverage: coverage.coverage,
            recording_method: coverage.method.name().to_string(),
            recording_method_declared: coverage.method_declared,
            f1: coverage.f1,
            hour_meter_readings: readings,
        },
        load_spectrum,
        working_period,
    })
}

fn hot_spot_life(
    asset: &Asset,
    r: &FatigueRow,
    points: &[&DamagePoint],
    coverage: &Coverage,
    calibration_uncertainty: f64,
    today: CivilDate,
) -> Result<HotSpotLife, LifeError> {
    let f = &asset.fields;
    let curve = catalogue::curve(&r.curve)?;
    let mut log = UsageLog::default();
    let mut shares = Vec::with_capacity(points.len());
    for p in points {
        let damage = p.damage_increment.max(0.0);
        log.push(UsagePeriod {
            operating_hours: p.operating_hours,
            damage,
        })?;
        shares.push(DamageShare {
            damage,
            damage_slope: p.damage_slope.unwrap_or(curve.first_slope()),
            stress_uncertainty: p.stress_uncertainty.unwrap_or(0.0),
        });
    }
    let operating_hours = log.periods.iter().map(|p| p.operating_hours).sum();
    let rate = log.damage_rate(LIFE_WINDOW_HOURS)?.unwrap_or(0.0);
    let estimated = coverage.unseen_damage(r.damage)?;
    let variable = r.damage + estimated;
    let total = f.prior_damage + variable;
    let life_at = |damage: f64, rate: f64| remaining_life(damage, f.allowed_damage, rate, f.hours_per_day, today);
    let life = life_at(total, rate)?;
    let band = damage_band(&shares, calibration_uncertainty, Z_95)?;
    let (down, up) = ((-Z_95 * band.sd_ln_damage).exp(), (Z_95 * band.sd_ln_damage).exp());
    let short = life_at(f.prior_damage + variable * up, rate * up)?;
    let long = life_at(f.prior_damage + variable * down, rate * down)?;
    let mean = match Scatter::of_curve(&r.curve) {
        Some(scatter) => {
            let factor = scatter.mean_life_factor();
            let m = life_at(total / factor, rate / factor)?;
            Some(MeanLife {
                life_factor: factor,
                damage: m.accumulated_damage,
                remaining_hours: m.remaining_hours,
                end_of_life: date(&m),
                source: scatter.source.to_string(),
            })
        }
        None => None,
    };
    let stress_history = match (&r.reference_state, r.max_stress_mpa, r.min_stress_mpa) {
        (Some(state), Some(max), Some(min)) => {
            let reference = DamageModel::plain(reference_curve(&curve)?);
            let report = FatigueAccumulator::resume(reference, state.clone()).and_then(|a| a.report())?;
            let seen = stress_history(report.damage(), report.cycles(), max - min, curve.first_slope())?;
            let scale = if r.damage > 0.0 { variable / r.damage } else { 1.0 };
            let with_unseen = stress_history(
                report.damage() * scale,
                report.cycles() * scale,
                max - min,
                curve.first_slope(),
            )?;
            Some(StressHistoryView {
                slope: seen.slope,
                max_range_mpa: seen.max_range_mpa,
                cycles: seen.cycles,
                spectrum_factor: seen.spectrum_factor,
                parameter_seen: seen.parameter,
                parameter: with_unseen.parameter,
                class: with_unseen.class,
            })
        }
        _ => None,
    };
    Ok(HotSpotLife {
        hot_spot: r.hot_spot.clone(),
        curve: r.curve.clone(),
        damage: life.accumulated_damage,
        damage_seen: r.damage,
        damage_estimated: estimated,
        cycles: r.cycles,
        allowed_damage: life.allowed_damage,
        remaining_damage: life.remaining_damage,
        damage_rate_per_hour: life.damage_rate_per_hour,
        remaining_hours: life.remaining_hours,
        end_of_life: date(&life),
        operating_hours,
        band: LifeBand {
            sd_ln_damage: band.sd_ln_damage,
            calibration_stress_uncertainty: calibration_uncertainty,
            damage_low: f.prior_damage + variable * down,
            damage_high: f.prior_damage + variable * up,
            remaining_hours_low: short.remaining_hours,
            remaining_hours_high: long.remaining_hours,
            end_of_life_low: date(&short),
            end_of_life_high: date(&long),
        },
        mean,
        stress_history,
    })
}

/// Load spectrum and design working period from the lifts of the asset's runs.
async fn duty(
    store: &Store,
    asset: &Asset,
    coverage: &Coverage,
    design: Option<DesignClass>,
) -> Result<(Option<LoadSpectrumView>, Option<WorkingPeriodView>), LifeError> {
    let runs = {
        let mut conn = store.pool().acquire().await.map_err(StoreError::from)?;
        done_runs_in_time_order_in(&mut conn, &asset.id, None).await?
    };
    // each lift relative to its payload's rated mass
    let mut relative = Vec::new();
    for (id, _, _) in &runs {
        let Some(text) = store.run_by_id(id).await?.and_then(|r| r.summary) else {
            continue;
        };
        let summary: RunSummary = serde_json::from_str(&text)?;
        for p in summary.payloads.iter().filter(|p| p.rated_mass_kg > 0.0) {
            relative.extend(p.lifts.iter().map(|l| l.mass_kg / p.rated_mass_kg));
        }
    }
    if relative.is_empty() {
        return Ok((None, None));
    }
    let spectrum: LoadSpectrum = load_spectrum(&relative, 1.0)?;
    let estimated_cycles = if coverage.seen_hours > 0.0 {
        spectrum.working_cycles * coverage.unseen_hours / coverage.seen_hours
    } else {
        0.0
    };
    let view = LoadSpectrumView {
        working_cycles_seen: spectrum.working_cycles,
        working_cycles_estimated: estimated_cycles,
        spectrum_factor: spectrum.factor,
        class: spectrum.class.map(|c| format!("{c:?}")),
        utilization_so_far: format!("{:?}", UtilizationClass::of(spectrum.working_cycles + estimated_cycles)),
    };
    let Some(design) = design else {
        return Ok((Some(view), None));
    };
    let periods = [
        DutyPeriod {
            working_cycles: spectrum.working_cycles,
            spectrum_factor: spectrum.factor,
            f1: 1.0,
        },
        DutyPeriod {
            working_cycles: estimated_cycles,
            spectrum_factor: spectrum.factor,
            f1: coverage.f1,
        },
    ];
    let used = working_period_use(&design, &periods)?;
    let per_hour = if coverage.seen_hours > 0.0 {
        spectrum.equivalent_rated_cycles / coverage.seen_hours
    } else {
        0.0
    };
    Ok((
        Some(view),
        Some(WorkingPeriodView {
            design_utilization: format!("{:?}", design.utilization),
            design_load_spectrum: format!("{:?}", design.load_spectrum),
            group: used.group,
            design_duty: used.design_duty,
            used_duty: used.used_duty,
            used_share: used.used_share,
            remaining_hours: (per_hour > 0.0).then(|| (used.design_duty - used.used_duty).max(0.0) / per_hour),
        }),
    ))
}
