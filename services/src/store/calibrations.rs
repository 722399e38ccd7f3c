//! Calibration jobs of an asset (migration 0007): queued -> running -> done
//! | failed, claimed under a lease like runs (`leases.rs`), at most one
//! queued or running per asset; and the asset's recalibration policy.

use serde::{Deserialize, Serialize};
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, AssertSqlSafe, Row};

use super::{RunStatus, Store, StoreError, new_id, now_ms};

/// Why a calibration was queued.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum CalibrationTrigger {
    /// Asked for through the API.
    Request,
    /// A run's sensor fit exceeded the asset's recalibration threshold.
    FitDegraded,
}

impl CalibrationTrigger {
    fn name(self) -> &'static str {
        match self {
            CalibrationTrigger::Request => "request",
            CalibrationTrigger::FitDegraded => "fit_degraded",
        }
    }

    fn parse(text: &str) -> Result<Self, StoreError> {
        match text {
            "request" => Ok(CalibrationTrigger::Request),
            "fit_degraded" => Ok(CalibrationTrigger::FitDegraded),
            other => Err(StoreError::corrupt("calibration trigger", other)),
        }
    }
}

/// A stored calibration job.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrationJob {
    pub id: String,
    pub tenant_id: String,
    pub asset_id: String,
    pub status: RunStatus,
    pub trigger: CalibrationTrigger,
    pub duty_cycle_ids: Vec<String>,
    /// Paths to fit (empty: every parameter the machine lists).
    pub parameters: Vec<String>,
    pub max_iterations: i64,
    /// The machine version it started from, and the one it made.
    pub base_version: Option<i64>,
    pub result_version: Option<i64>,
    pub progress: f64,
    pub reason: Option<String>,
    /// The result (JSON), when done.
    pub report: Option<serde_json::Value>,
    pub attempts: i64,
    pub created_ms: i64,
    pub started_ms: Option<i64>,
    pub finished_ms: Option<i64>,
}

/// A calibration to queue.
#[derive(Clone, Debug, PartialEq)]
pub struct NewCalibration<'a> {
    pub tenant: &'a str,
    pub asset: &'a str,
    pub trigger: CalibrationTrigger,
    pub duty_cycle_ids: &'a [String],
    pub parameters: &'a [String],
    pub max_iterations: i64,
}

/// When the service recalibrates an asset by itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct RecalibrationPolicy {
    /// A run whose worst sensor misfit (RMS over the channel's noise)
    /// exceeds this queues a calibration (at least 1).
    pub fit_ratio: f64,
    /// Over the asset's latest this many duty cycles, the run's included (1 to 20).
    pub duty_cycles: i64,
    /// Paths to fit (empty: every parameter the machine lists).
    #[serde(default)]
    pub parameters: Vec<String>,
}

const COLUMNS: &str = "id, tenant_id, asset_id, status, trigger, duty_cycle_ids, parameters, max_iterations, \
                       base_version, result_version, progress, reason, report, attempts, created_ms, started_ms, \
                       finished_ms";

fn json_list(text: &str, what: &str) -> Result<Vec<String>, StoreError> {
    serde_json::from_str(text).map_err(|e| StoreError::corrupt(what, e))
}

fn job(r: &AnyRow) -> Result<CalibrationJob, StoreError> {
    let report: Option<String> = r.get(12);
    Ok(CalibrationJob {
        id: r.get(0),
        tenant_id: r.get(1),
        asset_id: r.get(2),
        status: RunStatus::parse(&r.get::<String, _>(3))?,
        trigger: CalibrationTrigger::parse(&r.get::<String, _>(4))?,
        duty_cycle_ids: json_list(&r.get::<String, _>(5), "calibration duty cycles")?,
        parameters: json_list(&r.get::<String, _>(6), "calibration parameters")?,
        max_iterations: r.get(7),
        base_version: r.get(8),
        result_version: r.get(9),
        progress: r.get(10),
        reason: r.get(11),
        report: report
            .map(|t| serde_json::from_str(&t).map_err(|e| StoreError::corrupt("calibration report", e)))
            .transpose()?,
        attempts: r.get(13),
        created_ms: r.get(14),
        started_ms: r.get(15),
        finished_ms: r.get(16),
    })
}

fn to_json(list: &[String]) -> String {
    serde_json::Value::from(list.to_vec()).to_string()
}

impl Store {
    /// Queues a calibration; [`StoreError::Conflict`] naming the open one when
    /// the asset already has one queued or running.
    pub async fn queue_calibration(&self, new: &NewCalibration<'_>) -> Result<String, StoreError> {
        let id = new_id();
        let inserted = sqlx::query(
            "INSERT INTO calibrations (id, tenant_id, asset_id, status, trigger, duty_cycle_ids, parameters, \
             max_iterations, progress, attempts, created_ms) VALUES ($1, $2, $3, 'queued', $4, $5, $6, $7, 0, 0, $8) \
             ON CONFLICT DO NOTHING",
        )
        .bind(&id)
        .bind(new.tenant)
        .bind(new.asset)
        .bind(new.trigger.name())
        .bind(to_json(new.duty_cycle_ids))
        .bind(to_json(new.parameters))
        .bind(new.max_iterations)
        .bind(now_ms())
        .execute(&self.pool)
        .await?;
        if inserted.rows_affected() == 1 {
            return Ok(id);
        }
        let open = sqlx::query("SELECT id FROM calibrations WHERE asset_id = $1 AND status IN ('queued', 'running')")
            .bind(new.asset)
            .fetch_optional(&self.pool)
            .await?;
        Err(StoreError::Conflict(match open {
            Some(r) => format!(
                "asset {} has calibration {} queued or running; wait for it to end",
                new.asset,
                r.get::<String, _>(0)
            ),
            None => format!("calibration of asset {} not stored", new.asset),
        }))
    }

