//! Field telemetry from a truth run: what a data logger on the real machine
//! would have recorded, for validating the twin against data that the model
//! under test did not make (tests/field/, docs/validation.md).
//!
//! The truth is a run of a machine that differs from the twin's file
//! (another payload per lift, friction, bulk modulus, ...). Its sensors'
//! quantities, linearly interpolated between output rows, are sampled at
//! the logger's rate with jittered sample times, and each sample gets the
//! channel's offset and Gaussian noise; a share of the samples drop out
//! (empty cells). The command channels (valve spools, buttons) are the
//! truth's own input signals at the sample times, as a controller logs the
//! commands it sends. Noise is drawn by the Box-Muller transform from a
//! seeded generator, so a recipe gives the same file every time.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::machine::Machine;
use crate::units::{Dimension, Unit};

use super::duty_cycle::{Channel, DutyCycle};
use super::output::RunOutput;
use super::sensor_fit::interpolate;

/// How the logger and its sensors spoil the truth.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Sample-time jitter: each time moves by up to this much either way, s
    /// (below half the sample period, so times keep their order).
    pub jitter_s: f64,
    /// Standard deviation of pressure noise, bar.
    pub pressure_noise_bar: f64,
    /// Standard deviation of stroke and length noise, mm.
    pub stroke_noise_mm: f64,
    /// Constant offsets of single channels, in the channel's unit.
    pub offsets: Vec<(String, f64)>,
    /// Share of sensor samples missing (0..1).
    pub dropout_share: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SensorModel {
    /// 100 Hz, no jitter, 0.5 bar and 0.05 mm of noise, no offsets or dropouts.
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            jitter_s: 0.0,
            pressure_noise_bar: 0.5,
            stroke_noise_mm: 0.05,
            offsets: Vec::new(),
            dropout_share: 0.0,
            seed: 1,
        }
    }
}

/// A standard normal draw (Box-Muller).
fn normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The telemetry that `sensors` would record of the truth run `truth` of
/// `machine`: its command channels (inputs with a channel, except those in
/// `omit`) and the channels of its sensors.
pub fn field_telemetry(machine: &Machine, truth: &RunOutput, sensors: &SensorModel, omit: &[&str]) -> DutyCycle {
    let mut rng = StdRng::seed_from_u64(sensors.seed);
    let t_end = truth.time_s.last().copied().unwrap_or(0.0);
    let period = 1.0 / sensors.rate_hz;
    let jitter = sensors.jitter_s.min(0.45 * period);
    let count = (t_end / period + 1e-9).floor() as usize + 1;
    let time_s: Vec<f64> = (0..count)
        .map(|k| {
            let t = k as f64 * period;
            if k == 0 || k + 1 == count || jitter == 0.0 {
                t
            } else {
                (t + rng.random_range(-jitter..jitter)).min(t_end)
            }
        })
        .collect();
    let mut channels = Vec::new();
    for input in &machine.inputs {
        let Some(name) = input.channel.as_ref().filter(|c| !omit.contains(&c.as_str())) else {
            continue;
        };
        let Some((_, unit)) = Unit::split_suffix(name) else {
            continue;
        };
        let values = time_s
            .iter()
            .map(|&t| unit.from_si(machine.model.signals.value(input.signal, t)))
            .collect();
        channels.push(Channel {
            name: name.clone(),
            values,
        });
    }
    for sensor in &machine.sensors {
        if omit.contains(&sensor.channel.as_str()) {
            continue;
        }
        let q = &machine.quantities[sensor.quantity];
        let series = &truth.quantities[sensor.quantity].values;
        let offset = sensors
            .offsets
            .iter()
            .find(|(c, _)| c == &sensor.channel)
            .map_or(0.0, |(_, o)| *o);
        let sd = match sensor.unit.dimension() {
            Dimension::Pressure => sensor.unit.from_si(Unit::Bar.to_si(sensors.pressure_noise_bar)),
            Dimension::Length => sensor.unit.from_si(Unit::Millimetre.to_si(sensors.stroke_noise_mm)),
            _ => 0.0,
        };
        let values = time_s
            .iter()
            .map(|&t| {
                let exact = sensor.unit.from_si(interpolate(&truth.time_s, series, t) / q.scale);
                let noisy = exact + offset + sd * normal(&mut rng);
                if rng.random_range(0.0..1.0) < sensors.dropout_share {
                    f64::NAN
                } else {
                    noisy
                }
            })
            .collect();
        channels.push(Channel {
            name: sensor.channel.clone(),
            values,
        });
    }
    DutyCycle { time_s, channels }
}
