//! Runs (jobs): queued -> running -> done | failed. A worker claims a run with
//! one `UPDATE ... WHERE status = 'queued'`, so one run is started by one
//! worker only, also when several service replicas share the database.

use sqlx::any::AnyRow;
use sqlx::{AssertSqlSafe, Row};

use super::{Store, StoreError, now_ms};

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
    fn parse(text: &str) -> Result<Self, StoreError> {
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
}

const COLUMNS: &str = "id, tenant_id, asset_id, duty_cycle_id, status, reason, progress, summary, attempts, \
                       created_ms, started_ms, finished_ms";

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

    /// Runs after a restart: every run left `running` by a process that died is
    /// queued again (single-writer deployments; returns how many).
    pub async fn requeue_interrupted(&self) -> Result<u64, StoreError> {
        let done = sqlx::query("UPDATE runs SET status = 'queued', progress = 0 WHERE status = 'running'")
            .execute(&self.pool)
            .await?;
        Ok(done.rows_affected())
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

    /// Claims a queued run for this worker; false when another took it first.
    pub async fn claim_run(&self, id: &str) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE runs SET status = 'running', attempts = attempts + 1, started_ms = $1 \
             WHERE id = $2 AND status = 'queued'",
        )
        .bind(now_ms())
        .bind(id)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    pub async fn set_progress(&self, id: &str, progress: f64) -> Result<(), StoreError> {
        sqlx::query("UPDATE runs SET progress = $1 WHERE id = $2 AND status = 'running'")
            .bind(progress)
            .bind(id)
            .execute(&self.pool)
            .await?;
        Ok(())
    }

    /// Marks a running run done with its summary.
    pub async fn finish_run(&self, id: &str, summary: &str) -> Result<(), StoreError> {
        sqlx::query(
            "UPDATE runs SET status = 'done', progress = 1, summary = $1, reason = NULL, finished_ms = $2 WHERE id = $3",
        )
        .bind(summary)
        .bind(now_ms())
        .bind(id)
        .execute(&self.pool)
        .await?;
        Ok(())
    }

    /// Marks a run failed with the reason.
    pub async fn fail_run(&self, id: &str, reason: &str) -> Result<(), StoreError> {
        sqlx::query("UPDATE runs SET status = 'failed', reason = $1, finished_ms = $2 WHERE id = $3")
            .bind(reason)
            .bind(now_ms())
            .bind(id)
            .execute(&self.pool)
            .await?;
        Ok(())
    }
}

impl Store {
    /// Saves the summary of a run still running (before its fatigue is counted).
    pub async fn set_summary(&self, id: &str, summary: &str) -> Result<(), StoreError> {
        sqlx::query("UPDATE runs SET summary = $1 WHERE id = $2")
            .bind(summary)
            .bind(id)
            .execute(&self.pool)
            .await?;
        Ok(())
    }
}
