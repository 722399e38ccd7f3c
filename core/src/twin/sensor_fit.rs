//! Fit of the model to the measurement for every sensor (DESIGN.md,
//! "Driving a machine from telemetry"): the model quantity, linearly
//! interpolated between output rows, against each measured sample within
//! the run.

use crate::machine::Machine;

use super::duty_cycle::DutyCycle;
use super::output::{SensorFit, Series};

/// Linear interpolation of `(times, values)` at `t` (inside the range).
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

/// RMS and largest error of every sensor whose channel the duty cycle has,
/// in the channel's unit; samples that are gaps or lie outside the run are
/// left out.
pub fn sensor_fits(machine: &Machine, duty: &DutyCycle, time_s: &[f64], quantities: &[Series]) -> Vec<SensorFit> {
    let Some(&t_end) = time_s.last() else {
        return Vec::new();
    };
    let eps = 1e-9 * (1.0 + t_end.abs());
    machine
        .sensors
        .iter()
        .filter_map(|sensor| {
            let channel = duty.channel(&sensor.channel)?;
            let q = &machine.quantities[sensor.quantity];
            let series = &quantities[sensor.quantity].values;
            let (mut sum2, mut max, mut n) = (0.0, 0.0f64, 0usize);
            for (&t, &measured) in duty.time_s.iter().zip(&channel.values) {
                if !measured.is_finite() || t < -eps || t > t_end + eps {
                    continue;
                }
                let model_si = interpolate(time_s, series, t) / q.scale;
                let e = sensor.unit.from_si(model_si) - measured;
                sum2 += e * e;
                max = max.max(e.abs());
                n += 1;
            }
            Some(SensorFit {
                sensor: sensor.id.clone(),
                quantity: q.name.clone(),
                channel: sensor.channel.clone(),
                unit: sensor.unit.suffix().to_string(),
                rms_error: if n > 0 { (sum2 / n as f64).sqrt() } else { 0.0 },
                max_error: max,
                samples: n,
            })
        })
        .collect()
}
