//! One run: the machine over the stored duty cycle (`twin::run`) on a
//! blocking thread, its series, sensor series, recording and summary
//! stored, its fatigue counted.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use hydrotwin_core::twin::{self, RunOptions, RunOutput};

use super::fatigue::count_run_into_asset;
use super::run_artifacts::RunArtifacts;
use super::summary::RunSummary;
use crate::machine_source::resolve_machine;
use crate::store::Store;

/// Limits of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLimits {
    /// Wall-clock limit of the simulation.
    pub wall_time: Option<Duration>,
}

/// Runs a claimed run to its end: `Ok(())` when done, `Err(reason)` when it
/// failed (the reason is stored with the run either way).
pub async fn execute_run(
    store: &Store,
    run_id: &str,
    limits: RunLimits,
    fatigue_lock: &tokio::sync::Mutex<()>,
) -> Result<(), String> {
    let outcome = simulate_and_store(store, run_id, limits, fatigue_lock).await;
    match &outcome {
        Ok(()) => {}
        Err(reason) => {
            if let Err(e) = store.fail_run(run_id, reason).await {
                tracing::error!(run = run_id, error = %e, "cannot mark run failed");
            }
        }
    }
    outcome
}

async fn simulate_and_store(
    store: &Store,
    run_id: &str,
    limits: RunLimits,
    fatigue_lock: &tokio::sync::Mutex<()>,
) -> Result<(), String> {
    let db = |e: crate::store::StoreError| e.to_string();
    let run = store.run_by_id(run_id).await.map_err(db)?.ok_or("the run vanished")?;
    let duty = store
        .duty_cycle(&run.duty_cycle_id)
        .await
        .map_err(db)?
        .ok_or("the duty cycle vanished")?;
    let (tenant, asset) = store
        .asset_by_id(&run.asset_id)
        .await
        .map_err(db)?
        .ok_or("the asset vanished")?;
    let machine_text = resolve_machine(store, &tenant, &asset.fields.machine)
        .await
        .map_err(db)?
        .ok_or_else(|| format!("machine {} is not known", asset.fields.machine))?;

    let progress = Arc::new(AtomicU64::new(0f64.to_bits()));
    let reporter = {
        let (store, progress, id) = (store.clone(), progress.clone(), run_id.to_string());
        tokio::spawn(async move {
            let mut last = -1.0;
            loop {
                tokio::time::sleep(Duration::from_millis(250)).await;
                let p = f64::from_bits(progress.load(Ordering::Relaxed));
                if p != last {
                    last = p;
                    let _ = store.set_progress(&id, p).await;
                }
            }
        })
    };
    let fraction = progress.clone();
    let options = RunOptions {
        wall_time_limit: limits.wall_time,
        ..RunOptions::default()
    };
    let id = run_id.to_string();
    let simulated = tokio::task::spawn_blocking(move || -> Result<(RunOutput, RunArtifacts), String> {
        let mut machine = machine_text.build()?;
        let output = twin::run(&mut machine, Some(&duty.duty), &options, &mut |p| {
            fraction.store(p.fraction().to_bits(), Ordering::Relaxed);
        })
        .map_err(|e| e.to_string())?;
        let artifacts = RunArtifacts::of(&id, &machine, &duty.duty, &output);
        Ok((output, artifacts))
    })
    .await;
    reporter.abort();
    let (output, artifacts) = match simulated {
        Ok(result) => result?,
        Err(join) => return Err(format!("the simulation stopped unexpectedly: {join}")),
    };

    store.put_series(run_id, "time_s", &output.time_s).await.map_err(db)?;
    for h in &output.hot_spots {
        store
            .put_series(run_id, &format!("hs:{}", h.name), &h.stress_pa)
            .await
            .map_err(db)?;
    }
    artifacts.store(store, run_id).await.map_err(db)?;
    let mut summary = RunSummary::of(&asset.fields.machine, &output)?;
    let text = serde_json::to_string(&summary).map_err(|e| e.to_string())?;
    store.set_summary(run_id, &text).await.map_err(db)?;
    {
        let _one_at_a_time = fatigue_lock.lock().await;
        count_run_into_asset(store, &run.asset_id, run_id).await?;
    }
    let rows = store.fatigue_rows(&run.asset_id).await.map_err(db)?;
    let history = store.damage_history(&run.asset_id).await.map_err(db)?;
    for h in &mut summary.hot_spots {
        h.asset_damage = history
            .iter()
            .find(|p| p.run_id == run_id && p.hot_spot == h.id)
            .map(|p| p.damage + asset.fields.prior_damage)
            .or_else(|| rows.iter().find(|r| r.hot_spot == h.id).map(|r| r.damage));
    }
    let text = serde_json::to_string(&summary).map_err(|e| e.to_string())?;
    store.finish_run(run_id, &text).await.map_err(db)?;
    Ok(())
}
