//! The force balance that payload estimation reads: at each measured
//! configuration, the hydraulic force every cylinder needs to hold the
//! machine without payload, `F0`, and per kg of payload, `G`, against the
//! force its measured chamber pressures give, `F = A_A p_A - A_B p_B`.
//!
//! The machine's structure is solved with every cylinder as a
//! length-controlled rod (seed 000 ch. 2.3.3) whose length follows the
//! measured stroke ([`CylinderModel::StrokeDrivenRods`]), 100 times stiffer
//! than the cylinder's hydraulic stiffness so that the solved configuration
//! is the measured one to within `F / (100 k_h)` (tens of micrometres). The
//! rod's compression is the hydraulic force the structure needs. First the
//! statics without payload at the knots gives the configurations the
//! strokes impose; with [`MachinePayload::dynamic`] their three-point differences in time give the motion's
//! velocities and accelerations (`motion`); then the balance of that motion
//! ([`solve_at_rates`]: inertia as d'Alembert loads), with the payload's
//! mass at zero and at its rated value, gives `F0` and
//! `G = (F_rated - F0) / m_r`, both with the inertia of structure and
//! payload: `F` is affine in the payload's mass for a given motion to
//! within the structure's geometric nonlinearity (its deflection over the
//! levers, about 1e-3 of `G`); without it the rates are zero (the static
//! balance). With it the measured force is also taken less the seal
//! friction of the machine file at the measured stroke speed (steady
//! sliding; none below [`STICK_SPEED_M_S`], where the seal may hold any
//! force up to its static friction). What the knots (0.1 s) cannot follow,
//! the structure ringing after an abrupt start or stop, is what the
//! weighted least squares of `segments` discounts.
//!
//! Samples are block means of the duty cycle over [`BLOCK_S`] (noise falls
//! with the square root of the samples in a block); a block where a
//! needed channel has no valid sample is left out. The structure is solved
//! every fifth block and the needed forces interpolated between.

use crate::coupled::Friction;
use crate::machine::{BuildOptions, CylinderModel, Machine, MachinePayload};
use crate::model::{Interpolation, Signal, SignalId};
use crate::solve::{NewtonOptions, State, StaticOptions, solve_at_rates, solve_static};
use crate::units::Unit;

use super::super::duty_cycle::DutyCycle;
use super::PayloadError;
use super::motion;
use super::segments::ForceSample;

/// Length of the blocks the samples are averaged over, s.
pub const BLOCK_S: f64 = 0.02;

/// Blocks between two static solutions of the structure (0.1 s): the
/// needed forces follow the configuration, which moves little in that
/// time, and are interpolated linearly between these knots.
const KNOT_BLOCKS: usize = 5;

/// The forces at `t`, linearly between the knots' (`knots` increasing).
fn at_time(knots: &[f64], forces: &[Vec<f64>], t: f64) -> Vec<f64> {
    let k = knots.partition_point(|&x| x <= t).clamp(1, knots.len().max(2) - 1);
    if knots.len() < 2 {
        return forces[0].clone();
    }
    let (t0, t1) = (knots[k - 1], knots[k]);
    let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    forces[k - 1]
        .iter()
        .zip(&forces[k])
        .map(|(a, b)| a + w * (b - a))
        .collect()
}

/// What the force balance needs of one cylinder.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CylinderChannels {
    /// Cylinder id.
    pub id: String,
    /// Piston and annulus areas, m^2.
    pub area_a: f64,
    /// Annulus area, m^2.
    pub area_b: f64,
    /// Reference stroke (in the reference geometry), m.
    pub reference_stroke: f64,
    /// Channels of the A and B chamber pressures and of the stroke.
    pub channels: [String; 3],
    /// Its seal friction (the machine file's).
    pub friction: Friction,
}

/// The channels that measure a cylinder's chamber pressures and stroke.
pub(super) fn cylinder_channels(machine: &Machine, duty: &DutyCycle) -> Result<Vec<CylinderChannels>, PayloadError> {
    let channel_of = |quantity: &str| {
        machine
            .sensors
            .iter()
            .find(|s| machine.quantities[s.quantity].name == quantity)
            .map(|s| s.channel.clone())
    };
    let mut out = Vec::new();
    for (spec, c) in machine.description.cylinders.iter().zip(&machine.cylinders) {
        let wanted = [
            format!("p_{}_bar", spec.chamber_a),
            format!("p_{}_bar", spec.chamber_b),
            format!("{}_stroke_mm", c.id),
        ];
        let mut channels = Vec::new();
        for q in &wanted {
            match channel_of(q) {
                Some(ch) if duty.channel(&ch).is_some() => channels.push(ch),
                channel => {
                    return Err(PayloadError::MissingChannel {
                        cylinder: c.id.clone(),
                        quantity: q.clone(),
                        channel,
                    });
                }
            }
        }
        out.push(CylinderChannels {
            id: c.id.clone(),
            area_a: c.geometry.area_a(),
            area_b: c.geometry.area_b(),
            reference_stroke: c.reference_stroke,
            channels: channels.try_into().unwrap_or_else(|_| unreachable!("three channels")),
            friction: spec.friction.to_friction(),
        });
    }
    if out.is_empty() {
        return Err(PayloadError::NoCylinder);
    }
    Ok(out)
}

