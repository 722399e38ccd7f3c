//! Fatigue of an asset's hot spots across duty cycles, in duty-cycle time
//! order: the saved counter state (with its rainflow residue) is resumed and
//! fed the next duty cycle's stress, so counting duty cycle by duty cycle
//! equals one count over the concatenated history. A duty cycle that starts
//! before the latest one counted is handled by recounting the asset's whole
//! history from the stored series.

use hydrotwin_core::fatigue::band::{damage_slope, payload_stress_uncertainty};
use hydrotwin_core::fatigue::{
    DamageModel, FatigueAccumulator, FatigueError, MeanStress, SnCurve, SnSegment, catalogue,
};

use super::summary::RunSummary;
use sqlx::AnyConnection;

use crate::store::{
    Asset, DamagePoint, FatigueRow, Lease, Store, damage_history_in, done_runs_in_time_order_in, fatigue_rows_in,
    finish_run_in, lock_asset_fatigue_in, reset_fatigue_in, run_summary_in, save_fatigue_in, series_in,
};

/// Rainflow hysteresis gate, MPa (0: every reversal counts).
pub const HYSTERESIS_MPA: f64 = 0.0;

fn fault(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Whether a run was finished by this worker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finished {
    /// Counted into its asset and marked done, in one transaction.
    Done,
    /// The worker's lease on the run had expired (another worker holds it or
    /// has finished it): nothing was counted or changed.
    LeaseLost,
}

/// Counts the run `run` (its series stored, its summary saved) into its
/// asset's fatigue and marks it done with `summary` (each hot spot's asset
/// damage filled in), all in one transaction that holds the asset's fatigue
/// lock (`lock_asset_fatigue_in`), so counts of one asset never overlap, across
/// replicas too, and a run is counted exactly once: the transaction commits
/// only while `lease` still holds the run.
pub async fn count_and_finish(
    store: &Store,
    asset: &Asset,
    run: &str,
    lease: &Lease,
    summary: &mut RunSummary,
) -> Result<Finished, String> {
    let mut tx = store.pool().begin().await.map_err(fault)?;
    lock_asset_fatigue_in(&mut tx, &asset.id, &lease.worker, run)
        .await
        .map_err(fault)?;
    count_run_into_asset(&mut tx, &asset.id, run).await?;
    let rows = fatigue_rows_in(&mut tx, &asset.id).await.map_err(fault)?;
    let history = damage_history_in(&mut tx, &asset.id).await.map_err(fault)?;
    for h in &mut summary.hot_spots {
        h.asset_damage = history
            .iter()
            .find(|p| p.run_id == run && p.hot_spot == h.id)
            .map(|p| p.damage + asset.fields.prior_damage)
            .or_else(|| rows.iter().find(|r| r.hot_spot == h.id).map(|r| r.damage));
    }
    let text = serde_json::to_string(&summary).map_err(fault)?;
    if !finish_run_in(&mut tx, run, &lease.worker, &text).await.map_err(fault)? {
        tx.rollback().await.map_err(fault)?;
        return Ok(Finished::LeaseLost);
    }
    tx.commit().await.map_err(fault)?;
    Ok(Finished::Done)
}

/// Counts the run `run` into its asset's fatigue inside `conn`'s
/// transaction: in time order after everything counted so far, or, when it
/// starts before the latest duty cycle counted, by recounting the asset's
/// finished runs and this one from the start.
pub async fn count_run_into_asset(conn: &mut AnyConnection, asset: &str, run: &str) -> Result<(), String> {
    let runs = done_runs_in_time_order_in(conn, asset, Some(run))
        .await
        .map_err(fault)?;
    let Some(&(_, start_s, duration_s)) = runs.iter().find(|(id, _, _)| id == run) else {
        return Err(format!("run {run} is not a run of asset {asset}"));
    };
    let rows = fatigue_rows_in(conn, asset).await.map_err(fault)?;
    if rows.iter().all(|r| r.last_start_s < start_s) {
        return count_one(conn, asset, run, start_s, duration_s, rows).await;
    }
    // out of order: recount from the start of the asset's history
    recount_runs_in(conn, asset, &runs).await
}

/// Recounts an asset's fatigue from the start of its history over its
/// finished runs in duty-cycle time order, inside `conn`'s transaction
/// (after duty cycles were removed from its timeline).
pub async fn recount_asset_in(conn: &mut AnyConnection, asset: &str) -> Result<(), String> {
    let runs = done_runs_in_time_order_in(conn, asset, None).await.map_err(fault)?;
    recount_runs_in(conn, asset, &runs).await
}

/// Forgets the asset's fatigue and counts `runs` (`(id, start s,
/// duration s)`, in time order) into it from the start.
async fn recount_runs_in(conn: &mut AnyConnection, asset: &str, runs: &[(String, f64, f64)]) -> Result<(), String> {
    reset_fatigue_in(conn, asset).await.map_err(fault)?;
    for (id, start, duration) in runs {
        let rows = fatigue_rows_in(conn, asset).await.map_err(fault)?;
        count_one(conn, asset, id, *start, *duration, rows).await?;
    }
    Ok(())
}

/// Relative step of the stress scale at which the damage slope of a duty
/// cycle is taken (central difference, `core::fatigue::band::damage_slope`).
pub const DAMAGE_SLOPE_STEP: f64 = 0.02;

/// The one-slope reference line N = dS^-m (log10 a = 0) of `curve`'s first
/// slope m: its Miner damage is sum n dS^m, the sum behind EN 13001-3-1's s_m.
pub fn reference_curve(curve: &SnCurve) -> Result<SnCurve, String> {
    let m = curve.first_slope();
    SnCurve::from_segments(
        &format!("reference:m={m}"),
        vec![SnSegment {
            slope: m,
            log10_a: 0.0,
            end_cycles: f64::INFINITY,
        }],
        None,
    )
    .map_err(fault)
}

/// Damage of `mpa` counted alone on `curve` with every range scaled by `scale`.
fn damage_at_scale(curve: &SnCurve, mpa: &[f64], scale: f64) -> Result<f64, FatigueError> {
    let model = DamageModel::new(curve.clone(), scale, 1.0, None, MeanStress::None)?;
    let mut acc = FatigueAccumulator::new(model, HYSTERESIS_MPA)?;
    acc.feed(mpa)?;
    Ok(acc.report()?.damage())
}

/// The damage slope d ln D / d ln S of a duty cycle's stress `mpa` on
/// `curve` (counted alone); a history whose damaging cycles all sit just
/// above a cut-off takes the curve's steepest slope.
pub fn duty_cycle_damage_slope(curve: &SnCurve, mpa: &[f64]) -> Result<Option<f64>, FatigueError> {
    let h = DAMAGE_SLOPE_STEP;
    let slope = damage_slope(
        damage_at_scale(curve, mpa, 1.0 / (1.0 + h))?,
        damage_at_scale(curve, mpa, 1.0 + h)?,
        h,
    )?;
    let steepest = curve.segments.iter().map(|s| s.slope).fold(0.0, f64::max);
    Ok(slope.map(|m| if m.is_finite() { m } else { steepest }))
}

/// Relative standard uncertainty of a run's stress scale from its payloads:
/// the largest over its estimated payloads of
/// `core::fatigue::band::payload_stress_uncertainty`; 0 for payloads from a
/// load cell or the machine file (no estimation error), `None` without a slope.
pub fn run_stress_uncertainty(summary: &RunSummary, slope: Option<f64>) -> Result<Option<f64>, FatigueError> {
    let Some(slope) = slope else { return Ok(None) };
    let mut u: f64 = 0.0;
    for p in summary.payloads.iter().filter(|p| p.source == "estimated") {
        let lifts: Vec<(f64, f64)> = p
            .lifts
            .iter()
            .map(|l| (l.mass_kg, l.standard_error_kg.unwrap_or(0.0)))
            .collect();
        u = u.max(payload_stress_uncertainty(&lifts, slope)?);
    }
    Ok(Some(u))
}

/// Feeds one run's hot-spot series into the saved states; the counting
/// itself runs on a blocking thread (a long series takes a while).
async fn count_one(
    conn: &mut AnyConnection,
    asset: &str,
    run: &str,
    start_s: f64,
    duration_s: f64,
    rows: Vec<FatigueRow>,
) -> Result<(), String> {
    let summary = run_summary_in(conn, run)
        .await
        .map_err(fault)?
        .ok_or_else(|| format!("run {run} has no summary"))?;
    let summary: RunSummary = serde_json::from_str(&summary).map_err(fault)?;
    for h in &summary.hot_spots {
        let stress = series_in(conn, run, &format!("hs:{}", h.id))
            .await
            .map_err(fault)?
            .ok_or_else(|| format!("run {run} has no series of hot spot {}", h.id))?;
        let saved = rows.iter().find(|r| r.hot_spot == h.id).cloned();
        let (hot_spot, curve, run_id) = (h.id.clone(), h.curve.clone(), run.to_string());
        let summary = summary.clone();
        let (row, point) = tokio::task::spawn_blocking(move || {
            count_hot_spot(
                &hot_spot,
                &curve,
                &run_id,
                start_s,
                duration_s,
                &stress,
                saved.as_ref(),
                &summary,
            )
        })
        .await
        .map_err(|join| format!("counting hot spot {} stopped unexpectedly: {join}", h.id))??;
        save_fatigue_in(conn, asset, &row, &point).await.map_err(fault)?;
    }
    Ok(())
}

/// One hot spot's stress `stress` (Pa) of run `run` counted after its
/// `saved` state: the new state and the run's damage point.
fn count_hot_spot(
    hot_spot: &str,
    curve_name: &str,
    run: &str,
    start_s: f64,
    duration_s: f64,
    stress: &[f64],
    saved: Option<&FatigueRow>,
    summary: &RunSummary,
) -> Result<(FatigueRow, DamagePoint), String> {
    let hot = |e: FatigueError| format!("hot spot {hot_spot}: {e}");
    let curve = catalogue::curve(curve_name).map_err(fault)?;
    let reference = reference_curve(&curve)?;
    let model = DamageModel::plain(curve.clone());
    let mut acc = match saved {
        Some(r) => FatigueAccumulator::resume(model, r.state.clone()),
        None => FatigueAccumulator::new(model, HYSTERESIS_MPA),
    }
    .map_err(hot)?;
    let mut reference_acc = match saved {
        None => Some(FatigueAccumulator::new(DamageModel::plain(reference.clone()), HYSTERESIS_MPA).map_err(hot)?),
        Some(r) => r
            .reference_state
            .clone()
            .map(|state| FatigueAccumulator::resume(DamageModel::plain(reference.clone()), state))
            .transpose()
            .map_err(hot)?,
    };
    let before = saved.map_or(0.0, |r| r.damage);
    let mpa: Vec<f64> = stress.iter().map(|s| s * 1e-6).collect();
    acc.feed(&mpa).map_err(hot)?;
    if let Some(r) = reference_acc.as_mut() {
        r.feed(&mpa).map_err(hot)?;
    }
    let report = acc.report().map_err(hot)?;
    let extreme = |saved: Option<f64>, fold: fn(f64, f64) -> f64, start: f64| {
        let here = mpa.iter().copied().fold(start, fold);
        Some(saved.map_or(here, |s| fold(s, here)))
    };
    let slope = duty_cycle_damage_slope(&curve, &mpa).map_err(hot)?;
    let row = FatigueRow {
        hot_spot: hot_spot.to_string(),
        curve: curve_name.to_string(),
        state: acc.state(),
        last_start_s: start_s,
        damage: report.damage(),
        cycles: report.cycles(),
        reference_state: reference_acc.map(|r| r.state()),
        max_stress_mpa: extreme(saved.and_then(|r| r.max_stress_mpa), f64::max, f64::NEG_INFINITY),
        min_stress_mpa: extreme(saved.and_then(|r| r.min_stress_mpa), f64::min, f64::INFINITY),
    };
    let point = DamagePoint {
        hot_spot: hot_spot.to_string(),
        run_id: run.to_string(),
        start_s,
        operating_hours: duration_s / 3600.0,
        damage_increment: report.damage() - before,
        damage: report.damage(),
        damage_slope: slope,
        stress_uncertainty: run_stress_uncertainty(summary, slope).map_err(hot)?,
    };
    Ok((row, point))
}
