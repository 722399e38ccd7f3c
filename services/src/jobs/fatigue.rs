//! Fatigue of an asset's hot spots across duty cycles, in duty-cycle time
//! order: the saved counter state (with its rainflow residue) is resumed and
//! fed the next duty cycle's stress, so counting duty cycle by duty cycle
//! equals one count over the concatenated history. A duty cycle that starts
//! before the latest one counted is handled by recounting the asset's whole
//! history from the stored series.

use hydrotwin_core::fatigue::{
    CivilDate, DamageModel, FatigueAccumulator, UsageLog, UsagePeriod, catalogue, remaining_life,
};
use serde::Serialize;

use super::summary::RunSummary;
use sqlx::AnyConnection;

use crate::store::{
    Asset, DamagePoint, FatigueRow, Lease, Store, damage_history_in, done_runs_in_time_order_in, fatigue_rows_in,
    finish_run_in, lock_asset_fatigue_in, reset_fatigue_in, save_fatigue_in,
};

/// Rainflow hysteresis gate, MPa (0: every reversal counts).
pub const HYSTERESIS_MPA: f64 = 0.0;

/// Operating hours over which the damage rate for the remaining life is taken.
pub const LIFE_WINDOW_HOURS: f64 = 1000.0;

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
    count_run_into_asset(store, &mut tx, &asset.id, run).await?;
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
pub async fn count_run_into_asset(
    store: &Store,
    conn: &mut AnyConnection,
    asset: &str,
    run: &str,
) -> Result<(), String> {
    let runs = done_runs_in_time_order_in(conn, asset, Some(run))
        .await
        .map_err(fault)?;
    let Some(&(_, start_s, duration_s)) = runs.iter().find(|(id, _, _)| id == run) else {
        return Err(format!("run {run} is not a run of asset {asset}"));
    };
    let rows = fatigue_rows_in(conn, asset).await.map_err(fault)?;
    if rows.iter().all(|r| r.last_start_s < start_s) {
        return count_one(store, conn, asset, run, start_s, duration_s, rows).await;
    }
    // out of order: recount from the start of the asset's history
    reset_fatigue_in(conn, asset).await.map_err(fault)?;
    for (id, start, duration) in &runs {
        let rows = fatigue_rows_in(conn, asset).await.map_err(fault)?;
        count_one(store, conn, asset, id, *start, *duration, rows).await?;
    }
    Ok(())
}

/// Feeds one run's hot-spot series into the saved states.
async fn count_one(
    store: &Store,
    conn: &mut AnyConnection,
    asset: &str,
    run: &str,
    start_s: f64,
    duration_s: f64,
    rows: Vec<FatigueRow>,
) -> Result<(), String> {
    let summary = store
        .run_by_id(run)
        .await
        .map_err(fault)?
        .and_then(|r| r.summary)
        .ok_or_else(|| format!("run {run} has no summary"))?;
    let summary: RunSummary = serde_json::from_str(&summary).map_err(fault)?;
    for h in &summary.hot_spots {
        let stress = store
            .series(run, &format!("hs:{}", h.id))
            .await
            .map_err(fault)?
            .ok_or_else(|| format!("run {run} has no series of hot spot {}", h.id))?;
        let model = DamageModel::plain(catalogue::curve(&h.curve).map_err(fault)?);
        let saved = rows.iter().find(|r| r.hot_spot == h.id);
        let mut acc = match saved {
            Some(r) => FatigueAccumulator::resume(model, r.state.clone()),
            None => FatigueAccumulator::new(model, HYSTERESIS_MPA),
        }
        .map_err(|e| format!("hot spot {}: {e}", h.id))?;
        let before = saved.map_or(0.0, |r| r.damage);
        let mpa: Vec<f64> = stress.iter().map(|s| s * 1e-6).collect();
        acc.feed(&mpa).map_err(|e| format!("hot spot {}: {e}", h.id))?;
        let report = acc.report().map_err(|e| format!("hot spot {}: {e}", h.id))?;
        let row = FatigueRow {
            hot_spot: h.id.clone(),
            curve: h.curve.clone(),
            state: acc.state(),
            last_start_s: start_s,
            damage: report.damage(),
            cycles: report.cycles(),
        };
        let point = DamagePoint {
            hot_spot: h.id.clone(),
            run_id: run.to_string(),
            start_s,
            operating_hours: duration_s / 3600.0,
            damage_increment: report.damage() - before,
            damage: report.damage(),
        };
        save_fatigue_in(conn, asset, &row, &point).await.map_err(fault)?;
    }
    Ok(())
}

/// Life of one hot spot of an asset.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct HotSpotLife {
    pub hot_spot: String,
    pub curve: String,
    /// Miner damage: prior damage plus everything counted (closed cycles and residue).
    pub damage: f64,
    pub cycles: f64,
    pub allowed_damage: f64,
    pub remaining_damage: f64,
    /// Damage per operating hour over the last [`LIFE_WINDOW_HOURS`].
    pub damage_rate_per_hour: f64,
    /// `None` when no damage accrues.
    pub remaining_hours: Option<f64>,
    /// Expected end-of-life date (YYYY-MM-DD) at the asset's hours per day.
    pub end_of_life: Option<String>,
    /// Operating hours counted.
    pub operating_hours: f64,
}

/// The life of every counted hot spot of the asset, as of `today`.
pub async fn asset_life(store: &Store, asset: &Asset, today: CivilDate) -> Result<Vec<HotSpotLife>, String> {
    let rows = store.fatigue_rows(&asset.id).await.map_err(fault)?;
    let history = store.damage_history(&asset.id).await.map_err(fault)?;
    rows.iter()
        .map(|r| {
            let mut log = UsageLog::default();
            for p in history.iter().filter(|p| p.hot_spot == r.hot_spot) {
                log.push(UsagePeriod {
                    operating_hours: p.operating_hours,
                    damage: p.damage_increment.max(0.0),
                })
                .map_err(fault)?;
            }
            let operating_hours = log.periods.iter().map(|p| p.operating_hours).sum();
            let rate = log.damage_rate(LIFE_WINDOW_HOURS).map_err(fault)?.unwrap_or(0.0);
            let f = &asset.fields;
            let life = remaining_life(
                f.prior_damage + r.damage,
                f.allowed_damage,
                rate,
                f.hours_per_day,
                today,
            )
            .map_err(fault)?;
            Ok(HotSpotLife {
                hot_spot: r.hot_spot.clone(),
                curve: r.curve.clone(),
                damage: life.accumulated_damage,
                cycles: r.cycles,
                allowed_damage: life.allowed_damage,
                remaining_damage: life.remaining_damage,
                damage_rate_per_hour: life.damage_rate_per_hour,
                remaining_hours: life.remaining_hours,
                end_of_life: life.end_of_life.map(|d| d.to_string()),
                operating_hours,
            })
        })
        .collect()
}
