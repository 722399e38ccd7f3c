//! Assets: physical machines of a tenant.

use serde::{Deserialize, Serialize};
use sqlx::any::AnyRow;
use sqlx::{AssertSqlSafe, Row};

use super::{Store, StoreError, new_id, now_ms};

/// What a client gives to create or replace an asset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct NewAsset {
    /// Built-in or uploaded machine name.
    #[schema(example = "cmm-lift")]
    pub machine: String,
    /// Serial number, 1 to 100 characters.
    #[schema(example = "SN-1", min_length = 1, max_length = 100)]
    pub serial: String,
    /// Commissioning date, YYYY-MM-DD, years 1900 to 2200.
    #[schema(example = "2025-03-01", format = Date)]
    pub commissioned: String,
    /// Damage before the service tracked it (Miner sum), default 0.
    #[serde(default)]
    #[schema(minimum = 0, maximum = 10)]
    pub prior_damage: f64,
    /// Allowed Miner sum, default 1.
    #[serde(default = "one")]
    #[schema(exclusive_minimum = 0, maximum = 10)]
    pub allowed_damage: f64,
    /// Planned operating hours per calendar day, default 8.
    #[serde(default = "eight")]
    #[schema(exclusive_minimum = 0, maximum = 24, example = 8)]
    pub hours_per_day: f64,
    /// How the duty not seen by telemetry is recorded (ISO 12482 4.2):
    /// `automatic`, `counters`, `process`, `site_production`, `incomplete` or
    /// `unknown`; absent: chosen by the telemetry's coverage of the
    /// hour-meter hours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recording_method: Option<String>,
}

fn one() -> f64 {
    1.0
}

fn eight() -> f64 {
    8.0
}

impl NewAsset {
    /// An asset of `machine` with the defaults a client gets when it gives
    /// only machine, serial and commissioning date: no prior damage, an
    /// allowed Miner sum of 1, 8 operating hours a day, the recording method
    /// chosen by the telemetry's coverage.
    pub fn new(machine: &str, serial: &str, commissioned: &str) -> Self {
        NewAsset {
            machine: machine.to_string(),
            serial: serial.to_string(),
            commissioned: commissioned.to_string(),
            prior_damage: 0.0,
            allowed_damage: one(),
            hours_per_day: eight(),
            recording_method: None,
        }
    }
}

/// A stored asset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Asset {
    pub id: String,
    #[serde(flatten)]
    pub fields: NewAsset,
    pub created_ms: i64,
}

const COLUMNS: &str =
    "id, machine, serial, commissioned, prior_damage, allowed_damage, hours_per_day, created_ms, recording_method";

fn asset(r: &AnyRow) -> Asset {
    Asset {
        id: r.get(0),
        fields: NewAsset {
            machine: r.get(1),
            serial: r.get(2),
            commissioned: r.get(3),
            prior_damage: r.get(4),
            allowed_damage: r.get(5),
            hours_per_day: r.get(6),
            recording_method: r.get(8),
        },
        created_ms: r.get(7),
    }
}

impl Store {
    pub async fn create_asset(&self, tenant: &str, new: &NewAsset) -> Result<Asset, StoreError> {
        let id = new_id();
        sqlx::query(
            "INSERT INTO assets (id, tenant_id, machine, serial, commissioned, prior_damage, allowed_damage, \
             hours_per_day, created_ms, recording_method) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10)",
        )
        .bind(&id)
        .bind(tenant)
        .bind(&new.machine)
        .bind(&new.serial)
        .bind(&new.commissioned)
        .bind(new.prior_damage)
        .bind(new.allowed_damage)
        .bind(new.hours_per_day)
        .bind(now_ms())
        .bind(&new.recording_method)
        .execute(&self.pool)
        .await?;
        self.asset(tenant, &id)
            .await?
            .ok_or_else(|| StoreError::Conflict(format!("asset {id} vanished")))
    }

    /// The tenant's asset (`None` also when it is another tenant's).
    pub async fn asset(&self, tenant: &str, id: &str) -> Result<Option<Asset>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM assets WHERE tenant_id = $1 AND id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.as_ref().map(asset))
    }

    /// An asset by id, whatever its tenant (for the job worker).
    pub async fn asset_by_id(&self, id: &str) -> Result<Option<(String, Asset)>, StoreError> {
        let row = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS}, tenant_id FROM assets WHERE id = $1"
        )))
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.as_ref().map(|r| (r.get(9), asset(r))))
    }

    pub async fn assets(&self, tenant: &str) -> Result<Vec<Asset>, StoreError> {
        let rows = sqlx::query(AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM assets WHERE tenant_id = $1 ORDER BY created_ms, id"
        )))
        .bind(tenant)
        .fetch_all(&self.pool)
        .await?;
        Ok(rows.iter().map(asset).collect())
    }

    /// Every asset of every tenant (for /metrics).
    pub async fn all_assets(&self) -> Result<Vec<Asset>, StoreError> {
        let rows = sqlx::query(AssertSqlSafe(format!("SELECT {COLUMNS} FROM assets ORDER BY id")))
            .fetch_all(&self.pool)
            .await?;
        Ok(rows.iter().map(asset).collect())
    }

    /// Replaces an asset's fields; false when the tenant has no such asset.
    pub async fn update_asset(&self, tenant: &str, id: &str, new: &NewAsset) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE assets SET machine = $1, serial = $2, commissioned = $3, prior_damage = $4, allowed_damage = $5, \
             hours_per_day = $6, recording_method = $9 WHERE tenant_id = $7 AND id = $8",
        )
        .bind(&new.machine)
        .bind(&new.serial)
        .bind(&new.commissioned)
        .bind(new.prior_damage)
        .bind(new.allowed_damage)
        .bind(new.hours_per_day)
        .bind(tenant)
        .bind(id)
        .bind(&new.recording_method)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Deletes an asset with its duty cycles, runs, series and fatigue.
    pub async fn delete_asset(&self, tenant: &str, id: &str) -> Result<bool, StoreError> {
        let done = sqlx::query("DELETE FROM assets WHERE tenant_id = $1 AND id = $2")
            .bind(tenant)
            .bind(id)
            .execute(&self.pool)
            .await?;
        Ok(done.rows_affected() == 1)
    }
}
