//! One evaluation of the calibration problem: the machine file with the
//! trial parameters, a run over every duty cycle (with forward
//! sensitivities when the Jacobian is wanted), and the weighted residual of
//! every sensor sample,
//!
//! ```text
//! r = (y_model(t) - (y_measured - offset) / gain) / sigma_channel
//! ```
//!
//! with the model series interpolated between output rows as in the
//! sensor fits. Model parameters enter through the run's sensitivities;
//! a sensor's offset and gain through the correction of its readings
//! (`dr/d offset = 1 / (gain sigma)`, `dr/d gain = (y - offset) / (gain^2 sigma)`).
//! The run's start state moves with parameters that move the static
//! equilibrium (the bulk modulus through the cylinders' equivalent rods):
//! its sensitivity is the central difference of [`super::super::start_state`]
//! over the parameter (relative step 1e-4; the static solves converge to
//! rounding, so the quotient is good to about 1e-8). Payloads are resolved
//! once per duty cycle and held during a minimisation, so the Jacobian is
//! that of the residual being minimised; the caller estimates them again
//! between minimisations when sensor offsets move them.

use std::time::Instant;

use crate::machine::calibration::{Binding, SensorTerm, set};
use crate::machine::payload::{Lift, lifts_signal};
use crate::machine::{Machine, MachineDescription};
use crate::model::{Interpolation, ModelParameter, ParameterTerm, Signal, SignalId, Weight};
use crate::solve::State;

use super::super::cancel::CancelFlag;
use super::super::duty_cycle::DutyCycle;
use super::super::error::RunError;
use super::super::options::RunOptions;
use super::super::payload::{PayloadReport, PayloadSource};
use super::super::run::{prepare, run_prepared, start_state_prepared};
use super::super::sensor_fit::{interpolate, noise_sd};
use super::least_squares::Residuals;
use super::{CalibrationError, CalibrationProgress};

/// Length of the batches of the covariance (least_squares module docs), s:
/// a few times the pressure transients after a valve event and shorter
/// than a lift.
const BATCH_S: f64 = 2.0;

/// Relative step of the start state's difference quotient.
const START_STEP: f64 = 1e-4;

/// Smallest channel weight as a share of the measured range (a channel
/// without noise is not given an infinite weight).
pub const MIN_SIGMA_SHARE: f64 = 1e-3;

fn build(description: MachineDescription) -> Result<Machine, RunError> {
    let name = description.name.clone();
    Machine::build(description).map_err(|e| RunError::Machine {
        machine: name,
        message: e.to_string(),
    })
}

/// Every payload's mass signal after its resolution, and the run's reports.
type ResolvedPayloads = (Vec<(SignalId, Signal)>, Vec<PayloadReport>);

/// A duty cycle and what is kept between evaluations.
pub(crate) struct Duty {
    pub name: String,
    pub data: DutyCycle,
    /// Payload mass signals from the first resolution (estimated lifts,
    /// load cells), and the reports.
    payloads: Option<ResolvedPayloads>,
}

impl Duty {
    pub fn new(name: String, data: DutyCycle) -> Self {
        Self {
            name,
            data,
            payloads: None,
        }
    }
}

/// A lift whose mass and times are estimated jointly with the file's
/// parameters.
#[derive(Clone, Debug)]
pub(crate) struct LiftParameter {
    /// Index of its duty cycle.
    pub duty: usize,
    /// Index of the payload in the machine.
    pub payload: usize,
    /// Its first estimate (from the pressures, as in every run).
    pub lift: Lift,
    /// The payload's transfer time, s.
    pub transfer_s: f64,
    /// Indices into `theta` of its mass, pick-up and set-down times (the
    /// times only where finite).
    pub mass_index: usize,
    pub pick_up_index: Option<usize>,
    pub set_down_index: Option<usize>,
}

impl LiftParameter {
    /// The lift at `theta`.
    pub fn at(&self, theta: &[f64]) -> Lift {
        Lift {
            mass_kg: theta[self.mass_index],
            pick_up_s: self.pick_up_index.map_or(self.lift.pick_up_s, |i| theta[i]),
            set_down_s: self.set_down_index.map_or(self.lift.set_down_s, |i| theta[i]),
        }
    }
}

