//! The Rerun recording (`.rrd`) of a run, stored in the database in chunks of
//! [`RECORDING_CHUNK_BYTES`] so every replica on a shared PostgreSQL serves it.

use sqlx::{AnyConnection, Row};

use super::{Store, StoreError};

/// Bytes per stored chunk of a recording (1 MiB).
pub const RECORDING_CHUNK_BYTES: usize = 1 << 20;

impl Store {
    /// Stores the recording of a run (replacing an earlier one), in one transaction.
    pub async fn put_recording(&self, run: &str, bytes: &[u8]) -> Result<(), StoreError> {
        let mut tx = self.pool.begin().await?;
        put_recording_in(&mut tx, run, bytes).await?;
        tx.commit().await?;
        Ok(())
    }

    /// The recording of a run, `None` when none is stored.
    pub async fn recording(&self, run: &str) -> Result<Option<Vec<u8>>, StoreError> {
        let rows = sqlx::query("SELECT chunk, data FROM run_recordings WHERE run_id = $1 ORDER BY chunk")
            .bind(run)
            .fetch_all(&self.pool)
            .await?;
        if rows.is_empty() {
            return Ok(None);
        }
        let mut out = Vec::new();
        for (expected, r) in rows.iter().enumerate() {
            let chunk: i64 = r.get(0);
            if chunk != expected as i64 {
                return Err(StoreError::corrupt(
                    format!("recording of run {run}"),
                    format!("chunk {expected} is missing"),
                ));
            }
            out.extend_from_slice(&r.get::<Vec<u8>, _>(1));
        }
        Ok(Some(out))
    }
}

/// Stores the recording of a run (replacing an earlier one) inside `conn`'s transaction.
pub async fn put_recording_in(conn: &mut AnyConnection, run: &str, bytes: &[u8]) -> Result<(), StoreError> {
    sqlx::query("DELETE FROM run_recordings WHERE run_id = $1")
        .bind(run)
        .execute(&mut *conn)
        .await?;
    for (k, chunk) in bytes.chunks(RECORDING_CHUNK_BYTES).enumerate() {
        sqlx::query("INSERT INTO run_recordings (run_id, chunk, data) VALUES ($1, $2, $3)")
            .bind(run)
            .bind(k as i64)
            .bind(chunk.to_vec())
            .execute(&mut *conn)
            .await?;
    }
    Ok(())
}
