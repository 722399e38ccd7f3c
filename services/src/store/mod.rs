//! The service's store over sqlx: an embedded SQLite file by default (WAL,
//! foreign keys), PostgreSQL when the URL is `postgres://` (several service
//! replicas may share it). Each backend has its own migrations
//! (`migrations/sqlite`, `migrations/postgres`), applied when the store opens.
//! Queries are plain SQL with `$N` parameters, which both backends accept.

mod alerts;
mod assets;
mod calibrations;
mod duty_cycles;
mod error;
mod fatigue;
mod idempotency;
mod ids;
mod leases;
mod machine_versions;
mod machines;
mod migrations;
mod recordings;
mod runs;
mod sensor_series;
mod series;
mod tenants;
mod timeline;
mod usage;

use std::str::FromStr;

use sqlx::any::{AnyConnectOptions, AnyPoolOptions};
use sqlx::{AnyPool, ConnectOptions};

pub use alerts::{Alert, AlertThresholds, Webhook};
pub use assets::{Asset, NewAsset};
pub use calibrations::{
    CalibrationJob, CalibrationTrigger, NewCalibration, RecalibrationPolicy, finish_calibration_in,
    requeue_runs_from_in,
};
pub use duty_cycles::{DutyCycleRecord, NewDutyCycle, StoredChannels};
pub use error::StoreError;
pub use fatigue::{
    DamagePoint, FatigueRow, damage_history_in, done_runs_in_time_order_in, fatigue_rows_in, lock_asset_fatigue_in,
    reset_fatigue_in, save_fatigue_in,
};
pub use idempotency::{Idempotency, KeyReuse};
pub use ids::{new_id, new_key, now_ms, sha256_hex, sha256_hex_of};
pub use leases::{JobTable, Lease, finish_run_in, renew_in, renew_lease_in};
pub use machine_versions::{
    MachineVersion, NewMachineVersion, VersionOrigin, add_file_version_if_changed_in, add_machine_version_in,
    machine_versions_in, version_for,
};
pub use machines::StoredMachine;
pub use recordings::{RECORDING_CHUNK_BYTES, put_recording_in};
pub use runs::{Run, RunStatus, run_summary_in};
pub use sensor_series::{SensorSeries, put_sensor_series_in};
pub use series::{CHUNK_SAMPLES, decode_f64, encode_f64, series_in};
pub use tenants::{KEY_ID_HEX, KeyAuth, KeyInfo, SESSION_LIFETIME_S, Tenant, is_key_id};
pub use timeline::{AcceptedUpload, NewUpload, Placed, TimelineEntry, UploadSegment, place_upload_in};
pub use usage::{HourMeterReading, set_calibration_uncertainty_in};

/// Which database a store runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    Sqlite,
    Postgres,
}

/// The store: a connection pool and its backend.
#[derive(Clone, Debug)]
pub struct Store {
    pool: AnyPool,
    backend: Backend,
}

/// Settings of every SQLite connection: how long it waits for another writer
/// (of this or another process) to commit before its write fails, and, the
/// file being in WAL mode, `synchronous = NORMAL`: a commit appends to the WAL
/// without waiting for the disk (the WAL is synced at checkpoints), so a
/// commit stays atomic and the file consistent after any crash, and only the
/// last commits before a power loss can be lost. Connections do not
/// checkpoint the WAL when they commit (`wal_autocheckpoint = 0`): the job
/// system checkpoints after each run and `serve` every 10 s
/// ([`Store::checkpoint`]), so copying a
/// run's recording into the file is not part of storing it, and SQLite
/// checkpoints when the last connection closes.
const SQLITE_CONNECTION_PRAGMAS: &str =
    "PRAGMA busy_timeout = 60000; PRAGMA synchronous = NORMAL; PRAGMA wal_autocheckpoint = 0";

/// The default database: `hydrotwin.db` in the working directory.
pub const DEFAULT_DATABASE: &str = "sqlite://hydrotwin.db";

impl Store {
    /// Opens (creating a SQLite file if needed) and migrates the database at `url`:
    /// `sqlite://PATH`, a bare file path, or `postgres://...`.
    pub async fn open(url: &str) -> Result<Self, StoreError> {
        sqlx::any::install_default_drivers();
        let (url, backend) = if url.starts_with("postgres://") || url.starts_with("postgresql://") {
            (url.to_string(), Backend::Postgres)
        } else {
            let path = url
                .strip_prefix("sqlite://")
                .or_else(|| url.strip_prefix("sqlite:"))
                .unwrap_or(url);
            (format!("sqlite://{path}?mode=rwc"), Backend::Sqlite)
        };
        let options = AnyConnectOptions::from_str(&url)
            .map_err(|e| StoreError::Open(format!("{url}: {e}")))?
            .disable_statement_logging();
        let max = match backend {
            Backend::Sqlite => 8,
            Backend::Postgres => 16,
        };
        let pool = AnyPoolOptions::new()
            .max_connections(max)
            .after_connect(move |conn, _| {
                Box::pin(async move {
                    if backend == Backend::Sqlite {
                        sqlx::raw_sql(SQLITE_CONNECTION_PRAGMAS).execute(&mut *conn).await?;
                    }
                    Ok(())
                })
            })
            .connect_with(options)
            .await
            .map_err(|e| StoreError::Open(format!("{url}: {e}")))?;
        if backend == Backend::Sqlite {
            // WAL persists in the file; foreign keys are on for every sqlx SQLite connection.
            sqlx::query("PRAGMA journal_mode = WAL").execute(&pool).await?;
        }
        let store = Store { pool, backend };
        migrations::apply(&store).await?;
        Ok(store)
    }

    pub fn backend(&self) -> Backend {
        self.backend
    }

    pub fn pool(&self) -> &AnyPool {
        &self.pool
    }

    /// Copies what the SQLite WAL holds into the database file, as far as
    /// readers allow, without waiting for other connections (a passive
    /// checkpoint); nothing to do on PostgreSQL.
    pub async fn checkpoint(&self) -> Result<(), StoreError> {
        if self.backend == Backend::Sqlite {
            sqlx::query("PRAGMA wal_checkpoint(PASSIVE)")
                .execute(&self.pool)
                .await?;
        }
        Ok(())
    }

    /// Closes the pool (waits for connections to return).
    pub async fn close(&self) {
        self.pool.close().await;
    }
}

#[cfg(test)]
pub(crate) mod tests;
#[cfg(test)]
mod tests_life;
#[cfg(test)]
mod tests_run_artifacts;
#[cfg(test)]
mod tests_timeline;
#[cfg(test)]
mod tests_twin;
