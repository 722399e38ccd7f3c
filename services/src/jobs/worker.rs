//! The worker pool: at most `workers` jobs (runs, calibrations) at a time (the CPU count by
//! default), each claimed from the store under this process's lease and the
//! lease renewed while it runs, so a run is run by one worker at a time even
//! with several replicas on one database. Runs whose lease expired (their
//! worker died or stalled) are queued again by whichever pool looks first.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use hydrotwin_core::twin::CancelFlag;
use tokio::sync::{Notify, Semaphore, watch};

use super::calibration::{CalibrationOutcome, execute_calibration};
use super::execute::{RunLimits, RunOutcome, execute_run};
use crate::store::{JobTable, Lease, Store, StoreError};

/// Counters the service exports at /metrics.
#[derive(Debug, Default)]
pub struct Metrics {
    pub requests: AtomicU64,
    pub errors: AtomicU64,
    pub runs_done: AtomicU64,
    pub runs_failed: AtomicU64,
    /// Attempts whose lease was lost (another worker took the run over).
    pub runs_lease_lost: AtomicU64,
    /// Attempts stopped by their cancel flag (lease lost, or shutdown).
    pub runs_cancelled: AtomicU64,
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
    /// This process's claim on the runs it runs.
    pub lease: Lease,
    /// Cancel flags of the runs in flight, by run id.
    in_flight: Arc<Mutex<HashMap<String, CancelFlag>>>,
}

/// A job this pool claimed.
enum Claimed {
    Run(String),
    Calibration(String),
}

impl Claimed {
    fn id(&self) -> &str {
        match self {
            Claimed::Run(id) | Claimed::Calibration(id) => id,
        }
    }
}

/// Default lease on a claimed run; renewed every third of it.
pub const DEFAULT_LEASE: Duration = Duration::from_secs(30);

impl Jobs {
    pub fn new(store: Store, metrics: Arc<Metrics>, limits: RunLimits, workers: usize) -> Self {
        Jobs {
            store,
            notify: Arc::new(Notify::new()),
            metrics,
            limits,
            workers: workers.max(1),
            lease: Lease::for_this_process(DEFAULT_LEASE),
            in_flight: Arc::default(),
        }
    }

    /// The same pool with leases of `duration` (at least 3 ms).
    pub fn with_lease(mut self, duration: Duration) -> Self {
        self.lease.duration = duration.max(Duration::from_millis(3));
        self
    }

    /// Tells the pool that a run was queued.
    pub fn wake(&self) {
        self.notify.notify_one();
    }

    /// Starts the pool; it stops claiming when `shutdown` turns true (runs in
    /// flight are left to finish; [`Jobs::release`] queues them again for
    /// another replica when the process stops first).
    pub async fn start(&self, shutdown: watch::Receiver<bool>) -> Result<tokio::task::JoinHandle<()>, StoreError> {
        self.requeue_expired().await?;
        let jobs = self.clone();
        Ok(tokio::spawn(async move { jobs.claim_loop(shutdown).await }))
    }

    /// Queues again the runs this process holds (at shutdown).
    pub async fn release(&self) -> Result<u64, StoreError> {
        self.store.release_claims(&self.lease.worker).await
    }

    /// Number of runs in flight in this pool.
    pub fn in_flight(&self) -> usize {
        self.in_flight.lock().map_or(0, |m| m.len())
    }

