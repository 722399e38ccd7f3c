//! What every leased job (a run, a calibration) does while it works: renew
//! its lease every third of it, raising the cancel flag when the lease is
//! lost, and store its progress every 250 ms while it changes.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use hydrotwin_core::twin::CancelFlag;
use tokio::task::JoinHandle;

use crate::store::{JobTable, Lease, Store};

/// Renews `lease` on the job `id` of `table` until aborted; raises `cancel`
/// when the lease is found lost (another worker may run the job).
pub fn keep_lease(store: &Store, table: JobTable, id: &str, lease: &Lease, cancel: &CancelFlag) -> JoinHandle<()> {
    let (store, lease, id, cancel) = (store.clone(), lease.clone(), id.to_string(), cancel.clone());
    tokio::spawn(async move {
        loop {
            tokio::time::sleep(lease.duration / 3).await;
            match store.renew(table, &id, &lease).await {
                Ok(true) => {}
                Ok(false) => {
                    tracing::warn!(job = %id, "the lease on the job expired; another worker may run it");
                    cancel.cancel();
                    return;
                }
                Err(e) => tracing::warn!(job = %id, error = %e, "cannot renew the lease"),
            }
        }
    })
}

/// A job's progress (0..1) as the blocking thread writes it.
#[derive(Clone, Debug, Default)]
pub struct Progress(Arc<AtomicU64>);

impl Progress {
    pub fn set(&self, fraction: f64) {
        self.0.store(fraction.to_bits(), Ordering::Relaxed);
    }

    pub fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }
}

/// Stores `progress` of the job `id` of `table` every 250 ms while it
/// changes, until aborted.
pub fn report_progress(store: &Store, table: JobTable, id: &str, worker: &str, progress: &Progress) -> JoinHandle<()> {
    let (store, progress, id, worker) = (store.clone(), progress.clone(), id.to_string(), worker.to_string());
    tokio::spawn(async move {
        let mut last = -1.0;
        loop {
            tokio::time::sleep(Duration::from_millis(250)).await;
            let p = progress.get();
            if p != last {
                last = p;
                let _ = store.set_job_progress(table, &id, &worker, p).await;
            }
        }
    })
}
