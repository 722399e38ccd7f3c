//! CPU-bound work of request handlers (parsing and checking telemetry,
//! building machines, hashing bodies), kept off the async runtime: it runs
//! on the blocking pool, at most `permits` at a time, so the runtime's
//! threads stay free for /healthz, reads and the job system however many
//! large uploads arrive together. Requests beyond the limit wait their turn
//! without holding a thread.

use std::sync::Arc;

use tokio::sync::Semaphore;

use super::ApiError;

/// The gate: a semaphore in front of `spawn_blocking`.
#[derive(Clone, Debug)]
pub struct CpuGate {
    permits: Arc<Semaphore>,
}

impl CpuGate {
    /// A gate letting `permits` (at least 1) jobs run at a time.
    pub fn new(permits: usize) -> Self {
        CpuGate {
            permits: Arc::new(Semaphore::new(permits.max(1))),
        }
    }

    /// A gate sized to the machine: one job per CPU.
    pub fn per_cpu() -> Self {
        Self::new(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }

    /// Runs `work` on the blocking pool once a permit is free; a panic in it
    /// is an internal error.
    pub async fn run<T: Send + 'static>(&self, work: impl FnOnce() -> T + Send + 'static) -> Result<T, ApiError> {
        let permit = self.permits.clone().acquire_owned().await.map_err(ApiError::internal)?;
        tokio::task::spawn_blocking(move || {
            let out = work();
            drop(permit);
            out
        })
        .await
        .map_err(ApiError::internal)
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    use super::*;

    /// Four jobs through a gate of two: never more than two at once, and
    /// every result comes back.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn at_most_permits_jobs_run_at_once() {
        let gate = CpuGate::new(2);
        let (running, most) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let jobs: Vec<_> = (0..4)
            .map(|k| {
                let (gate, running, most) = (gate.clone(), running.clone(), most.clone());
                tokio::spawn(async move {
                    gate.run(move || {
                        let now = running.fetch_add(1, Ordering::SeqCst) + 1;
                        most.fetch_max(now, Ordering::SeqCst);
                        std::thread::sleep(Duration::from_millis(50));
                        running.fetch_sub(1, Ordering::SeqCst);
                        k * 10
                    })
                    .await
                })
            })
            .collect();
        let mut results = Vec::new();
        for job in jobs {
            results.push(job.await.unwrap().unwrap());
        }
        assert_eq!(results, vec![0, 10, 20, 30]);
        assert_eq!(most.load(Ordering::SeqCst), 2);
    }
}