/// Block means of the needed channels (SI): times and, per block, the
/// cylinders' `[p_A, p_B, stroke]`.
fn blocks(duty: &DutyCycle, cylinders: &[CylinderChannels]) -> (Vec<f64>, Vec<Vec<[f64; 3]>>) {
    let columns: Vec<[(&[f64], Unit); 3]> = cylinders
        .iter()
        .map(|c| {
            c.channels.clone().map(|name| {
                let ch = duty.channel(&name).map_or(&[][..], |x| x.values.as_slice());
                let unit = Unit::split_suffix(&name).map_or(Unit::Pascal, |(_, u)| u);
                (ch, unit)
            })
        })
        .collect();
    let t = &duty.time_s;
    let (mut times, mut values) = (Vec::new(), Vec::new());
    let mut start = 0;
    while start < t.len() {
        let mut end = start + 1;
        while end < t.len() && t[end] - t[start] < BLOCK_S {
            end += 1;
        }
        let mean = |col: &[f64], unit: Unit| {
            let (sum, n) = col[start..end]
                .iter()
                .filter(|x| x.is_finite())
                .fold((0.0, 0usize), |(s, n), x| (s + unit.to_si(*x), n + 1));
            (n > 0).then(|| sum / n as f64)
        };
        let row: Option<Vec<[f64; 3]>> = columns
            .iter()
            .map(|c| Some([mean(c[0].0, c[0].1)?, mean(c[1].0, c[1].1)?, mean(c[2].0, c[2].1)?]))
            .collect();
        if let Some(row) = row {
            times.push(t[start..end].iter().sum::<f64>() / (end - start) as f64);
            values.push(row);
        }
        start = end;
    }
    (times, values)
}