    /// Stops every run in flight (at shutdown, after the pool stopped
    /// claiming): each simulation ends within one output row and keeps
    /// nothing; waits at most `patience` for them, then returns how many are
    /// still in flight. [`Jobs::release`] queues them again.
    pub async fn cancel_in_flight(&self, patience: Duration) -> usize {
        if let Ok(m) = self.in_flight.lock() {
            m.values().for_each(CancelFlag::cancel);
        }
        let started = Instant::now();
        while self.in_flight() > 0 && started.elapsed() < patience {
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        self.in_flight()
    }

    async fn run_one(&self, claimed: &str, cancel: &CancelFlag) {
        let started = Instant::now();
        tracing::info!(run = %claimed, "run started");
        let outcome = execute_run(&self.store, claimed, self.limits, &self.lease, cancel).await;
        let seconds = started.elapsed().as_secs_f64();
        match outcome {
            RunOutcome::Done => {
                self.metrics.record_run(seconds, true);
                tracing::info!(run = %claimed, seconds, "run done")
            }
            RunOutcome::Failed(reason) => {
                self.metrics.record_run(seconds, false);
                tracing::warn!(run = %claimed, seconds, %reason, "run failed")
            }
            RunOutcome::LeaseLost => {
                self.metrics.runs_lease_lost.fetch_add(1, Ordering::Relaxed);
                tracing::warn!(run = %claimed, seconds, "run left to another worker")
            }
            RunOutcome::Cancelled { t_s } => {
                self.metrics.runs_cancelled.fetch_add(1, Ordering::Relaxed);
                tracing::warn!(run = %claimed, seconds, t_s, "run stopped early; nothing kept")
            }
        }
    }

    async fn calibrate_one(&self, claimed: &str, cancel: &CancelFlag) {
        let started = Instant::now();
        tracing::info!(calibration = %claimed, "calibration started");
        let outcome = execute_calibration(&self.store, claimed, &self.lease, cancel).await;
        let seconds = started.elapsed().as_secs_f64();
        match outcome {
            CalibrationOutcome::Done { version, requeued_runs } => {
                tracing::info!(calibration = %claimed, seconds, version, requeued_runs, "calibration done")
            }
            CalibrationOutcome::Failed(reason) => {
                tracing::warn!(calibration = %claimed, seconds, %reason, "calibration failed")
            }
            CalibrationOutcome::Stopped => {
                tracing::warn!(calibration = %claimed, seconds, "calibration stopped; nothing kept")
            }
        }
    }

    async fn requeue_expired(&self) -> Result<(), StoreError> {
        let requeued = self.store.requeue_expired().await?;
        if requeued > 0 {
            tracing::info!(requeued, "runs whose lease expired are queued again");
        }
        Ok(())
    }

    async fn claim_loop(self, mut shutdown: watch::Receiver<bool>) {
        let slots = Arc::new(Semaphore::new(self.workers));
        let mut last_requeue = Instant::now();
        loop {
            let Ok(slot) = slots.clone().acquire_owned().await else {
                return;
            };
            let claimed = loop {
                if *shutdown.borrow() {
                    return;
                }
                if last_requeue.elapsed() >= self.lease.duration / 2 {
                    last_requeue = Instant::now();
                    if let Err(e) = self.requeue_expired().await {
                        tracing::error!(error = %e, "cannot queue expired runs again");
                    }
                }
                match self.store.claim_next_run(&self.lease).await {
                    Ok(Some(id)) => break Claimed::Run(id),
                    Ok(None) => {}
                    Err(e) => tracing::error!(error = %e, "cannot read the run queue"),
                }
                match self.store.claim_next(JobTable::Calibrations, &self.lease).await {
                    Ok(Some(id)) => break Claimed::Calibration(id),
                    Ok(None) => {}
                    Err(e) => tracing::error!(error = %e, "cannot read the calibration queue"),
                }
                tokio::select! {
                    _ = self.notify.notified() => {}
                    _ = tokio::time::sleep(Duration::from_millis(500)) => {}
                    _ = shutdown.changed() => {}
                }
            };
            let jobs = self.clone();
            let cancel = CancelFlag::new();
            let claimed_id = claimed.id().to_string();
            if let Ok(mut m) = jobs.in_flight.lock() {
                m.insert(claimed_id.clone(), cancel.clone());
            }
            tokio::spawn(async move {
                match &claimed {
                    Claimed::Run(id) => jobs.run_one(id, &cancel).await,
                    Claimed::Calibration(id) => jobs.calibrate_one(id, &cancel).await,
                }
                if let Ok(mut m) = jobs.in_flight.lock() {
                    m.remove(&claimed_id);
                }
                drop(slot);
                jobs.notify.notify_one();
                if let Err(e) = jobs.store.checkpoint().await {
                    tracing::warn!(error = %e, "cannot checkpoint the database");
                }
            });
        }
    }
}