/// A channel's weight and running fit.
#[derive(Clone, Debug)]
pub(crate) struct ChannelStats {
    pub channel: String,
    pub sigma: f64,
    pub sum2: f64,
    pub samples: usize,
}

/// The problem: the file, what each parameter is, the duty cycles.
pub(crate) struct Problem<'a> {
    pub description: &'a MachineDescription,
    pub paths: Vec<String>,
    pub bindings: Vec<Binding>,
    pub duties: Vec<Duty>,
    pub channels: Vec<ChannelStats>,
    pub deadline: Option<Instant>,
    /// Raised from outside to stop the calibration within one output row.
    pub cancel: Option<CancelFlag>,
    /// Told after every step of every run.
    pub observer: &'a mut dyn FnMut(CalibrationProgress),
    /// Evaluations (passes over every duty cycle) finished.
    pub evaluations: usize,
    pub runs: usize,
    /// Lift masses estimated jointly, after the file's parameters in `theta`.
    pub lifts: Vec<LiftParameter>,
}

impl Problem<'_> {
    /// The file with `theta` at the parameters' paths.
    pub fn description_at(&self, theta: &[f64]) -> Result<MachineDescription, RunError> {
        let mut d = self.description.clone();
        for (path, value) in self.paths.iter().zip(theta.iter().take(self.paths.len())) {
            d = set(&d, path, *value).map_err(|e| RunError::Machine {
                machine: d.name.clone(),
                message: e.to_string(),
            })?;
        }
        Ok(d)
    }

    /// Resolves every duty cycle's payloads once (from the readings as the
    /// file's sensors correct them) and makes each estimated lift a parameter.
    pub fn resolve_payloads(&mut self) -> Result<(), CalibrationError> {
        let description = self.description_at(&[]).map_err(|source| CalibrationError::Run {
            duty: String::from("(all)"),
            source,
        })?;
        for di in 0..self.duties.len() {
            let tag = |source: RunError| CalibrationError::Run {
                duty: self.duties[di].name.clone(),
                source,
            };
            let mut machine = build(description.clone()).map_err(tag)?;
            let (_, reports) = prepare(&mut machine, Some(&self.duties[di].data)).map_err(tag)?;
            for (pi, report) in reports.iter().enumerate() {
                if report.source != PayloadSource::Estimated {
                    continue;
                }
                for l in &report.lifts {
                    self.lifts.push(LiftParameter {
                        duty: di,
                        payload: pi,
                        lift: Lift {
                            pick_up_s: l.pick_up_s.unwrap_or(f64::NEG_INFINITY),
                            set_down_s: l.set_down_s.unwrap_or(f64::INFINITY),
                            mass_kg: l.mass_kg.max(0.0),
                        },
                        transfer_s: machine.payloads[pi].transfer_s,
                        mass_index: 0,
                        pick_up_index: None,
                        set_down_index: None,
                    });
                }
            }
            let signals = machine
                .payloads
                .iter()
                .map(|p| (p.mass_signal, machine.model.signals.get(p.mass_signal).clone()))
                .collect();
            self.duties[di].payloads = Some((signals, reports));
        }
        Ok(())
    }

    /// Sets the weights of every sensor channel the duty cycles record: the
    /// sensor's `noise_sd` from the file, else the noise estimated from the
    /// data.
    pub fn set_channels(&mut self, machine: &Machine) {
        for sensor in &machine.sensors {
            let mut values = Vec::new();
            for d in &self.duties {
                if let Some(c) = d.data.channel(&sensor.channel) {
                    values.extend(c.values.iter().copied());
                }
            }
            if values.is_empty() || self.channels.iter().any(|c| c.channel == sensor.channel) {
                continue;
            }
            let finite = values.iter().filter(|x| x.is_finite());
            let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
            let range = if hi > lo { hi - lo } else { 1.0 };
            self.channels.push(ChannelStats {
                channel: sensor.channel.clone(),
                sigma: sensor
                    .noise_sd
                    .unwrap_or_else(|| noise_sd(&values).max(MIN_SIGMA_SHARE * range)),
                sum2: 0.0,
                samples: 0,
            });
        }
    }

    /// Residuals (and the Jacobian) at `theta` (the file's parameters, then
    /// the lift masses); also fills the channel fits.
    pub fn evaluate(&mut self, theta: &[f64], jacobian: bool) -> Result<Residuals, CalibrationError> {
        let description = self.description_at(theta).map_err(|source| CalibrationError::Run {
            duty: String::from("(all)"),
            source,
        })?;
        let np = theta.len();
        let nf = self.paths.len();
        for c in &mut self.channels {
            c.sum2 = 0.0;
            c.samples = 0;
        }
        let mut r = Vec::new();
        let mut blocks = Vec::new();
        let mut block_base = 0;
        let mut jac: Vec<Vec<f64>> = vec![Vec::new(); np];
        for di in 0..self.duties.len() {
            let duty_name = self.duties[di].name.clone();
            let tag = |source: RunError| CalibrationError::Run {
                duty: duty_name.clone(),
                source,
            };
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                return Err(tag(RunError::WallTimeExceeded { t_s: 0.0 }));
            }
            let mut machine = build(description.clone()).map_err(tag)?;
            let duty = &self.duties[di];
            let (signals, reports) = duty.payloads.clone().expect("payloads resolved before evaluating");
            let corrected = duty.data.corrected_for(&machine.sensors);
            let data = corrected.as_ref().unwrap_or(&duty.data);
            let names: Vec<String> = machine.sensors.iter().map(|s| s.channel.clone()).collect();
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            data.drive(&mut machine, &names).map_err(tag)?;
            for (id, s) in signals {
                machine.model.signals.set(id, s);
            }
            // this duty's lifts: their masses from theta, and a unit-mass
            // weight signal per lift for its sensitivity
            let mine: Vec<usize> = (0..self.lifts.len()).filter(|&k| self.lifts[k].duty == di).collect();
            let payload_mass = |p: usize, theta: &[f64]| -> Result<Signal, RunError> {
                let lifts: Vec<Lift> = mine
                    .iter()
                    .filter(|&&k| self.lifts[k].payload == p)
                    .map(|&k| self.lifts[k].at(theta))
                    .collect();
                let transfer = machine.payloads[p].transfer_s;
                lifts_signal(&lifts, transfer).map_err(|e| RunError::Machine {
                    machine: machine.description.name.clone(),
                    message: e.to_string(),
                })
            };
            let mut touched: Vec<usize> = mine.iter().map(|&k| self.lifts[k].payload).collect();
            touched.dedup();
            for &p in &touched {
                let signal = payload_mass(p, theta).map_err(tag)?;
                machine.model.signals.set(machine.payloads[p].mass_signal, signal);
            }
            // model parameters of this run: (theta index, parameter)
            let mut model_parameters: Vec<(usize, ModelParameter)> = Vec::new();
            for (k, b) in self.bindings.iter().enumerate() {
                if let Binding::Model(m) = b {
                    model_parameters.push((k, m.clone()));
                }
            }
            if jacobian {
                for &k in &mine {
                    let l = &self.lifts[k];
                    let now = l.at(theta);
                    let payload = &machine.payloads[l.payload];
                    let element = machine.model.element_index(&payload.id).expect("a payload element");
                    let signal_error = |e: String| {
                        tag(RunError::Machine {
                            machine: description.name.clone(),
                            message: e,
                        })
                    };
                    let unit = lifts_signal(&[Lift { mass_kg: 1.0, ..now }], l.transfer_s)
                        .map_err(|e| signal_error(e.to_string()))?;
                    let ramp = |at: f64| {
                        Signal::ramp(at, at + l.transfer_s, 0.0, 1.0, Interpolation::Smoothstep)
                            .map_err(|e| signal_error(e.to_string()))
                    };
                    // dm/dm_k = S_k(t); dm/dt_pick = -m_k dU/dt; dm/dt_set = +m_k dD/dt
                    let mut columns = vec![(
                        l.mass_index,
                        1.0,
                        Weight::Value(machine.model.signals.add(format!("calibration.lift-{k}"), unit)),
                    )];
                    if let Some(i) = l.pick_up_index {
                        let id = machine
                            .model
                            .signals
                            .add(format!("calibration.lift-{k}.pick-up"), ramp(now.pick_up_s)?);
                        columns.push((i, -now.mass_kg, Weight::Rate(id)));
                    }
                    if let Some(i) = l.set_down_index {
                        let id = machine
                            .model
                            .signals
                            .add(format!("calibration.lift-{k}.set-down"), ramp(now.set_down_s)?);
                        columns.push((i, now.mass_kg, Weight::Rate(id)));
                    }
                    for (index, factor, weight) in columns {
                        model_parameters.push((
                            index,
                            ModelParameter {
                                name: format!("{} lift {} of {}", payload.id, k, duty.name),
                                terms: vec![ParameterTerm {
                                    element,
                                    parameter: 0,
                                    factor,
                                    weight: Some(weight),
                                }],
                            },
                        ));
                    }
                }
            }
            let initial = if jacobian && !model_parameters.is_empty() {
                let starts = StartProbe {
                    description: &description,
                    paths: &self.paths,
                    prepared: &machine,
                    data: Some(data),
                };
                Some(
                    model_parameters
                        .iter()
                        .map(|(k, m)| {
                            if *k < nf {
                                starts.file_parameter(*k, theta[*k])
                            } else {
                                // a lift's mass moves the start only when carried from
                                // the start; its times never do (the start is at rest)
                                let w = m.terms[0].weight.expect("a lift weight");
                                let carried = matches!(w, Weight::Value(_)) && w.at(&machine.model.signals, 0.0) > 0.0;
                                let lift = self.lifts.iter().find(|l| l.mass_index == *k);
                                let p = lift.map_or(0, |l| l.payload);
                                starts.lift(carried && lift.is_some(), machine.payloads[p].mass_signal, |delta| {
                                    let mut moved = theta.to_vec();
                                    moved[*k] += delta;
                                    payload_mass(p, &moved)
                                })
                            }
                        })
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(tag)?,
                )
            } else {
                None
            };
            let options = RunOptions {
                sensitivities: if jacobian {
                    model_parameters.iter().map(|(_, m)| m.clone()).collect()
                } else {
                    Vec::new()
                },
                initial_sensitivities: initial,
                wall_time_limit: self.deadline.map(|d| d.saturating_duration_since(Instant::now())),
                cancel: self.cancel.clone(),
                ..RunOptions::default()
            };
            let (evaluations, duties) = (self.evaluations, self.duties.len());
            let observer = &mut *self.observer;
            let out = run_prepared(
                &machine,
                Some(data),
                reports,
                &options,
                &mut |p| {
                    observer(CalibrationProgress {
                        evaluations,
                        duty: di,
                        duties,
                        run_fraction: p.fraction(),
                    })
                },
                Instant::now(),
            )
            .map_err(tag)?;
            self.runs += 1;
            let t_end = *out.time_s.last().unwrap_or(&0.0);
            let this_base = block_base;
            block_base += (t_end / BATCH_S) as usize + 1;
            let eps = 1e-9 * (1.0 + t_end);
            for (si, sensor) in machine.sensors.iter().enumerate() {
                let (Some(raw), Some(ci)) = (
                    duty.data.channel(&sensor.channel),
                    self.channels.iter().position(|c| c.channel == sensor.channel),
                ) else {
                    continue;
                };
                let sigma = self.channels[ci].sigma;
                let q = &machine.quantities[sensor.quantity];
                let series = &out.quantities[sensor.quantity].values;
                let to_channel = |display: f64| sensor.unit.from_si(display / q.scale);
                let zero = to_channel(0.0);
                for (&t, &measured) in duty.data.time_s.iter().zip(&raw.values) {
                    if !measured.is_finite() || t < -eps || t > t_end + eps {
                        continue;
                    }
                    let model = to_channel(interpolate(&out.time_s, series, t));
                    let e = model - sensor.corrected(measured);
                    self.channels[ci].sum2 += e * e;
                    self.channels[ci].samples += 1;
                    r.push(e / sigma);
                    blocks.push(this_base + (t.max(0.0) / BATCH_S) as usize);
                    if !jacobian {
                        continue;
                    }
                    for (k, column) in jac.iter_mut().enumerate() {
                        let d = if let Some(m) = model_parameters.iter().position(|(j, _)| *j == k) {
                            to_channel(interpolate(&out.time_s, &out.sensitivities[si][m], t)) - zero
                        } else if k < nf {
                            match &self.bindings[k] {
                                Binding::Sensor(SensorTerm::Offset(s)) if *s == si => 1.0 / sensor.gain,
                                Binding::Sensor(SensorTerm::Gain(s)) if *s == si => {
                                    (measured - sensor.offset) / (sensor.gain * sensor.gain)
                                }
                                _ => 0.0,
                            }
                        } else {
                            // a lift of another duty cycle
                            0.0
                        };
                        column.push(d / sigma);
                    }
                }
            }
        }
        self.evaluations += 1;
        Ok(Residuals {
            r,
            jacobian: jacobian.then_some(jac),
            blocks,
        })
    }
}

