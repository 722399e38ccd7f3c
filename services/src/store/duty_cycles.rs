//! Accepted duty cycles (validated telemetry) and their runs, stored together:
//! an upload creates the duty cycle and its queued run in one transaction.

use hydrotwin_core::twin::{Channel, DutyCycle};
use serde::{Deserialize, Serialize};
use sqlx::Row;

use super::idempotency::{FirstUse, reuse_message};
use super::{Idempotency, Store, StoreError, new_id, now_ms};

/// Channels as stored (JSON; a missing sample is `null`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredChannels {
    pub time_s: Vec<f64>,
    pub channels: Vec<(String, Vec<Option<f64>>)>,
}

impl StoredChannels {
    pub fn from_duty(duty: &DutyCycle) -> Self {
        StoredChannels {
            time_s: duty.time_s.clone(),
            channels: duty
                .channels
                .iter()
                .map(|c| {
                    (
                        c.name.clone(),
                        c.values.iter().map(|v| v.is_finite().then_some(*v)).collect(),
                    )
                })
                .collect(),
        }
    }

    pub fn to_duty(&self) -> DutyCycle {
        DutyCycle {
            time_s: self.time_s.clone(),
            channels: self
                .channels
                .iter()
                .map(|(name, values)| Channel {
                    name: name.clone(),
                    values: values.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
                })
                .collect(),
        }
    }
}

/// A duty cycle to store.
#[derive(Clone, Debug)]
pub struct NewDutyCycle<'a> {
    pub tenant: &'a str,
    pub asset: &'a str,
    /// Epoch seconds of the first sample.
    pub start_s: f64,
    pub duty: &'a DutyCycle,
    /// The upload's Idempotency-Key, if it has one.
    pub idempotency: Option<Idempotency<'a>>,
}

/// A stored duty cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct DutyCycleRecord {
    pub id: String,
    pub asset_id: String,
    pub start_s: f64,
    pub duration_s: f64,
    pub duty: DutyCycle,
}

impl Store {
    /// Stores the duty cycle and queues its run; returns the run id and whether it
    /// is new (`false`: the idempotency key was seen before with the same asset
    /// and body, the earlier run is returned). A key seen before with another
    /// asset or body is [`StoreError::IdempotencyKeyReused`].
    pub async fn accept_duty_cycle(&self, new: &NewDutyCycle<'_>) -> Result<(String, bool), StoreError> {
        if let Some(idem) = &new.idempotency
            && let Some(first) = self.first_use_of_key(new.tenant, idem.key).await?
        {
            return replay(first, new.asset, idem);
        }
        let channels = serde_json::to_string(&StoredChannels::from_duty(new.duty))
            .map_err(|e| StoreError::corrupt("duty cycle", e))?;
        let duration = new.duty.time_s.last().copied().unwrap_or(0.0) - new.duty.time_s.first().copied().unwrap_or(0.0);
        let (dc, run, now) = (new_id(), new_id(), now_ms());
        let mut tx = self.pool.begin().await?;
        let inserted = sqlx::query(
            "INSERT INTO duty_cycles (id, tenant_id, asset_id, start_s, duration_s, idempotency_key, body_sha256, \
             channels, created_ms) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) \
             ON CONFLICT (tenant_id, idempotency_key) DO NOTHING",
        )
        .bind(&dc)
        .bind(new.tenant)
        .bind(new.asset)
        .bind(new.start_s)
        .bind(duration)
        .bind(new.idempotency.map(|i| i.key))
        .bind(new.idempotency.map(|i| i.body_sha256))
        .bind(channels)
        .bind(now)
        .execute(&mut *tx)
        .await?;
        if inserted.rows_affected() == 0 {
            tx.rollback().await?;
            let Some(idem) = &new.idempotency else {
                return Err(StoreError::Conflict("duty cycle not stored".into()));
            };
            return match self.first_use_of_key(new.tenant, idem.key).await? {
                Some(first) => replay(first, new.asset, idem),
                None => Err(StoreError::Conflict(reuse_in_flight(idem.key))),
            };
        }
        sqlx::query(
            "INSERT INTO runs (id, tenant_id, asset_id, duty_cycle_id, status, progress, attempts, created_ms) \
             VALUES ($1, $2, $3, $4, 'queued', 0, 0, $5)",
        )
        .bind(&run)
        .bind(new.tenant)
        .bind(new.asset)
        .bind(&dc)
        .bind(now)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok((run, true))
    }

    /// The upload that first used `key` in `tenant`.
    async fn first_use_of_key(&self, tenant: &str, key: &str) -> Result<Option<FirstUse>, StoreError> {
        let row = sqlx::query(
            "SELECT r.id, d.asset_id, d.body_sha256 FROM duty_cycles d JOIN runs r ON r.duty_cycle_id = d.id \
             WHERE d.tenant_id = $1 AND d.idempotency_key = $2",
        )
        .bind(tenant)
        .bind(key)
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|r| FirstUse {
            run_id: r.get(0),
            asset_id: r.get(1),
            body_sha256: r.get(2),
        }))
    }

    /// The asset and start (epoch s) of a duty cycle, without its channels.
    pub async fn duty_cycle_start(&self, id: &str) -> Result<Option<(String, f64)>, StoreError> {
        let row = sqlx::query("SELECT asset_id, start_s FROM duty_cycles WHERE id = $1")
            .bind(id)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|r| (r.get(0), r.get(1))))
    }

    /// A duty cycle by id.
    pub async fn duty_cycle(&self, id: &str) -> Result<Option<DutyCycleRecord>, StoreError> {
        let row = sqlx::query("SELECT id, asset_id, start_s, duration_s, channels FROM duty_cycles WHERE id = $1")
            .bind(id)
            .fetch_optional(&self.pool)
            .await?;
        let Some(r) = row else { return Ok(None) };
        let text: String = r.get(4);
        let stored: StoredChannels = serde_json::from_str(&text).map_err(|e| StoreError::corrupt("duty cycle", e))?;
        Ok(Some(DutyCycleRecord {
            id: r.get(0),
            asset_id: r.get(1),
            start_s: r.get(2),
            duration_s: r.get(3),
            duty: stored.to_duty(),
        }))
    }
}

/// The answer to a key seen before: its first run, or the refused reuse.
fn replay(first: FirstUse, asset: &str, idem: &Idempotency<'_>) -> Result<(String, bool), StoreError> {
    first
        .replay(asset, idem)
        .map(|run| (run, false))
        .map_err(|reuse| StoreError::IdempotencyKeyReused {
            reuse,
            message: reuse_message(idem.key, reuse),
        })
}

/// The message when a key's first upload is stored but not yet visible.
fn reuse_in_flight(key: &str) -> String {
    format!(
        "Idempotency-Key \"{}\" is in use by an upload in progress",
        crate::excerpt::excerpt(key)
    )
}
