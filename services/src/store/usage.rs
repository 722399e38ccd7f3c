//! Usage an asset declares beside its telemetry: hour-meter readings
//! (ISO 12482 monitoring), and the stress-scale uncertainty per hot spot
//! from its calibrated parameters.

use sqlx::Row;

use super::{Store, StoreError, now_ms};

/// One hour-meter reading.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct HourMeterReading {
    /// Day of the reading, YYYY-MM-DD.
    pub read_on: String,
    /// The meter's operating hours.
    pub hours: f64,
}

impl Store {
    /// Stores a reading (replacing one of the same day).
    pub async fn put_hour_meter_reading(&self, asset: &str, reading: &HourMeterReading) -> Result<(), StoreError> {
        sqlx::query(
            "INSERT INTO hour_meter_readings (asset_id, read_on, hours, created_ms) VALUES ($1, $2, $3, $4) \
             ON CONFLICT (asset_id, read_on) DO UPDATE SET hours = excluded.hours, created_ms = excluded.created_ms",
        )
        .bind(asset)
        .bind(&reading.read_on)
        .bind(reading.hours)
        .bind(now_ms())
        .execute(&self.pool)
        .await?;
        Ok(())
    }

    /// An asset's readings, oldest first.
    pub async fn hour_meter_readings(&self, asset: &str) -> Result<Vec<HourMeterReading>, StoreError> {
        let rows = sqlx::query("SELECT read_on, hours FROM hour_meter_readings WHERE asset_id = $1 ORDER BY read_on")
            .bind(asset)
            .fetch_all(&self.pool)
            .await?;
        Ok(rows
            .iter()
            .map(|r| HourMeterReading {
                read_on: r.get(0),
                hours: r.get(1),
            })
            .collect())
    }

    /// Sets the relative standard uncertainty of a hot spot's stress scale
    /// from the asset's calibrated parameters.
    pub async fn set_calibration_uncertainty(&self, asset: &str, hot_spot: &str, sd: f64) -> Result<(), StoreError> {
        set_calibration_uncertainty_in(&mut *self.pool.acquire().await?, asset, hot_spot, sd).await
    }

    /// `(hot spot, relative sd)` of every hot spot with a calibration uncertainty.
    pub async fn calibration_uncertainties(&self, asset: &str) -> Result<Vec<(String, f64)>, StoreError> {
        let rows = sqlx::query(
            "SELECT hot_spot, stress_scale_sd FROM calibration_uncertainty WHERE asset_id = $1 ORDER BY hot_spot",
        )
        .bind(asset)
        .fetch_all(&self.pool)
        .await?;
        Ok(rows.iter().map(|r| (r.get(0), r.get(1))).collect())
    }
}

/// Sets a hot spot's calibration uncertainty inside `conn`'s transaction.
pub async fn set_calibration_uncertainty_in(
    conn: &mut sqlx::AnyConnection,
    asset: &str,
    hot_spot: &str,
    sd: f64,
) -> Result<(), StoreError> {
    sqlx::query(
        "INSERT INTO calibration_uncertainty (asset_id, hot_spot, stress_scale_sd) VALUES ($1, $2, $3) \
         ON CONFLICT (asset_id, hot_spot) DO UPDATE SET stress_scale_sd = excluded.stress_scale_sd",
    )
    .bind(asset)
    .bind(hot_spot)
    .bind(sd)
    .execute(&mut *conn)
    .await?;
    Ok(())
}
