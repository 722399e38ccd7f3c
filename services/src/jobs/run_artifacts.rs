//! What a run leaves besides its stress series: the model-vs-measured series
//! of every sensor (the samples `twin::sensor_fits` compares) and the run's
//! Rerun recording.

use hydrotwin_core::machine::Machine;
use hydrotwin_core::twin::{DutyCycle, RunOutput};

use crate::recording::{RecordingData, RecordingOptions, UpAxis, to_bytes};
use crate::store::{SensorSeries, Store, StoreError, put_recording_in, put_sensor_series_in};

/// Sensor series and recording of one run.
#[derive(Clone, Debug)]
pub struct RunArtifacts {
    pub sensors: Vec<SensorSeries>,
    /// The `.rrd` bytes, or why they could not be written.
    pub recording: Result<Vec<u8>, String>,
}

/// Linear interpolation of `(times, values)` at `t`, held constant outside
/// the range (the interpolation of the core's sensor fit).
fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let k = times.partition_point(|&x| x <= t);
    if k == 0 {
        return values[0];
    }
    if k >= times.len() {
        return values[times.len() - 1];
    }
    let (t0, t1) = (times[k - 1], times[k]);
    values[k - 1] + (values[k] - values[k - 1]) * (t - t0) / (t1 - t0)
}

/// For every sensor whose channel the duty cycle has: the measured samples
/// within the run (gaps left out) and the model quantity interpolated to
/// the same times, in the channel's unit. RMS and largest difference of the
/// two are the run's sensor fit.
pub fn sensor_series(machine: &Machine, duty: &DutyCycle, output: &RunOutput) -> Vec<SensorSeries> {
    let Some(&t_end) = output.time_s.last() else {
        return Vec::new();
    };
    let eps = 1e-9 * (1.0 + t_end.abs());
    machine
        .sensors
        .iter()
        .filter_map(|sensor| {
            let channel = duty.channel(&sensor.channel)?;
            let scale = machine.quantities.get(sensor.quantity)?.scale;
            let values = &output.quantities.get(sensor.quantity)?.values;
            let mut series = SensorSeries {
                sensor: sensor.id.clone(),
                time_s: Vec::new(),
                measured: Vec::new(),
                model: Vec::new(),
            };
            for (&t, &measured) in duty.time_s.iter().zip(&channel.values) {
                if !measured.is_finite() || t < -eps || t > t_end + eps {
                    continue;
                }
                let model_si = interpolate(&output.time_s, values, t) / scale;
                series.time_s.push(t);
                series.measured.push(measured);
                series.model.push(sensor.unit.from_si(model_si));
            }
            Some(series)
        })
        .collect()
}

/// The run's recording: the machine's structure and series on the `time`
/// timeline, recording id = run id, up against the machine's gravity.
pub fn recording_bytes(run_id: &str, machine: &Machine, output: &RunOutput) -> Result<Vec<u8>, String> {
    let options = RecordingOptions {
        recording_id: Some(run_id.to_string()),
        up_axis: machine
            .description
            .structure
            .gravity_m_s2
            .map_or(UpAxis::Y, UpAxis::from_gravity),
        ..RecordingOptions::default()
    };
    let data = RecordingData::from_run(&machine.description.name, output);
    to_bytes(&data, &options).map_err(|e| format!("recording of run {run_id}: {e}"))
}

impl RunArtifacts {
    /// The artifacts of a finished simulation.
    pub fn of(run_id: &str, machine: &Machine, duty: &DutyCycle, output: &RunOutput) -> Self {
        RunArtifacts {
            sensors: sensor_series(machine, duty, output),
            recording: recording_bytes(run_id, machine, output),
        }
    }

    /// Stores them with the run, in one transaction. A recording that could
    /// not be written is logged and left out (the run's numbers do not depend
    /// on it).
    pub async fn store(&self, store: &Store, run_id: &str) -> Result<(), StoreError> {
        let mut tx = store.pool().begin().await?;
        for series in &self.sensors {
            put_sensor_series_in(&mut tx, run_id, series).await?;
        }
        match &self.recording {
            Ok(bytes) => put_recording_in(&mut tx, run_id, bytes).await?,
            Err(reason) => tracing::warn!(run = run_id, %reason, "no recording stored"),
        }
        tx.commit().await?;
        Ok(())
    }
}
