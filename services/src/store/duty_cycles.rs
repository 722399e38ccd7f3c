//! Accepted duty cycles (validated telemetry) and their runs, stored together:
//! an upload creates the duty cycle and its queued run in one transaction.

use hydrotwin_core::twin::{Channel, DutyCycle};
use serde::{Deserialize, Serialize};
use sqlx::Row;

use super::timeline::{NewUpload, UploadSegment};
use super::{Idempotency, Store, StoreError};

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

impl StoredChannels {
    /// The JSON text of `duty` as stored.
    pub fn json_of(duty: &DutyCycle) -> Result<String, StoreError> {
        serde_json::to_string(&StoredChannels::from_duty(duty)).map_err(|e| StoreError::corrupt("duty cycle", e))
    }
}

impl Store {
    /// Stores the duty cycle at `start_s` and queues its run, as an upload
    /// of one duty cycle ([`Store::accept_upload`]: an overlap with one
    /// already accepted is [`StoreError::Overlap`]); returns the run id and
    /// whether it is new (`false`: the idempotency key was seen before with
    /// the same asset and body, the earlier run is returned). A key seen
    /// before with another asset or body is [`StoreError::IdempotencyKeyReused`].
    pub async fn accept_duty_cycle(&self, new: &NewDutyCycle<'_>) -> Result<(String, bool), StoreError> {
        let duration = new.duty.time_s.last().copied().unwrap_or(0.0) - new.duty.time_s.first().copied().unwrap_or(0.0);
        let segments = [UploadSegment {
            offset_s: 0.0,
            duration_s: duration,
            channels_json: StoredChannels::json_of(new.duty)?,
        }];
        let accepted = self
            .accept_upload(&NewUpload {
                tenant: new.tenant,
                asset: new.asset,
                start_s: Some(new.start_s),
                segments: &segments,
                idempotency: new.idempotency,
                replace: false,
            })
            .await?;
        let first = accepted
            .runs
            .into_iter()
            .next()
            .ok_or_else(|| StoreError::corrupt("upload", "no runs"))?;
        Ok((first.run_id, accepted.created))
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
