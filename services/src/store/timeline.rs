//! An asset's telemetry as a timeline. An upload (one duty cycle, or
//! several where its samples stop) is placed on it inside the caller's
//! transaction, under the asset's fatigue lock: a duty cycle that overlaps
//! one already accepted is refused naming it, unless the upload replaces
//! what it overlaps (those duty cycles go, with their runs, series,
//! recordings and damage; the caller recounts the asset's fatigue before
//! it commits). An upload that does not say when it was recorded goes on
//! the end of the timeline: at the upload time, or after the asset's latest
//! duty cycle when that ends later.

use serde::Serialize;
use sqlx::{AnyConnection, Row};

use super::idempotency::{FirstUse, reuse_message};
use super::{Idempotency, Store, StoreError, lock_asset_fatigue_in, new_id, now_ms};

/// One duty cycle of an upload, ready to store.
#[derive(Clone, Debug, PartialEq)]
pub struct UploadSegment {
    /// Its first sample's time after the upload's first sample, s.
    pub offset_s: f64,
    /// Last minus first sample time, s.
    pub duration_s: f64,
    /// Its channels as stored ([`super::StoredChannels`] JSON).
    pub channels_json: String,
}

/// An upload to place on an asset's timeline.
#[derive(Clone, Debug)]
pub struct NewUpload<'a> {
    pub tenant: &'a str,
    pub asset: &'a str,
    /// Epoch s of the first sample when the data or the caller says;
    /// `None`: the end of the timeline.
    pub start_s: Option<f64>,
    pub segments: &'a [UploadSegment],
    pub idempotency: Option<Idempotency<'a>>,
    /// Replace the duty cycles it overlaps instead of refusing it.
    pub replace: bool,
}

/// A duty cycle on the timeline and its run.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct TimelineEntry {
    pub duty_cycle_id: String,
    pub run_id: String,
    /// Epoch s of its first sample.
    pub start_s: f64,
    pub duration_s: f64,
}

impl TimelineEntry {
    fn end_s(&self) -> f64 {
        self.start_s + self.duration_s
    }

    /// `from A to B (epoch s a to b)`.
    fn span(start_s: f64, end_s: f64) -> String {
        let at = |t: f64| crate::calendar::timestamp_of_unix_ms((t * 1e3).floor() as i64);
        format!(
            "from {} to {} (epoch {start_s:.3} to {end_s:.3} s)",
            at(start_s),
            at(end_s)
        )
    }
}

/// An upload placed (or found again by its key).
#[derive(Clone, Debug, PartialEq)]
pub struct AcceptedUpload {
    /// Its duty cycles and their queued runs, in time order.
    pub runs: Vec<TimelineEntry>,
    /// False when the Idempotency-Key was seen before with this asset and body.
    pub created: bool,
    /// The duty cycles it replaced (removed with their runs).
    pub replaced: Vec<TimelineEntry>,
}

/// What placing an upload did.
#[derive(Clone, Debug, PartialEq)]
pub enum Placed {
    Stored(AcceptedUpload),
    /// Its Idempotency-Key was taken meanwhile: roll back and replay it.
    KeySeen,
}

/// Places `new` on its asset's timeline in `conn`'s transaction (see the module docs).
pub async fn place_upload_in(conn: &mut AnyConnection, new: &NewUpload<'_>) -> Result<Placed, StoreError> {
    let ids: Vec<(String, String)> = new.segments.iter().map(|_| (new_id(), new_id())).collect();
    let Some((upload_id, first_run)) = ids.first().cloned() else {
        return Err(StoreError::Conflict("an upload without duty cycles".into()));
    };
    lock_asset_fatigue_in(conn, new.asset, "upload", &first_run).await?;
    let now = now_ms();
    let base = match new.start_s {
        Some(start) => start,
        None => {
            let end: Option<f64> =
                sqlx::query_scalar("SELECT MAX(start_s + duration_s) FROM duty_cycles WHERE asset_id = $1")
                    .bind(new.asset)
                    .fetch_one(&mut *conn)
                    .await?;
            end.map_or(now as f64 * 1e-3, |end| end.max(now as f64 * 1e-3))
        }
    };
    let mut replaced: Vec<TimelineEntry> = Vec::new();
    for (k, s) in new.segments.iter().enumerate() {
        let (start, end) = (base + s.offset_s, base + s.offset_s + s.duration_s);
        for old in overlapping_in(conn, new.asset, start, end).await? {
            if !new.replace {
                let which = match new.segments.len() {
                    1 => String::new(),
                    n => format!(" (stretch {} of the {n} of this upload)", k + 1),
                };
                return Err(StoreError::Overlap {
                    message: format!(
                        "the duty cycle {}{which} overlaps duty cycle {} (run {}) {}, already accepted for this asset",
                        TimelineEntry::span(start, end),
                        old.duty_cycle_id,
                        old.run_id,
                        TimelineEntry::span(old.start_s, old.end_s())
                    ),
                    existing_run: old.run_id,
                });
            }
            if !replaced.contains(&old) {
                replaced.push(old);
            }
        }
    }
    for old in &replaced {
        sqlx::query("DELETE FROM duty_cycles WHERE id = $1")
            .bind(&old.duty_cycle_id)
            .execute(&mut *conn)
            .await?;
    }
    let mut runs = Vec::with_capacity(ids.len());
    for (k, (s, (dc, run))) in new.segments.iter().zip(&ids).enumerate() {
        let idempotency = new.idempotency.filter(|_| k == 0);
        let start_s = base + s.offset_s;
        let inserted = sqlx::query(
            "INSERT INTO duty_cycles (id, tenant_id, asset_id, start_s, duration_s, idempotency_key, body_sha256, \
             channels, created_ms, upload_id) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10) \
             ON CONFLICT (tenant_id, idempotency_key) DO NOTHING",
        )
        .bind(dc)
        .bind(new.tenant)
        .bind(new.asset)
        .bind(start_s)
        .bind(s.duration_s)
        .bind(idempotency.map(|i| i.key))
        .bind(idempotency.map(|i| i.body_sha256))
        .bind(&s.channels_json)
        .bind(now)
        .bind(&upload_id)
        .execute(&mut *conn)
        .await?;
        if inserted.rows_affected() == 0 {
            return Ok(Placed::KeySeen);
        }
        sqlx::query(
            "INSERT INTO runs (id, tenant_id, asset_id, duty_cycle_id, status, progress, attempts, created_ms) \
             VALUES ($1, $2, $3, $4, 'queued', 0, 0, $5)",
        )
        .bind(run)
        .bind(new.tenant)
        .bind(new.asset)
        .bind(dc)
        .bind(now)
        .execute(&mut *conn)
        .await?;
        runs.push(TimelineEntry {
            duty_cycle_id: dc.clone(),
            run_id: run.clone(),
            start_s,
            duration_s: s.duration_s,
        });
    }
    Ok(Placed::Stored(AcceptedUpload {
        runs,
        created: true,
        replaced,
    }))
}