/// The force balance of `payload` at every block of the duty cycle.
pub(super) fn force_samples(
    machine: &Machine,
    duty: &DutyCycle,
    payload: &MachinePayload,
    cylinders: &[CylinderChannels],
) -> Result<Vec<ForceSample>, PayloadError> {
    let (times, values) = blocks(duty, cylinders);
    if times.len() < 3 {
        return Err(PayloadError::TooFewSamples { samples: times.len() });
    }
    let options = BuildOptions {
        cylinders: CylinderModel::StrokeDrivenRods,
    };
    let mut rods =
        Machine::build_with(machine.description.clone(), &options).map_err(|e| PayloadError::Model(e.to_string()))?;
    // the machine's signals as this run has them (telemetry, other payloads), by name
    for k in 0..rods.model.signals.len() {
        let id = SignalId(k);
        if let Some(own) = machine.model.signals.find(rods.model.signals.name(id)) {
            let signal = machine.model.signals.get(own).clone();
            rods.model.signals.set(id, signal);
        }
    }
    for (k, c) in cylinders.iter().enumerate() {
        let extension: Vec<f64> = values.iter().map(|row| row[k][2] - c.reference_stroke).collect();
        let id: SignalId = rods
            .cylinders
            .iter()
            .find(|r| r.id == c.id)
            .and_then(|r| r.stroke_signal)
            .ok_or_else(|| PayloadError::Model(format!("stroke-driven rod of {} missing", c.id)))?;
        let signal = Signal::table(times.clone(), extension, Interpolation::Linear)
            .map_err(|e| PayloadError::Model(e.to_string()))?;
        rods.model.signals.set(id, signal);
    }
    let mass_signal = rods
        .payloads
        .iter()
        .find(|p| p.id == payload.id)
        .map(|p| p.mass_signal)
        .ok_or_else(|| PayloadError::Model(format!("payload {} missing", payload.id)))?;
    let elements: Vec<usize> = cylinders
        .iter()
        .map(|c| {
            rods.cylinders
                .iter()
                .find(|r| r.id == c.id)
                .map(|r| r.element)
                .ok_or_else(|| PayloadError::Model(format!("rod of {} missing", c.id)))
        })
        .collect::<Result<_, _>>()?;
    let options = StaticOptions {
        newton: NewtonOptions {
            max_iterations: 50,
            modified: false,
            line_search: false,
            ..NewtonOptions::default()
        },
        ..StaticOptions::default()
    };
    // statics at knots every KNOT_BLOCKS blocks (and the last block),
    // interpolated linearly in time to the blocks between
    let knots: Vec<f64> = (0..times.len())
        .step_by(KNOT_BLOCKS)
        .chain(std::iter::once(times.len() - 1))
        .map(|i| times[i])
        .fold(Vec::new(), |mut v, t| {
            if v.last() != Some(&t) {
                v.push(t);
            }
            v
        });
    // the configurations at the measured strokes without payload (statics),
    // their rates (the motion the strokes impose), and the balance of that
    // motion without and with the rated payload (inertia as loads)
    let forces_of = |rods: &Machine, s: &State| -> Vec<f64> {
        elements
            .iter()
            .map(|&e| -rods.model.element_outputs(e, s.t, &s.u, &s.v, &s.a)[0])
            .collect()
    };
    let at_blocks =
        |forces: &[Vec<f64>]| -> Vec<Vec<f64>> { times.iter().map(|&t| at_time(&knots, forces, t)).collect() };
    let statics = |rods: &mut Machine, mass: f64| -> Result<Vec<State>, PayloadError> {
        rods.model.signals.set(mass_signal, Signal::constant(mass));
        let start = State::at_rest(knots[0], rods.initial.u.clone());
        let mut states = Vec::with_capacity(knots.len());
        solve_static(&rods.model, &start, &knots, &options, |s| states.push(s.clone()))
            .map_err(|e| PayloadError::Statics(e.to_string()))?;
        Ok(states)
    };
    let empty_statics = statics(&mut rods, 0.0)?;
    let (empty, rated) = if payload.dynamic {
        // the motion the strokes impose, and its balance without and with the payload
        let configurations: Vec<Vec<f64>> = empty_statics.into_iter().map(|s| s.u).collect();
        let moving = motion::states_with_rates(&rods.model, &knots, &configurations);
        let mut balance = |mass: f64| -> Result<Vec<Vec<f64>>, PayloadError> {
            rods.model.signals.set(mass_signal, Signal::constant(mass));
            let mut levels = moving.clone();
            solve_at_rates(&rods.model, &mut levels, &options.newton)
                .map_err(|e| PayloadError::Statics(e.to_string()))?;
            Ok(at_blocks(
                &levels.iter().map(|s| forces_of(&rods, s)).collect::<Vec<_>>(),
            ))
        };
        (balance(0.0)?, balance(payload.rated_mass_kg)?)
    } else {
        let empty: Vec<Vec<f64>> = empty_statics.iter().map(|s| forces_of(&rods, s)).collect();
        let rated: Vec<Vec<f64>> = statics(&mut rods, payload.rated_mass_kg)?
            .iter()
            .map(|s| forces_of(&rods, s))
            .collect();
        (at_blocks(&empty), at_blocks(&rated))
    };
    let velocities: Vec<Vec<f64>> = (0..cylinders.len())
        .map(|k| stroke_rates(&times, &values.iter().map(|row| row[k][2]).collect::<Vec<_>>()))
        .collect();
    Ok(times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let measured = cylinders.iter().enumerate().map(|(k, c)| {
                let [p_a, p_b, _] = values[i][k];
                let v = velocities[k][i];
                let sliding = smoothstep(v.abs() / STICK_SPEED_M_S);
                let friction = if payload.dynamic {
                    (1.0 + c.friction.pressure_coefficient() * (p_a + p_b)) * c.friction.steady_force(v)
                } else {
                    0.0
                };
                c.area_a * p_a - c.area_b * p_b - sliding * friction
            });
            ForceSample {
                t,
                excess_n: measured.zip(&empty[i]).map(|(f, f0)| f - f0).collect(),
                per_kg: rated[i]
                    .iter()
                    .zip(&empty[i])
                    .map(|(f1, f0)| (f1 - f0) / payload.rated_mass_kg)
                    .collect(),
            }
        })
        .collect())
}

/// Below this stroke speed the seal is taken as sticking, m/s: it then
/// holds any force up to its static friction, which the balance cannot
/// tell from the payload, and is left out (blended in by a smoothstep up to
/// this speed).
const STICK_SPEED_M_S: f64 = 0.005;

fn smoothstep(x: f64) -> f64 {
    let s = x.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Stroke rates at the blocks, m/s: central differences over
/// [`KNOT_BLOCKS`] blocks each side (one-sided at the ends), so the
/// strokes' noise over the 0.2 s between the two is a fraction of a mm/s.
fn stroke_rates(times: &[f64], strokes: &[f64]) -> Vec<f64> {
    let last = times.len().saturating_sub(1);
    (0..times.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(KNOT_BLOCKS), (i + KNOT_BLOCKS).min(last));
            if b > a {
                (strokes[b] - strokes[a]) / (times[b] - times[a])
            } else {
                0.0
            }
        })
        .collect()
}
