//! The worker pool: at most `workers` runs at a time (the CPU count by
//! default), each claimed from the store with a status transition, so a run
//! starts once even with several replicas. Runs left `running` by a process
//! that died are queued again when the pool starts.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use tokio::sync::{Notify, Semaphore, watch};

use super::execute::{RunLimits, execute_run};
use crate::store::{Store, StoreError};

/// Counters the service exports at /metrics.
#[derive(Debug, Default)]
pub struct Metrics {
    pub requests: AtomicU64,
    pub errors: AtomicU64,
    pub runs_done: AtomicU64,
    pub runs_failed: AtomicU64,
    /// Sum of run wall times, microseconds.
    pub run_seconds_micros: AtomicU64,
    /// Run wall-time histogram: counts per bucket of [`RUN_BUCKETS_S`] (cumulative at export).
    pub run_buckets: [AtomicU64; 8],
}

/// Upper bounds of the run-duration histogram buckets, s.
pub const RUN_BUCKETS_S: [f64; 8] = [0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 120.0];

impl Metrics {
    fn record_run(&self, seconds: f64, ok: bool) {
        if ok {
            self.runs_done.fetch_add(1, Ordering::Relaxed);
        } else {
            self.runs_failed.fetch_add(1, Ordering::Relaxed);
        }
        self.run_seconds_micros
            .fetch_add((seconds * 1e6) as u64, Ordering::Relaxed);
        if let Some(k) = RUN_BUCKETS_S.iter().position(|b| seconds <= *b) {
            self.run_buckets[k].fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// The job system of one service process.
#[derive(Clone, Debug)]
pub struct Jobs {
    pub store: Store,
    pub notify: Arc<Notify>,
    pub metrics: Arc<Metrics>,
    pub limits: RunLimits,
    pub workers: usize,
    fatigue_lock: Arc<tokio::sync::Mutex<()>>,
}

impl Jobs {
    pub fn new(store: Store, metrics: Arc<Metrics>, limits: RunLimits, workers: usize) -> Self {
        Jobs {
            store,
            notify: Arc::new(Notify::new()),
            metrics,
            limits,
            workers: workers.max(1),
            fatigue_lock: Arc::new(tokio::sync::Mutex::new(())),
        }
    }

    /// Tells the pool that a run was queued.
    pub fn wake(&self) {
        self.notify.notify_one();
    }

    /// Queues interrupted runs again and starts the pool; it stops claiming
    /// when `shutdown` turns true (runs in flight are left to finish or, if the
    /// process ends first, to run again at the next start).
    pub async fn start(&self, shutdown: watch::Receiver<bool>) -> Result<tokio::task::JoinHandle<()>, StoreError> {
        let requeued = self.store.requeue_interrupted().await?;
        if requeued > 0 {
            tracing::info!(requeued, "runs interrupted by the last shutdown are queued again");
        }
        let jobs = self.clone();
        Ok(tokio::spawn(async move { jobs.claim_loop(shutdown).await }))
    }

    async fn claim_loop(self, mut shutdown: watch::Receiver<bool>) {
        let slots = Arc::new(Semaphore::new(self.workers));
        loop {
            let Ok(slot) = slots.clone().acquire_owned().await else {
                return;
            };
            let claimed = loop {
                if *shutdown.borrow() {
                    return;
                }
                match self.claim_next().await {
                    Ok(Some(id)) => break id,
                    Ok(None) => {}
                    Err(e) => tracing::error!(error = %e, "cannot read the run queue"),
                }
                tokio::select! {
                    _ = self.notify.notified() => {}
                    _ = tokio::time::sleep(Duration::from_millis(500)) => {}
                    _ = shutdown.changed() => {}
                }
            };
            let jobs = self.clone();
            tokio::spawn(async move {
                let started = Instant::now();
                tracing::info!(run = %claimed, "run started");
                let outcome = execute_run(&jobs.store, &claimed, jobs.limits, &jobs.fatigue_lock).await;
                let seconds = started.elapsed().as_secs_f64();
                jobs.metrics.record_run(seconds, outcome.is_ok());
                match outcome {
                    Ok(()) => tracing::info!(run = %claimed, seconds, "run done"),
                    Err(reason) => tracing::warn!(run = %claimed, seconds, %reason, "run failed"),
                }
                drop(slot);
                jobs.notify.notify_one();
            });
        }
    }

    /// Claims the oldest queued run this process can take.
    async fn claim_next(&self) -> Result<Option<String>, StoreError> {
        for id in self.store.queued_runs(self.workers as i64 * 2).await? {
            if self.store.claim_run(&id).await? {
                return Ok(Some(id));
            }
        }
        Ok(None)
    }
}
