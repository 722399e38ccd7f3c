//! Versions of the machine description each asset is simulated with
//! (migration 0007): never changed once written, so every run stays
//! reproducible from its duty cycle and the version it records.

use serde::Serialize;
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, Row};

use super::{Store, StoreError, now_ms, sha256_hex};

/// Where a version came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum VersionOrigin {
    /// The machine file the asset names, as it was when the version was made.
    File,
    /// A calibration's estimates written into the version it started from.
    Calibration,
}

impl VersionOrigin {
    fn name(self) -> &'static str {
        match self {
            VersionOrigin::File => "file",
            VersionOrigin::Calibration => "calibration",
        }
    }

    fn parse(text: &str) -> Result<Self, StoreError> {
        match text {
            "file" => Ok(VersionOrigin::File),
            "calibration" => Ok(VersionOrigin::Calibration),
            other => Err(StoreError::corrupt("machine version origin", other)),
        }
    }
}

/// One version of an asset's machine.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct MachineVersion {
    pub asset_id: String,
    /// 1, 2, ... in the order they were made.
    pub version: i64,
    pub origin: VersionOrigin,
    /// The machine name the asset had when it was made.
    pub machine: String,
    /// The calibration that made it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration_id: Option<String>,
    /// Duty cycles starting at or after this instant (epoch s) use it, when
    /// no higher version is valid for them; absent: every duty cycle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub valid_from_s: Option<f64>,
    /// `toml` or `json`.
    pub format: String,
    /// The machine description.
    #[serde(skip)]
    pub text: String,
    /// SHA-256 of `text`, hex.
    pub text_sha256: String,
    pub created_ms: i64,
}

/// A version to add.
#[derive(Clone, Debug, PartialEq)]
pub struct NewMachineVersion<'a> {
    pub origin: VersionOrigin,
    pub machine: &'a str,
    pub calibration_id: Option<&'a str>,
    pub valid_from_s: Option<f64>,
    pub format: &'a str,
    pub text: &'a str,
}

const COLUMNS: &str = "asset_id, version, origin, machine, calibration_id, valid_from_s, format, text, text_sha256, \
                       created_ms";

fn version(r: &AnyRow) -> Result<MachineVersion, StoreError> {
    Ok(MachineVersion {
        asset_id: r.get(0),
        version: r.get(1),
        origin: VersionOrigin::parse(&r.get::<String, _>(2))?,
        machine: r.get(3),
        calibration_id: r.get(4),
        valid_from_s: r.get(5),
        format: r.get(6),
        text: r.get(7),
        text_sha256: r.get(8),
        created_ms: r.get(9),
    })
}

impl Store {
    /// Every version of an asset, oldest first.
    pub async fn machine_versions(&self, asset: &str) -> Result<Vec<MachineVersion>, StoreError> {
        machine_versions_in(&mut *self.pool.acquire().await?, asset).await
    }

    /// One version of an asset.
    pub async fn machine_version(&self, asset: &str, number: i64) -> Result<Option<MachineVersion>, StoreError> {
        let row = sqlx::query(sqlx::AssertSqlSafe(format!(
            "SELECT {COLUMNS} FROM asset_machine_versions WHERE asset_id = $1 AND version = $2"
        )))
        .bind(asset)
        .bind(number)
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(version).transpose()
    }

    /// Adds a version after the asset's latest; returns its number.
    pub async fn add_machine_version(&self, asset: &str, new: &NewMachineVersion<'_>) -> Result<i64, StoreError> {
        let mut tx = self.pool.begin().await?;
        let number = add_machine_version_in(&mut tx, asset, new).await?;
        tx.commit().await?;
        Ok(number)
    }
}

/// Every version of an asset inside `conn`, oldest first.
pub async fn machine_versions_in(conn: &mut AnyConnection, asset: &str) -> Result<Vec<MachineVersion>, StoreError> {
    let rows = sqlx::query(sqlx::AssertSqlSafe(format!(
        "SELECT {COLUMNS} FROM asset_machine_versions WHERE asset_id = $1 ORDER BY version"
    )))
    .bind(asset)
    .fetch_all(&mut *conn)
    .await?;
    rows.iter().map(version).collect()
}

/// Adds a version after the asset's latest inside `conn`'s transaction;
/// returns its number. One statement that writes before it reads, so on
/// SQLite it takes the write lock at once (a read first would fail the
/// transaction if another writer committed in between); two writers racing
/// for one number on PostgreSQL: the primary key refuses the second, whose
/// transaction fails as a whole.
pub async fn add_machine_version_in(
    conn: &mut AnyConnection,
    asset: &str,
    new: &NewMachineVersion<'_>,
) -> Result<i64, StoreError> {
    let row = sqlx::query(
        "INSERT INTO asset_machine_versions (asset_id, version, origin, machine, calibration_id, valid_from_s, \
         format, text, text_sha256, created_ms) SELECT $1, COALESCE(MAX(version), 0) + 1, $2, $3, $4, $5, $6, $7, \
         $8, $9 FROM asset_machine_versions WHERE asset_id = $1 RETURNING version",
    )
    .bind(asset)
    .bind(new.origin.name())
    .bind(new.machine)
    .bind(new.calibration_id)
    .bind(new.valid_from_s)
    .bind(new.format)
    .bind(new.text)
    .bind(sha256_hex(new.text))
    .bind(now_ms())
    .fetch_one(&mut *conn)
    .await?;
    Ok(row.get(0))
}

/// Adds a file version after the asset's latest inside `conn`'s transaction
/// unless its latest file version is already `new` (the same machine and
/// text); returns its number, `None` when nothing was added. The check and
/// the insert are one statement, so two callers at once add it once.
pub async fn add_file_version_if_changed_in(
    conn: &mut AnyConnection,
    asset: &str,
    new: &NewMachineVersion<'_>,
) -> Result<Option<i64>, StoreError> {
    let row = sqlx::query(
        "INSERT INTO asset_machine_versions (asset_id, version, origin, machine, format, text, text_sha256, \
         created_ms) SELECT $1, COALESCE(MAX(version), 0) + 1, 'file', $2, $3, $4, $5, $6 FROM asset_machine_versions WHERE asset_id = $1 HAVING NOT EXISTS (SELECT 1 FROM \
         asset_machine_versions v WHERE v.asset_id = $1 AND v.machine = $2 AND v.text_sha256 = $5 AND v.version = \
         (SELECT MAX(version) FROM asset_machine_versions WHERE asset_id = $1 AND origin = 'file')) RETURNING version",
    )
    .bind(asset)
    .bind(new.machine)
    .bind(new.format)
    .bind(new.text)
    .bind(sha256_hex(new.text))
    .bind(now_ms())
    .fetch_optional(&mut *conn)
    .await?;
    Ok(row.map(|r| r.get(0)))
}

/// The version a duty cycle starting at `start_s` (epoch s) is simulated
/// with: the highest whose `valid_from_s` is absent or not after it.
pub fn version_for(versions: &[MachineVersion], start_s: f64) -> Option<&MachineVersion> {
    versions
        .iter()
        .filter(|v| v.valid_from_s.is_none_or(|from| from <= start_s))
        .max_by_key(|v| v.version)
}
