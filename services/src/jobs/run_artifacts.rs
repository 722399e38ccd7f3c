//! What a run leaves besides its stress series: the model-vs-measured series
//! of every sensor (the samples `twin::sensor_fits` compares) and the run's
//! Rerun recording.

use hydrotwin_core::machine::Machine;
use hydrotwin_core::twin::{DutyCycle, RunOutput, interpolate};

use crate::recording::{RecordingData, RecordingError, RecordingOptions, RecordingProperties, UpAxis, to_bytes};
use crate::store::{SensorSeries, Store, StoreError, put_recording_in, put_sensor_series_in};

/// Sensor series and recording of one run.
#[derive(Debug)]
pub struct RunArtifacts {
    pub sensors: Vec<SensorSeries>,
    /// The `.rrd` bytes, or why they could not be written.
    pub recording: Result<Vec<u8>, RunRecordingError>,
}

/// The recording of a run could not be written.
#[derive(Debug, thiserror::Error)]
#[error("recording of run {run}: {source}")]
pub struct RunRecordingError {
    pub run: String,
    pub source: RecordingError,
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

/// What a run is of: named in its recording and shown as its properties.
#[derive(Clone, Debug, PartialEq)]
pub struct RunIdentity {
    pub run_id: String,
    pub asset_id: String,
    /// The asset's serial number.
    pub serial: String,
    /// The machine name the asset runs.
    pub machine: String,
    /// Start of the duty cycle, Unix epoch s.
    pub duty_cycle_start_epoch_s: f64,
}

impl RunIdentity {
    /// The recording's name, `MACHINE SERIAL, duty cycle START, run ID`.
    pub fn recording_name(&self) -> String {
        format!(
            "{} {}, duty cycle {}, run {}",
            self.machine,
            self.serial,
            self.duty_cycle_start(),
            self.run_id
        )
    }

    /// The duty cycle's start as an RFC 3339 UTC timestamp.
    fn duty_cycle_start(&self) -> String {
        crate::calendar::timestamp_of_unix_ms((self.duty_cycle_start_epoch_s * 1e3).round() as i64)
    }

    /// Start time and properties of the recording: machine, asset, serial,
    /// run id and duty-cycle start.
    pub fn recording_properties(&self) -> RecordingProperties {
        RecordingProperties {
            start_epoch_s: Some(self.duty_cycle_start_epoch_s),
            values: Vec::new(),
        }
        .with("machine", self.machine.as_str())
        .with("asset_id", self.asset_id.as_str())
        .with("serial", self.serial.as_str())
        .with("run_id", self.run_id.as_str())
        .with("duty_cycle_start", self.duty_cycle_start())
    }
}

/// The run's recording: the machine's structure and series on the `time`
/// timeline, recording id = run id, named after the machine, asset, duty
/// cycle and run, with those as its properties; up against the machine's gravity.
pub fn recording_bytes(run: &RunIdentity, machine: &Machine, output: &RunOutput) -> Result<Vec<u8>, RunRecordingError> {
    let options = RecordingOptions {
        recording_id: Some(run.run_id.clone()),
        up_axis: machine
            .description
            .structure
            .gravity_m_s2
            .map_or(UpAxis::Y, UpAxis::from_gravity),
        ..RecordingOptions::default()
    };
    let mut data = RecordingData::from_run(&run.recording_name(), output).with_layout_of(&machine.description);
    data.properties = run.recording_properties();
    to_bytes(&data, &options).map_err(|source| RunRecordingError {
        run: run.run_id.clone(),
        source,
    })
}

impl RunArtifacts {
    /// The artifacts of a finished simulation.
    pub fn of(run: &RunIdentity, machine: &Machine, duty: &DutyCycle, output: &RunOutput) -> Self {
        RunArtifacts {
            sensors: sensor_series(machine, duty, output),
            recording: recording_bytes(run, machine, output),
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