/// The start state of a prepared run, probed for its sensitivities.
struct StartProbe<'a> {
    description: &'a MachineDescription,
    paths: &'a [String],
    prepared: &'a Machine,
    data: Option<&'a DutyCycle>,
}

type StartSensitivity = [Vec<f64>; 3];

impl StartProbe<'_> {
    /// The run's start state for a machine built from `description` with
    /// the prepared machine's signals (payload masses, driven inputs).
    fn start(&self, description: MachineDescription, mass: Option<(SignalId, Signal)>) -> Result<State, RunError> {
        let mut m = build(description)?;
        let names: Vec<String> = self.prepared.sensors.iter().map(|s| s.channel.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        if let Some(data) = self.data {
            data.drive(&mut m, &names)?;
        }
        for p in &self.prepared.payloads {
            m.model
                .signals
                .set(p.mass_signal, self.prepared.model.signals.get(p.mass_signal).clone());
        }
        if let Some((id, s)) = mass {
            m.model.signals.set(id, s);
        }
        start_state_prepared(&m)
    }

    fn quotient(plus: &State, minus: &State, width: f64) -> StartSensitivity {
        let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y) / width).collect();
        [
            diff(&plus.u, &minus.u),
            diff(&plus.v, &minus.v),
            diff(&plus.a, &minus.a),
        ]
    }

    /// By the file's parameter `k` at `value`: central where the file allows
    /// both sides, else one-sided (a value on a validity limit, e.g. the
    /// Coulomb friction at the static level).
    fn file_parameter(&self, k: usize, value: f64) -> Result<StartSensitivity, RunError> {
        let h = START_STEP * value.abs().max(1e-9);
        let at = |v: f64| -> Result<State, RunError> {
            let d = set(self.description, &self.paths[k], v).map_err(|e| RunError::Machine {
                machine: self.description.name.clone(),
                message: e.to_string(),
            })?;
            self.start(d, None)
        };
        Ok(match (at(value + h), at(value - h)) {
            (Ok(p), Ok(m)) => Self::quotient(&p, &m, 2.0 * h),
            (Ok(p), Err(_)) => Self::quotient(&p, &at(value)?, h),
            (Err(_), Ok(m)) => Self::quotient(&at(value)?, &m, h),
            (Err(e), Err(_)) => return Err(e),
        })
    }

    /// By a lift's mass: zero unless the lift is carried at the start, else
    /// the central difference over `mass(delta)` (the payload's signal with
    /// the lift's mass moved by `delta` kg).
    fn lift(
        &self,
        carried: bool,
        signal: SignalId,
        mass: impl Fn(f64) -> Result<Signal, RunError>,
    ) -> Result<StartSensitivity, RunError> {
        let n = self.prepared.model.len();
        if !carried {
            return Ok([vec![0.0; n], vec![0.0; n], vec![0.0; n]]);
        }
        let h = 1.0;
        let plus = self.start(self.description.clone(), Some((signal, mass(h)?)))?;
        let minus = self.start(self.description.clone(), Some((signal, mass(-h)?)))?;
        Ok(Self::quotient(&plus, &minus, 2.0 * h))
    }
}

/// `[du, dv, da]` of the start state by each of the file's model parameters
/// (module docs), for a prepared machine.
pub(crate) fn start_sensitivities(
    description: &MachineDescription,
    paths: &[String],
    theta: &[f64],
    prepared: &Machine,
    data: Option<&DutyCycle>,
    parameters: &[(usize, ModelParameter)],
) -> Result<Vec<[Vec<f64>; 3]>, RunError> {
    let probe = StartProbe {
        description,
        paths,
        prepared,
        data,
    };
    parameters
        .iter()
        .map(|&(k, _)| probe.file_parameter(k, theta[k]))
        .collect()
}
