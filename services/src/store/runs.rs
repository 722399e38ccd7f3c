//! Runs (jobs): queued -> running -> done | failed. Claiming, leases and the
//! transitions out of `running` are in `leases.rs`.

use sqlx::any::AnyRow;
use sqlx::{AssertSqlSafe, Row};

use super::{Store, StoreError};

/// Where a run is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    Queued,
    Running,
    Done,
    Failed,
}

impl RunStatus {
    pub(super) fn parse(text: &str) -> Result<Self, StoreError> {
        Ok(match text {
            "queued" => RunStatus::Queued,
            "running" => RunStatus::Running,
            "done" => RunStatus::Done,
            "failed" => RunStatus::Failed,
            other => return Err(StoreError::corrupt("run status", other)),
        })
    }
}

/// A stored run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub id: String,
    pub tenant_id: String,
    pub asset_id: String,
    pub duty_cycle_id: String,
    pub status: RunStatus,
    pub reason: Option<String>,
    pub progress: f64,
    /// JSON summary (when done).
    pub summary: Option<String>,
    pub attempts: i64,
    pub created_ms: i64,
    pub started_ms: Option<i64>,
    pub finished_ms: Option<i64>,
    /// The asset's machine version it was last simulated with.
    pub machine_version: Option<i64>,
}

const COLUMNS: &str = "id, tenant_id, asset_id, duty_cycle_id, status, reason, progress, summary, attempts, \
                       created_ms, started_ms, finished_ms, machine_version";

fn run(r: &AnyRow) -> Result<Run, StoreError> {
    Ok(Run {
        id: r.get(0),
        tenant_id: r.get(1),
        asset_id: r.get(2),
        duty_cycle_id: r.get(3),
        status: RunStatus::parse(&r.get::<String, _>(4))?,
        reason: r.get(5),
        progress: r.get(6),
        summary: r.get(7),
        attempts: r.get(8),
        created_ms: r.get(9),
        started_ms: r.get(10),
        finished_ms: r.get(11),
        machine_version: r.get(12),
    })
}

impl Store {
    /// The tenant's run (`None` also when it is another tenant's).
    pub async fn run(&self, tenant: &str, id: &str) -> Result<Option<Run>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM runs WHERE tenant_id = $1 AND id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(run).transpose()
    }

    /// A run by id, whatever its tenant (for the job worker).
    pub async fn run_by_id(&self, id: &str) -> Result<Option<Run>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!("SELECT {COLUMNS} FROM runs WHERE id = $1")))
            .bind(id)
            .fetch_optional(&self.pool)
            .await?;
        row.as_ref().map(run).transpose()
    }

    /// The runs of an asset, newest first.
    pub async fn runs_of_asset(&self, tenant: &str, asset: &str) -> Result<Vec<Run>, StoreError> {
        let rows = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM runs WHERE tenant_id = $1 AND asset_id = $2 ORDER BY created_ms DESC, id"
        )))
        .bind(tenant)
        .bind(asset)
        .fetch_all(&self.pool)
        .await?;
        rows.iter().map(run).collect()
    }

    /// Records the machine version of a run `worker` holds; false when it no longer holds it.
    pub async fn set_run_machine_version(&self, id: &str, worker: &str, version: i64) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE runs SET machine_version = $1 WHERE id = $2 AND status = 'running' AND claimed_by = $3",
        )
        .bind(version)
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Queues a done run again (its machine version is no longer the one
    /// valid for its duty cycle); false when it is not done.
    pub async fn requeue_done_run(&self, id: &str) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE runs SET status = 'queued', claimed_by = NULL, lease_expires_ms = NULL, progress = 0 \
             WHERE id = $1 AND status = 'done'",
        )
        .bind(id)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// The oldest queued run ids (at most `limit`).
    pub async fn queued_runs(&self, limit: i64) -> Result<Vec<String>, StoreError> {
        let rows = sqlx::query("SELECT id FROM runs WHERE status = 'queued' ORDER BY created_ms, id LIMIT $1")
            .bind(limit)
            .fetch_all(&self.pool)
            .await?;
        Ok(rows.iter().map(|r| r.get(0)).collect())
    }

    /// Number of runs in each state `(queued, running)`.
    pub async fn queue_depth(&self) -> Result<(i64, i64), StoreError> {
        let row = sqlx::query(
            "SELECT COALESCE(SUM(CASE WHEN status = 'queued' THEN 1 ELSE 0 END), 0), \
             COALESCE(SUM(CASE WHEN status = 'running' THEN 1 ELSE 0 END), 0) FROM runs",
        )
        .fetch_one(&self.pool)
        .await?;
        Ok((row.get(0), row.get(1)))
    }
}

/// The JSON summary of a run, read in `conn` (see [`super::series_in`]).
pub async fn run_summary_in(conn: &mut sqlx::AnyConnection, id: &str) -> Result<Option<String>, StoreError> {
    let row = sqlx::query("SELECT summary FROM runs WHERE id = $1")
        .bind(id)
        .fetch_optional(&mut *conn)
        .await?;
    Ok(row.and_then(|r| r.get(0)))
}