/// The asset's duty cycles that overlap `(start_s, end_s)` (touching ends do not), in time order.
async fn overlapping_in(
    conn: &mut AnyConnection,
    asset: &str,
    start_s: f64,
    end_s: f64,
) -> Result<Vec<TimelineEntry>, StoreError> {
    let rows = sqlx::query(
        "SELECT d.id, r.id, d.start_s, d.duration_s FROM duty_cycles d JOIN runs r ON r.duty_cycle_id = d.id \
         WHERE d.asset_id = $1 AND d.start_s < $2 AND d.start_s + d.duration_s > $3 ORDER BY d.start_s, d.id",
    )
    .bind(asset)
    .bind(end_s)
    .bind(start_s)
    .fetch_all(&mut *conn)
    .await?;
    Ok(rows
        .iter()
        .map(|r| TimelineEntry {
            duty_cycle_id: r.get(0),
            run_id: r.get(1),
            start_s: r.get(2),
            duration_s: r.get(3),
        })
        .collect())
}

impl Store {
    /// The upload that first used `new`'s Idempotency-Key, when its asset and
    /// body are `new`'s (`created: false`); `None` for a new key; a key first
    /// used with another asset or body is [`StoreError::IdempotencyKeyReused`].
    pub async fn replay_upload(&self, new: &NewUpload<'_>) -> Result<Option<AcceptedUpload>, StoreError> {
        let Some(idem) = &new.idempotency else {
            return Ok(None);
        };
        let row = sqlx::query(
            "SELECT r.id, d.asset_id, d.body_sha256, COALESCE(d.upload_id, d.id) FROM duty_cycles d \
             JOIN runs r ON r.duty_cycle_id = d.id WHERE d.tenant_id = $1 AND d.idempotency_key = $2",
        )
        .bind(new.tenant)
        .bind(idem.key)
        .fetch_optional(&self.pool)
        .await?;
        let Some(row) = row else { return Ok(None) };
        let first = FirstUse {
            run_id: row.get(0),
            asset_id: row.get(1),
            body_sha256: row.get(2),
        };
        let upload: String = row.get(3);
        first
            .replay(new.asset, idem)
            .map_err(|reuse| StoreError::IdempotencyKeyReused {
                reuse,
                message: reuse_message(idem.key, reuse),
            })?;
        let rows = sqlx::query(
            "SELECT d.id, r.id, d.start_s, d.duration_s FROM duty_cycles d JOIN runs r ON r.duty_cycle_id = d.id \
             WHERE COALESCE(d.upload_id, d.id) = $1 ORDER BY d.start_s, d.id",
        )
        .bind(&upload)
        .fetch_all(&self.pool)
        .await?;
        let runs = rows
            .iter()
            .map(|r| TimelineEntry {
                duty_cycle_id: r.get(0),
                run_id: r.get(1),
                start_s: r.get(2),
                duration_s: r.get(3),
            })
            .collect();
        Ok(Some(AcceptedUpload {
            runs,
            created: false,
            replaced: Vec::new(),
        }))
    }

    /// Places an upload that replaces nothing ([`NewUpload::replace`]
    /// false: an overlap is [`StoreError::Overlap`]) in a transaction of its
    /// own; a retry with its key gets the first upload's runs.
    pub async fn accept_upload(&self, new: &NewUpload<'_>) -> Result<AcceptedUpload, StoreError> {
        if new.replace {
            return Err(StoreError::Conflict(
                "an upload that replaces duty cycles is accepted with its fatigue recount (jobs::accept_upload)".into(),
            ));
        }
        if let Some(found) = self.replay_upload(new).await? {
            return Ok(found);
        }
        let mut tx = self.pool.begin().await?;
        match place_upload_in(&mut tx, new).await? {
            Placed::Stored(accepted) => {
                tx.commit().await?;
                Ok(accepted)
            }
            Placed::KeySeen => {
                tx.rollback().await?;
                self.replay_after_conflict(new).await
            }
        }
    }

    /// The replay of an upload whose key another upload took while it was placed.
    pub async fn replay_after_conflict(&self, new: &NewUpload<'_>) -> Result<AcceptedUpload, StoreError> {
        match self.replay_upload(new).await? {
            Some(found) => Ok(found),
            None => Err(StoreError::Conflict(format!(
                "Idempotency-Key \"{}\" is in use by an upload in progress",
                crate::excerpt::excerpt(new.idempotency.map_or("", |i| i.key))
            ))),
        }
    }
}