    /// The tenant's calibration (`None` also when it is another tenant's).
    pub async fn calibration(&self, tenant: &str, id: &str) -> Result<Option<CalibrationJob>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM calibrations WHERE tenant_id = $1 AND id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(job).transpose()
    }

    /// A calibration by id, whatever its tenant (for the job worker).
    pub async fn calibration_by_id(&self, id: &str) -> Result<Option<CalibrationJob>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM calibrations WHERE id = $1"
        )))
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(job).transpose()
    }

    /// An asset's calibrations, oldest first.
    pub async fn calibrations_of_asset(&self, asset: &str) -> Result<Vec<CalibrationJob>, StoreError> {
        let rows = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM calibrations WHERE asset_id = $1 ORDER BY created_ms, id"
        )))
        .bind(asset)
        .fetch_all(&self.pool)
        .await?;
        rows.iter().map(job).collect()
    }

    /// The asset's recalibration policy (`None`: no automatic recalibration).
    pub async fn recalibration_policy(&self, asset: &str) -> Result<Option<RecalibrationPolicy>, StoreError> {
        let row =
            sqlx::query("SELECT fit_ratio, duty_cycles, parameters FROM recalibration_policies WHERE asset_id = $1")
                .bind(asset)
                .fetch_optional(&self.pool)
                .await?;
        row.map(|r| {
            Ok(RecalibrationPolicy {
                fit_ratio: r.get(0),
                duty_cycles: r.get(1),
                parameters: json_list(&r.get::<String, _>(2), "recalibration parameters")?,
            })
        })
        .transpose()
    }

    /// Sets (or, with `None`, removes) the asset's recalibration policy.
    pub async fn set_recalibration_policy(
        &self,
        asset: &str,
        policy: Option<&RecalibrationPolicy>,
    ) -> Result<(), StoreError> {
        match policy {
            None => {
                sqlx::query("DELETE FROM recalibration_policies WHERE asset_id = $1")
                    .bind(asset)
                    .execute(&self.pool)
                    .await?;
            }
            Some(p) => {
                sqlx::query(
                    "INSERT INTO recalibration_policies (asset_id, fit_ratio, duty_cycles, parameters) \
                     VALUES ($1, $2, $3, $4) ON CONFLICT (asset_id) DO UPDATE SET fit_ratio = excluded.fit_ratio, \
                     duty_cycles = excluded.duty_cycles, parameters = excluded.parameters",
                )
                .bind(asset)
                .bind(p.fit_ratio)
                .bind(p.duty_cycles)
                .bind(to_json(&p.parameters))
                .execute(&self.pool)
                .await?;
            }
        }
        Ok(())
    }

    /// Ids of the asset's latest `count` duty cycles by start, oldest first.
    pub async fn latest_duty_cycles(&self, asset: &str, count: i64) -> Result<Vec<String>, StoreError> {
        let rows = sqlx::query("SELECT id FROM duty_cycles WHERE asset_id = $1 ORDER BY start_s DESC, id LIMIT $2")
            .bind(asset)
            .bind(count)
            .fetch_all(&self.pool)
            .await?;
        Ok(rows.iter().rev().map(|r| r.get(0)).collect())
    }

    /// Records the version a calibration `worker` holds starts from.
    pub async fn set_calibration_base(&self, id: &str, worker: &str, version: i64) -> Result<(), StoreError> {
        sqlx::query(
            "UPDATE calibrations SET base_version = $1 WHERE id = $2 AND status = 'running' AND claimed_by = $3",
        )
        .bind(version)
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(())
    }
}

/// Marks a calibration `worker` holds done with its report and the version
/// it made, inside `conn`'s transaction; false when it no longer holds it.
pub async fn finish_calibration_in(
    conn: &mut AnyConnection,
    id: &str,
    worker: &str,
    report: &serde_json::Value,
    result_version: i64,
) -> Result<bool, StoreError> {
    let done = sqlx::query(
        "UPDATE calibrations SET status = 'done', progress = 1, report = $1, result_version = $2, reason = NULL, \
         finished_ms = $3, lease_expires_ms = NULL WHERE id = $4 AND status = 'running' AND claimed_by = $5",
    )
    .bind(report.to_string())
    .bind(result_version)
    .bind(now_ms())
    .bind(id)
    .bind(worker)
    .execute(&mut *conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Queues again, inside `conn`'s transaction, every done run of `asset`
/// whose duty cycle starts at or after `from_s` (all, when absent): a new
/// machine version valid for them changes their stresses. Returns how many.
pub async fn requeue_runs_from_in(
    conn: &mut AnyConnection,
    asset: &str,
    from_s: Option<f64>,
) -> Result<u64, StoreError> {
    let done = sqlx::query(
        "UPDATE runs SET status = 'queued', claimed_by = NULL, lease_expires_ms = NULL, progress = 0, reason = NULL \
         WHERE asset_id = $1 AND status = 'done' AND duty_cycle_id IN \
         (SELECT id FROM duty_cycles WHERE asset_id = $1 AND start_s >= $2)",
    )
    .bind(asset)
    .bind(from_s.unwrap_or(f64::MIN))
    .execute(&mut *conn)
    .await?;
    Ok(done.rows_affected())
}
