//! Series of a run: little-endian f64 columns in chunks of [`CHUNK_SAMPLES`],
//! one row per chunk; read back bit for bit.

use sqlx::Row;

use sqlx::AnyConnection;

use super::leases::{Lease, renew_lease_in};
use super::{Store, StoreError};

/// Samples per stored chunk (64 KiB).
pub const CHUNK_SAMPLES: usize = 8192;

/// The little-endian bytes of the values.
pub fn encode_f64(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Values from little-endian bytes; `None` when the length is not a multiple of 8.
pub fn decode_f64(bytes: &[u8]) -> Option<Vec<f64>> {
    if !bytes.len().is_multiple_of(8) {
        return None;
    }
    Some(
        bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8 bytes")))
            .collect(),
    )
}

impl Store {
    /// Stores a series of a run (replacing one of that name).
    pub async fn put_series(&self, run: &str, name: &str, values: &[f64]) -> Result<(), StoreError> {
        let mut tx = self.pool.begin().await?;
        put_series_in(&mut tx, run, name, values).await?;
        tx.commit().await?;
        Ok(())
    }

    /// Stores the series and the (JSON) summary of a run `lease` holds, all in
    /// one transaction that first renews the lease; false (and nothing
    /// stored) when the lease no longer holds the run.
    pub async fn put_run_output(
        &self,
        run: &str,
        lease: &Lease,
        series: &[(String, &[f64])],
        summary: &str,
    ) -> Result<bool, StoreError> {
        let mut tx = self.pool.begin().await?;
        if !renew_lease_in(&mut tx, run, lease).await? {
            tx.rollback().await?;
            return Ok(false);
        }
        for (name, values) in series {
            put_series_in(&mut tx, run, name, values).await?;
        }
        sqlx::query("UPDATE runs SET summary = $1 WHERE id = $2")
            .bind(summary)
            .bind(run)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(true)
    }

    /// A stored series of a run (`None` when there is none of that name).
    pub async fn series(&self, run: &str, name: &str) -> Result<Option<Vec<f64>>, StoreError> {
        series_in(&mut *self.pool.acquire().await?, run, name).await
    }

    /// Names of a run's stored series.
    pub async fn series_names(&self, run: &str) -> Result<Vec<String>, StoreError> {
        let rows = sqlx::query("SELECT DISTINCT series FROM series_chunks WHERE run_id = $1 ORDER BY series")
            .bind(run)
            .fetch_all(&self.pool)
            .await?;
        Ok(rows.iter().map(|r| r.get(0)).collect())
    }
}

pub(super) async fn put_series_in(
    conn: &mut AnyConnection,
    run: &str,
    name: &str,
    values: &[f64],
) -> Result<(), StoreError> {
    sqlx::query("DELETE FROM series_chunks WHERE run_id = $1 AND series = $2")
        .bind(run)
        .bind(name)
        .execute(&mut *conn)
        .await?;
    for (k, chunk) in values.chunks(CHUNK_SAMPLES).enumerate() {
        sqlx::query("INSERT INTO series_chunks (run_id, series, chunk, data) VALUES ($1, $2, $3, $4)")
            .bind(run)
            .bind(name)
            .bind(k as i64)
            .bind(encode_f64(chunk))
            .execute(&mut *conn)
            .await?;
    }
    Ok(())
}

/// A stored series of a run read in `conn` (inside a transaction that holds
/// the write lock, a read through the pool could wait for a connection that
/// a writer waiting for that lock holds).
pub async fn series_in(conn: &mut AnyConnection, run: &str, name: &str) -> Result<Option<Vec<f64>>, StoreError> {
    let rows = sqlx::query("SELECT data FROM series_chunks WHERE run_id = $1 AND series = $2 ORDER BY chunk")
        .bind(run)
        .bind(name)
        .fetch_all(&mut *conn)
        .await?;
    if rows.is_empty() {
        return Ok(None);
    }
    let mut out = Vec::with_capacity(rows.len() * CHUNK_SAMPLES);
    for r in rows {
        let bytes: Vec<u8> = r.get(0);
        out.extend(decode_f64(&bytes).ok_or_else(|| StoreError::corrupt(format!("series {name}"), "bad length"))?);
    }
    Ok(Some(out))
}
