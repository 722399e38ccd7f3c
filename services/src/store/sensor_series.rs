//! Model-vs-measured series of a run's sensors, stored like the stress series
//! (chunked little-endian f64 columns in `series_chunks`) under the names
//! `sensor:<id>:time_s`, `sensor:<id>:measured` and `sensor:<id>:model`.

use sqlx::AnyConnection;

use super::series::put_series_in;
use super::{Store, StoreError};

const PREFIX: &str = "sensor:";
const TIME: &str = ":time_s";
const MEASURED: &str = ":measured";
const MODEL: &str = ":model";

/// One sensor over a run: the measured samples within the run (gaps left
/// out) and the model's value at the same times, both in the channel's unit.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorSeries {
    pub sensor: String,
    /// s from the start of the duty cycle.
    pub time_s: Vec<f64>,
    pub measured: Vec<f64>,
    pub model: Vec<f64>,
}

fn column(sensor: &str, suffix: &str) -> String {
    format!("{PREFIX}{sensor}{suffix}")
}

impl Store {
    /// Stores a sensor's series of a run (replacing earlier ones of that sensor).
    pub async fn put_sensor_series(&self, run: &str, series: &SensorSeries) -> Result<(), StoreError> {
        let mut tx = self.pool.begin().await?;
        put_sensor_series_in(&mut tx, run, series).await?;
        tx.commit().await?;
        Ok(())
    }

    /// A sensor's series of a run, `None` when none is stored.
    pub async fn sensor_series(&self, run: &str, sensor: &str) -> Result<Option<SensorSeries>, StoreError> {
        let Some(time_s) = self.series(run, &column(sensor, TIME)).await? else {
            return Ok(None);
        };
        let corrupt = |what: &str| StoreError::corrupt(format!("sensor {sensor} of run {run}"), what);
        let measured = self
            .series(run, &column(sensor, MEASURED))
            .await?
            .ok_or_else(|| corrupt("measured values are missing"))?;
        let model = self
            .series(run, &column(sensor, MODEL))
            .await?
            .ok_or_else(|| corrupt("model values are missing"))?;
        if measured.len() != time_s.len() || model.len() != time_s.len() {
            return Err(corrupt("columns of different lengths"));
        }
        Ok(Some(SensorSeries {
            sensor: sensor.to_string(),
            time_s,
            measured,
            model,
        }))
    }

    /// Ids of the sensors with stored series in a run, sorted.
    pub async fn sensor_series_names(&self, run: &str) -> Result<Vec<String>, StoreError> {
        Ok(self
            .series_names(run)
            .await?
            .iter()
            .filter_map(|n| n.strip_prefix(PREFIX)?.strip_suffix(TIME).map(str::to_string))
            .collect())
    }
}

/// Stores a sensor's series of a run (replacing earlier ones of that sensor)
/// inside `conn`'s transaction.
pub async fn put_sensor_series_in(
    conn: &mut AnyConnection,
    run: &str,
    series: &SensorSeries,
) -> Result<(), StoreError> {
    let n = series.time_s.len();
    if series.measured.len() != n || series.model.len() != n {
        return Err(StoreError::Conflict(format!(
            "sensor {}: {} times, {} measured and {} model values",
            series.sensor,
            n,
            series.measured.len(),
            series.model.len()
        )));
    }
    put_series_in(conn, run, &column(&series.sensor, TIME), &series.time_s).await?;
    put_series_in(conn, run, &column(&series.sensor, MEASURED), &series.measured).await?;
    put_series_in(conn, run, &column(&series.sensor, MODEL), &series.model).await
}
