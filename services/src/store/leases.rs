//! Run and calibration leases, so that several service replicas can share
//! one database.
//!
//! A worker claims the oldest queued run in one statement (`FOR UPDATE SKIP
//! LOCKED` on PostgreSQL, so concurrent claimers skip each other's rows; an
//! atomic `UPDATE ... WHERE status = 'queued'` on SQLite, whose writes are
//! serialized) and holds it for a lease it renews while the run goes on.
//! Every transition out of `running` (progress, series, done, failed) names
//! the lease holder, so a worker whose lease expired and whose run was queued
//! again and taken by another worker changes nothing. Lease times are the
//! claiming process's clock (replicas are assumed to keep their clocks in
//! step to well within a lease).

use std::time::Duration;

use sqlx::{AnyConnection, AssertSqlSafe, Row};

use super::{Backend, Store, StoreError, now_ms};

/// The claim a worker holds on the runs it runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lease {
    /// The worker (one per service process), unique across replicas.
    pub worker: String,
    /// How long a claim holds without renewal.
    pub duration: Duration,
}

impl Lease {
    /// A lease of `duration` for a new worker id (process id and a random suffix).
    pub fn for_this_process(duration: Duration) -> Self {
        Lease {
            worker: format!("pid{}-{}", std::process::id(), &super::new_id()[..8]),
            duration,
        }
    }

    fn expires_ms(&self) -> i64 {
        now_ms().saturating_add(i64::try_from(self.duration.as_millis()).unwrap_or(i64::MAX))
    }
}

/// A table of leased jobs: runs and calibrations share the claim, lease
/// and transition statements, each on its own table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JobTable {
    Runs,
    Calibrations,
}

impl JobTable {
    fn name(self) -> &'static str {
        match self {
            JobTable::Runs => "runs",
            JobTable::Calibrations => "calibrations",
        }
    }
}

/// A statement on `table` (one of the fixed job table names).
fn on(table: JobTable, sql: &str) -> sqlx::AssertSqlSafe<String> {
    sqlx::AssertSqlSafe(sql.replace("{table}", table.name()))
}

impl Store {
    /// Claims the oldest queued run for `lease`; `None` when none is queued
    /// (or every queued one is being claimed by another worker).
    pub async fn claim_next_run(&self, lease: &Lease) -> Result<Option<String>, StoreError> {
        self.claim_next(JobTable::Runs, lease).await
    }

