//! Fit of the model to the measurement for every sensor (DESIGN.md,
//! "Driving a machine from telemetry"): the model quantity, linearly
//! interpolated between output rows, against each measured sample within
//! the run.
//!
//! The channel's noise is estimated from its second differences, which
//! cancel a signal that is smooth over three samples: for white noise of
//! standard deviation `s`, `x[i+1] - 2 x[i] + x[i-1]` has standard
//! deviation `s sqrt(6)`, and the median absolute value of a normal
//! variable is `0.6745` of its standard deviation (so steps and valve
//! events, a few samples, do not count). A model follows the machine when
//! its RMS error stays within three noise deviations plus 2 % of the
//! measured range (the solver's tolerance and the rounding of the channel
//! fit in that); otherwise the run's stresses come from a model that does
//! not describe this machine.

use crate::machine::Machine;

use super::duty_cycle::DutyCycle;
use super::output::{SensorFit, Series};

/// Linear interpolation of `(times, values)` at `t`, held constant outside
/// the range (how a model series is compared with samples between its
/// output rows).
pub fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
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

/// Share of the measured range a following model may be off besides the noise.
pub const FIT_RANGE_SHARE: f64 = 0.02;

/// Noise standard deviation of a sampled channel from the median of its
/// absolute second differences (module docs); gaps are skipped.
pub fn noise_sd(values: &[f64]) -> f64 {
    let finite: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let mut d: Vec<f64> = finite.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2] / 0.6745 / 6f64.sqrt()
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
            let noise = noise_sd(&channel.values);
            let (lo, hi) = channel
                .values
                .iter()
                .filter(|x| x.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
            let measured_range = if hi >= lo { hi - lo } else { 0.0 };
            let rms_error = if n > 0 { (sum2 / n as f64).sqrt() } else { 0.0 };
            Some(SensorFit {
                sensor: sensor.id.clone(),
                quantity: q.name.clone(),
                channel: sensor.channel.clone(),
                unit: sensor.unit.suffix().to_string(),
                rms_error,
                max_error: max,
                samples: n,
                noise_sd: noise,
                measured_range,
                follows: rms_error <= 3.0 * noise + FIT_RANGE_SHARE * measured_range,
            })
        })
        .collect()
}