    /// Claims the oldest queued job of `table` for `lease`.
    pub async fn claim_next(&self, table: JobTable, lease: &Lease) -> Result<Option<String>, StoreError> {
        let pick = match self.backend {
            Backend::Postgres => {
                "SELECT id FROM {table} WHERE status = 'queued' ORDER BY created_ms, id LIMIT 1 FOR UPDATE SKIP LOCKED"
            }
            Backend::Sqlite => "SELECT id FROM {table} WHERE status = 'queued' ORDER BY created_ms, id LIMIT 1",
        };
        let row = sqlx::query(on(
            table,
            &format!(
                "UPDATE {{table}} SET status = 'running', claimed_by = $1, lease_expires_ms = $2, \
                 attempts = attempts + 1, started_ms = $3, progress = 0 WHERE status = 'queued' AND id = ({pick}) \
                 RETURNING id"
            ),
        ))
        .bind(&lease.worker)
        .bind(lease.expires_ms())
        .bind(now_ms())
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|r| r.get(0)))
    }

    /// Claims the queued run `id` for `lease`; false when it is not queued
    /// (another worker took it first).
    pub async fn claim_run(&self, id: &str, lease: &Lease) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE runs SET status = 'running', claimed_by = $1, lease_expires_ms = $2, attempts = attempts + 1, \
             started_ms = $3, progress = 0 WHERE id = $4 AND status = 'queued'",
        )
        .bind(&lease.worker)
        .bind(lease.expires_ms())
        .bind(now_ms())
        .bind(id)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Extends the lease on a running run; false when `lease` no longer holds it.
    pub async fn renew_lease(&self, id: &str, lease: &Lease) -> Result<bool, StoreError> {
        self.renew(JobTable::Runs, id, lease).await
    }

    /// Extends the lease on a running job of `table`; false when `lease` no longer holds it.
    pub async fn renew(&self, table: JobTable, id: &str, lease: &Lease) -> Result<bool, StoreError> {
        let mut conn = self.pool.acquire().await?;
        renew_in(&mut conn, table, id, lease).await
    }

    /// Queues again every running run or calibration whose lease has
    /// expired (its worker died or stalled) or that has none; returns how many.
    pub async fn requeue_expired(&self) -> Result<u64, StoreError> {
        let mut requeued = 0;
        for table in [JobTable::Runs, JobTable::Calibrations] {
            let done = sqlx::query(on(
                table,
                "UPDATE {table} SET status = 'queued', claimed_by = NULL, lease_expires_ms = NULL, progress = 0 \
                 WHERE status = 'running' AND (lease_expires_ms IS NULL OR lease_expires_ms < $1)",
            ))
            .bind(now_ms())
            .execute(&self.pool)
            .await?;
            requeued += done.rows_affected();
        }
        Ok(requeued)
    }

    /// Queues again the runs and calibrations `worker` holds (at a graceful
    /// shutdown, so that another replica takes them at once); returns how many.
    pub async fn release_claims(&self, worker: &str) -> Result<u64, StoreError> {
        let mut released = 0;
        for table in [JobTable::Runs, JobTable::Calibrations] {
            let done = sqlx::query(on(
                table,
                "UPDATE {table} SET status = 'queued', claimed_by = NULL, lease_expires_ms = NULL, progress = 0 \
                 WHERE status = 'running' AND claimed_by = $1",
            ))
            .bind(worker)
            .execute(&self.pool)
            .await?;
            released += done.rows_affected();
        }
        Ok(released)
    }

    /// The holder and expiry (epoch ms) of a run's lease.
    pub async fn run_lease(&self, id: &str) -> Result<Option<(Option<String>, Option<i64>)>, StoreError> {
        let row = sqlx::query("SELECT claimed_by, lease_expires_ms FROM runs WHERE id = $1")
            .bind(id)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|r| (r.get(0), r.get(1))))
    }

    /// Progress of a run `worker` holds.
    pub async fn set_progress(&self, id: &str, worker: &str, progress: f64) -> Result<(), StoreError> {
        self.set_job_progress(JobTable::Runs, id, worker, progress).await
    }

    /// Progress of a job of `table` that `worker` holds.
    pub async fn set_job_progress(
        &self,
        table: JobTable,
        id: &str,
        worker: &str,
        progress: f64,
    ) -> Result<(), StoreError> {
        sqlx::query(on(
            table,
            "UPDATE {table} SET progress = $1 WHERE id = $2 AND status = 'running' AND claimed_by = $3",
        ))
        .bind(progress)
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(())
    }

    /// Marks a run `worker` holds failed with the reason and drops what its
    /// attempt stored (series, sensor series, recording, summary), in one
    /// transaction; false (and nothing changed) when it no longer holds it.
    pub async fn fail_run(&self, id: &str, worker: &str, reason: &str) -> Result<bool, StoreError> {
        let mut tx = self.pool.begin().await?;
        let done = sqlx::query(
            "UPDATE runs SET status = 'failed', reason = $1, finished_ms = $2, lease_expires_ms = NULL, \
             summary = NULL WHERE id = $3 AND status = 'running' AND claimed_by = $4",
        )
        .bind(reason)
        .bind(now_ms())
        .bind(id)
        .bind(worker)
        .execute(&mut *tx)
        .await?;
        if done.rows_affected() != 1 {
            tx.rollback().await?;
            return Ok(false);
        }
        for table in ["series_chunks", "run_recordings"] {
            sqlx::query(AssertSqlSafe(format!("DELETE FROM {table} WHERE run_id = $1")))
                .bind(id)
                .execute(&mut *tx)
                .await?;
        }
        tx.commit().await?;
        Ok(true)
    }

    /// Marks a job of `table` that `worker` holds failed with the reason;
    /// false when it no longer holds it.
    pub async fn fail_job(&self, table: JobTable, id: &str, worker: &str, reason: &str) -> Result<bool, StoreError> {
        let done = sqlx::query(on(
            table,
            "UPDATE {table} SET status = 'failed', reason = $1, finished_ms = $2, lease_expires_ms = NULL \
             WHERE id = $3 AND status = 'running' AND claimed_by = $4",
        ))
        .bind(reason)
        .bind(now_ms())
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }
}

/// Extends the lease on a running run inside `conn`'s transaction (on
/// PostgreSQL this also locks the run's row until it ends); false when
/// `lease` no longer holds the run.
pub async fn renew_lease_in(conn: &mut AnyConnection, id: &str, lease: &Lease) -> Result<bool, StoreError> {
    renew_in(conn, JobTable::Runs, id, lease).await
}

/// Extends the lease on a running job of `table` inside `conn`'s
/// transaction (on PostgreSQL this also locks its row until it ends); false
/// when `lease` no longer holds it.
pub async fn renew_in(conn: &mut AnyConnection, table: JobTable, id: &str, lease: &Lease) -> Result<bool, StoreError> {
    let done = sqlx::query(on(
        table,
        "UPDATE {table} SET lease_expires_ms = $1 WHERE id = $2 AND status = 'running' AND claimed_by = $3",
    ))
    .bind(lease.expires_ms())
    .bind(id)
    .bind(&lease.worker)
    .execute(&mut *conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Marks a run `worker` holds done with its summary inside `conn`'s
/// transaction; false when it no longer holds it.
pub async fn finish_run_in(
    conn: &mut AnyConnection,
    id: &str,
    worker: &str,
    summary: &str,
) -> Result<bool, StoreError> {
    let done = sqlx::query(
        "UPDATE runs SET status = 'done', progress = 1, summary = $1, reason = NULL, finished_ms = $2, \
         lease_expires_ms = NULL WHERE id = $3 AND status = 'running' AND claimed_by = $4",
    )
    .bind(summary)
    .bind(now_ms())
    .bind(id)
    .bind(worker)
    .execute(&mut *conn)
    .await?;
    Ok(done.rows_affected() == 1)
}
