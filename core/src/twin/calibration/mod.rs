//! Calibration of a machine's parameters against telemetry (issue "The
//! twin follows the real machine", 2 of 2): friction levels, bulk modulus,
//! flow coefficients, line losses and sensor offsets and gains, as listed in
//! the file's `[[calibration.parameters]]`, fitted to the sensor channels of
//! one or more duty cycles.
//!
//! ```text
//! calibrate(file, duty cycles, options) -> Calibration | CalibrationError
//!   1. each parameter's path is bound to the model ([`crate::machine::calibration::bind`])
//!   2. bounded Levenberg-Marquardt on the noise-weighted sensor residuals and the
//!      priors ([`least_squares`]), the Jacobian from forward sensitivities of the runs
//!      ([`crate::solve::Sensitivities`]); payloads are estimated from the pressures
//!      as in every run, jointly with the parameters where sensor offsets move them
//!   3. estimates, standard errors (inflated by the reduced chi-square when the
//!      misfit exceeds the noise), correlations, warnings for parameters the data
//!      cannot tell apart, and the fit per channel before and after
//!   4. the calibrated file: the estimates at their paths, each parameter's
//!      `estimate` and `standard_error`, and a `[calibration.result]`
//! ```

mod evaluation;
mod least_squares;
mod stress_uncertainty;

use std::time::{Duration, Instant};

use thiserror::Error;

use crate::machine::calibration::{
    Binding, BindingError, CalibrationResultSpec, ChannelFitSpec, PriorSpec, SensorTerm, bind, get,
};
use crate::machine::{Machine, MachineDescription, MachineError};

use super::cancel::CancelFlag;
use super::duty_cycle::DutyCycle;
use super::error::RunError;
pub use evaluation::MIN_SIGMA_SHARE;
use evaluation::{Duty, Problem};
use least_squares::{Bounds, Failure, Settings, minimize};
pub use stress_uncertainty::{propagate, stress_scale_uncertainty};

/// Share of the cost below which a predicted improvement is not pursued:
/// at the solver's default tolerance (rtol 1e-3) the cost of the cmm-lift's
/// 60 s work cycle moves by 0.3-0.5 % between neighbouring parameter
/// values as the step sequence changes (measured in the calibration
/// validation); a step predicted to gain less than about twice that is not
/// pursued (measured: such steps fail to lower the cost in most trials).
const COST_RESOLUTION: f64 = 5e-3;

/// A Gauss-Newton step within this many standard errors in every
/// parameter is taken without a trial: the estimate is then the linear
/// model's minimum, within a fraction of its band of the cost's, and a
/// trial run cannot tell steps that small apart through the adaptive
/// solver's resolution of the cost (about 0.2 % near the optimum on the
/// aerated cmm-lift, several times the decrease such a step predicts).
const UNCHECKED_STEP: f64 = 1.0;

/// Upper bound of a lift's mass, as a share of the payload's rated mass.
const MAX_LIFT_SHARE: f64 = 2.0;

/// How far the fit may move a detected pick-up or set-down, s.
const LIFT_TIME_WINDOW_S: f64 = 0.3;

/// Scale of a lift's times in the fit, s (the detection's resolution).
const LIFT_TIME_SCALE_S: f64 = 0.02;

/// Correlation above which two parameters are reported as not separable.
pub const CORRELATION_WARNING: f64 = 0.95;

/// Settings of a calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrationOptions {
    /// Paths to calibrate, each listed in the file's `[[calibration.parameters]]`
    /// (empty: all of them).
    pub parameters: Vec<String>,
    /// Levenberg-Marquardt iterations before giving up.
    pub max_iterations: usize,
    /// Wall-clock limit of the whole calibration.
    pub wall_time_limit: Option<Duration>,
    /// Raised from outside to stop the calibration within one output row
    /// of its current run ([`CalibrationError::Cancelled`]).
    pub cancel: Option<CancelFlag>,
}

/// Where a calibration is: the iteration needs an unknown number of
/// evaluations (a pass of runs over every duty cycle with their
/// sensitivities), about two per Levenberg-Marquardt iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrationProgress {
    /// Evaluations finished.
    pub evaluations: usize,
    /// The duty cycle being run (index into the calibration's duty cycles).
    pub duty: usize,
    /// Number of duty cycles.
    pub duties: usize,
    /// Share of the current run done.
    pub run_fraction: f64,
}

/// Evaluations a calibration typically needs (measured on the cmm-lift:
/// 4-8), the scale of [`CalibrationProgress::fraction`].
const TYPICAL_EVALUATIONS: f64 = 6.0;

impl CalibrationProgress {
    /// Evaluations done, counting the current one's share.
    pub fn evaluations_done(&self) -> f64 {
        let duties = self.duties.max(1) as f64;
        self.evaluations as f64 + (self.duty as f64 + self.run_fraction.clamp(0.0, 1.0)) / duties
    }

    /// A share of the work done that only grows and reaches 1 only when the
    /// calibration ends: against the typical number of evaluations while
    /// below it, then approaching 1 one evaluation at a time.
    pub fn fraction(&self) -> f64 {
        let done = self.evaluations_done();
        (done / TYPICAL_EVALUATIONS.max(done + 1.0)).min(0.99)
    }
}

impl Default for CalibrationOptions {
    /// All of the file's parameters, 15 iterations, no time limit.
    fn default() -> Self {
        Self {
            parameters: Vec::new(),
            max_iterations: 15,
            wall_time_limit: None,
            cancel: None,
        }
    }
}

/// One parameter's result (file units).
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterEstimate {
    /// Path into the file.
    pub path: String,
    /// The file's value before.
    pub initial: f64,
    /// The estimate.
    pub estimate: f64,
    /// One standard error.
    pub standard_error: f64,
    /// The estimate sits on a bound.
    pub at_bound: bool,
    /// The prior, if any.
    pub prior: Option<PriorSpec>,
}

/// One channel's fit (channel units).
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelFit {
    /// Channel.
    pub channel: String,
    /// Its weight: the noise estimated from the data (floored at 0.1 % of its range).
    pub noise_sd: f64,
    /// RMS error before calibration.
    pub rms_before: f64,
    /// RMS error after.
    pub rms_after: f64,
    /// Samples compared.
    pub samples: usize,
}

/// A lift whose mass was estimated jointly with the parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftEstimate {
    /// Duty cycle.
    pub duty: String,
    /// Payload id.
    pub payload: String,
    /// Start of the pick-up, s (`-inf`: carried from the start).
    pub pick_up_s: f64,
    /// Start of the set-down, s (`inf`: carried to the end).
    pub set_down_s: f64,
    /// The static estimate from the pressures the fit started from, kg.
    pub initial_kg: f64,
    /// The joint estimate, kg.
    pub mass_kg: f64,
    /// Its standard error, kg.
    pub standard_error_kg: f64,
}

/// The result of a calibration.
#[derive(Clone, Debug)]
pub struct Calibration {
    /// Per parameter, in the order calibrated.
    pub parameters: Vec<ParameterEstimate>,
    /// The duty cycles' estimated lifts.
    pub lifts: Vec<LiftEstimate>,
    /// Correlation matrix of the estimates.
    pub correlations: Vec<Vec<f64>>,
    /// Parameters the data cannot tell apart or barely see.
    pub warnings: Vec<String>,
    /// Per channel.
    pub channels: Vec<ChannelFit>,
    /// Iterations taken.
    pub iterations: usize,
    /// Whole runs made.
    pub runs: usize,
    /// Cost (weighted squares and prior) before and after.
    pub cost_before: f64,
    /// After.
    pub cost_after: f64,
    /// The calibrated machine file.
    pub description: MachineDescription,
}

/// Why a calibration failed; the machine file is left as it was.
#[derive(Debug, Error)]
pub enum CalibrationError {
    /// Nothing to calibrate.
    #[error("machine {0} lists no [[calibration.parameters]] to calibrate")]
    NoParameters(String),
    /// A requested path is not among the file's calibration parameters.
    #[error("parameter {path} is not listed in [[calibration.parameters]] (listed: {listed})")]
    NotListed {
        /// The path.
        path: String,
        /// What the file lists.
        listed: String,
    },
    /// The file is not valid.
    #[error(transparent)]
    Machine(#[from] MachineError),
    /// A path cannot be calibrated.
    #[error(transparent)]
    Binding(#[from] BindingError),
    /// No duty cycle records any sensor channel.
    #[error("no duty cycle records a sensor channel of machine {machine} (sensors read: {channels})")]
    NoData {
        /// Machine.
        machine: String,
        /// The channels its sensors read.
        channels: String,
    },
    /// A parameter no recorded channel depends on.
    #[error("no recorded channel observes parameter {path}: its sensitivity is zero over every duty cycle")]
    Unobserved {
        /// The path.
        path: String,
    },
    /// The iteration did not settle.
    #[error("calibration did not converge in {iterations} iterations; last steps in standard errors: {steps}")]
    NotConverged {
        /// Iterations.
        iterations: usize,
        /// `path: step` per parameter.
        steps: String,
    },
    /// The cancel flag was raised.
    #[error("calibration stopped on request")]
    Cancelled,
    /// A run failed.
    #[error("run of duty cycle {duty}: {source}")]
    Run {
        /// The duty cycle's name, or `(all)`.
        duty: String,
        /// The fault.
        source: RunError,
    },
}

/// Calibrates `description` against `duties` (`(name, telemetry)`).
pub fn calibrate(
    description: &MachineDescription,
    duties: &[(String, DutyCycle)],
    options: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    calibrate_observed(description, duties, options, &mut |_| {})
}

/// [`calibrate`], telling `observer` where it is after every step of every run.
pub fn calibrate_observed(
    description: &MachineDescription,
    duties: &[(String, DutyCycle)],
    options: &CalibrationOptions,
    observer: &mut dyn FnMut(CalibrationProgress),
) -> Result<Calibration, CalibrationError> {
    calibrate_inner(description, duties, options, observer).map_err(|e| match e {
        CalibrationError::Run {
            source: RunError::Cancelled { .. },
            ..
        } => CalibrationError::Cancelled,
        other => other,
    })
}

fn calibrate_inner(
    description: &MachineDescription,
    duties: &[(String, DutyCycle)],
    options: &CalibrationOptions,
    observer: &mut dyn FnMut(CalibrationProgress),
) -> Result<Calibration, CalibrationError> {
    let started = Instant::now();
    let machine = Machine::build(description.clone())?;
    let listed = &description.calibration.parameters;
    if listed.is_empty() {
        return Err(CalibrationError::NoParameters(description.name.clone()));
    }
    let specs: Vec<_> = if options.parameters.is_empty() {
        listed.clone()
    } else {
        options
            .parameters
            .iter()
            .map(|p| {
                listed
                    .iter()
                    .find(|s| &s.path == p)
                    .cloned()
                    .ok_or_else(|| CalibrationError::NotListed {
                        path: p.clone(),
                        listed: listed.iter().map(|s| s.path.as_str()).collect::<Vec<_>>().join(", "),
                    })
            })
            .collect::<Result<_, _>>()?
    };
    let bindings = specs
        .iter()
        .map(|s| bind(description, &machine, &s.path))
        .collect::<Result<Vec<_>, _>>()?;
    let theta0: Vec<f64> = specs
        .iter()
        .map(|s| get(description, &s.path))
        .collect::<Result<_, _>>()
        .map_err(BindingError::from)?;
    // runs build the file without its calibration section, whose checks (a
    // value within its bounds) do not apply to the trial values
    let mut bare = description.clone();
    bare.calibration = Default::default();
    let mut problem = Problem {
        description: &bare,
        paths: specs.iter().map(|s| s.path.clone()).collect(),
        bindings,
        duties: duties.iter().map(|(n, d)| Duty::new(n.clone(), d.clone())).collect(),
        channels: Vec::new(),
        deadline: options.wall_time_limit.map(|d| started + d),
        cancel: options.cancel.clone(),
        observer,
        evaluations: 0,
        runs: 0,
        lifts: Vec::new(),
    };
    problem.set_channels(&machine);
    problem.resolve_payloads()?;
    if problem.channels.is_empty() {
        return Err(CalibrationError::NoData {
            machine: description.name.clone(),
            channels: machine
                .sensors
                .iter()
                .map(|s| s.channel.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let bounds: Vec<Bounds> = specs
        .iter()
        .map(|s| Bounds {
            min: s.min,
            max: s.max,
            prior: s.prior.map(|p| (p.mean, p.sd)),
            scale: s
                .prior
                .map_or(0.25 * (s.max - s.min), |p| p.sd.min(0.25 * (s.max - s.min))),
        })
        .collect();
    let settings = Settings {
        max_iterations: options.max_iterations,
        cost_tolerance: 1e-5,
        step_tolerance: 0.05,
        cost_floor: 1.0,
        cost_resolution: COST_RESOLUTION,
        unchecked_step: UNCHECKED_STEP,
    };
    let run_error = |source: RunError| CalibrationError::Run {
        duty: String::from("(all)"),
        source,
    };
    // the estimated lifts' masses join the file's parameters
    let nf = specs.len();
    let mut theta_start: Vec<f64> = theta0.iter().zip(&specs).map(|(v, s)| s.start.unwrap_or(*v)).collect();
    let mut bounds = bounds;
    let lift_count = problem.lifts.len();
    for k in 0..lift_count {
        let l = problem.lifts[k].clone();
        let rated = machine.payloads[l.payload].rated_mass_kg;
        problem.lifts[k].mass_index = theta_start.len();
        theta_start.push(l.lift.mass_kg.clamp(0.0, MAX_LIFT_SHARE * rated));
        bounds.push(Bounds {
            min: 0.0,
            max: MAX_LIFT_SHARE * rated,
            prior: None,
            scale: 0.1 * rated,
        });
        // each time may move by a third of the free time to its neighbours,
        // at most LIFT_TIME_WINDOW_S, so no trial makes lifts overlap
        let same = |j: usize| problem.lifts[j].duty == l.duty && problem.lifts[j].payload == l.payload;
        let before_free = (0..k).rev().find(|&j| same(j)).map_or(f64::INFINITY, |j| {
            l.lift.pick_up_s - (problem.lifts[j].lift.set_down_s + l.transfer_s)
        });
        let after_free = (k + 1..lift_count).find(|&j| same(j)).map_or(f64::INFINITY, |j| {
            problem.lifts[j].lift.pick_up_s - (l.lift.set_down_s + l.transfer_s)
        });
        let carried = l.lift.set_down_s - (l.lift.pick_up_s + l.transfer_s);
        // a finite time becomes a parameter within its window; returns its index
        let mut time_parameter = |at: f64, free: f64| {
            at.is_finite().then(|| {
                let w = LIFT_TIME_WINDOW_S.min(free / 3.0).min(carried / 3.0).max(0.0);
                theta_start.push(at);
                bounds.push(Bounds {
                    min: at - w,
                    max: at + w,
                    prior: None,
                    scale: LIFT_TIME_SCALE_S,
                });
                theta_start.len() - 1
            })
        };
        let pick_up = time_parameter(l.lift.pick_up_s, before_free);
        let set_down = time_parameter(l.lift.set_down_s, after_free);
        problem.lifts[k].pick_up_index = pick_up;
        problem.lifts[k].set_down_index = set_down;
    }
    let mut before = None;
    let mut seen: Vec<(Vec<f64>, Vec<evaluation::ChannelStats>)> = Vec::new();
    let mut minimum = minimize(&theta_start, &bounds, settings, |theta, jac| {
        let r = problem.evaluate(theta, jac);
        if before.is_none() {
            before = Some(problem.channels.clone());
        }
        seen.push((theta.to_vec(), problem.channels.clone()));
        r
    })
    .map_err(|f| match f {
        Failure::Evaluation(e) => e,
        Failure::Unobserved(k) => CalibrationError::Unobserved {
            path: specs
                .get(k)
                .map_or_else(|| format!("lift parameter {}", k - nf), |s| s.path.clone()),
        },
        Failure::NotConverged { iterations, last_step } => CalibrationError::NotConverged {
            iterations,
            steps: specs
                .iter()
                .zip(&last_step)
                .map(|(s, x)| format!("{}: {x:.3}", s.path))
                .collect::<Vec<_>>()
                .join(", "),
        },
    })?;
    // the fit at the optimum: the evaluation that found it
    let after = match seen.iter().rev().find(|(t, _)| t == &minimum.theta) {
        Some((_, c)) => c.clone(),
        None => {
            problem.evaluate(&minimum.theta, false)?;
            problem.channels.clone()
        }
    };
    let before = before.unwrap_or_default();
    let channels: Vec<ChannelFit> = after
        .iter()
        .map(|c| {
            let b = before.iter().find(|x| x.channel == c.channel);
            let rms = |sum2: f64, n: usize| if n > 0 { (sum2 / n as f64).sqrt() } else { 0.0 };
            ChannelFit {
                channel: c.channel.clone(),
                noise_sd: c.sigma,
                rms_before: b.map_or(0.0, |b| rms(b.sum2, b.samples)),
                rms_after: rms(c.sum2, c.samples),
                samples: c.samples,
            }
        })
        .collect();
    let np = specs.len();
    add_level_resolution(&mut minimum.covariance, &problem.bindings, &machine, duties);
    let se_all: Vec<f64> = (0..minimum.theta.len())
        .map(|k| minimum.covariance[(k, k)].max(0.0).sqrt())
        .collect();
    let se = &se_all[..np];
    let lifts: Vec<LiftEstimate> = problem
        .lifts
        .iter()
        .map(|l| {
            let fitted = l.at(&minimum.theta);
            LiftEstimate {
                duty: duties[l.duty].0.clone(),
                payload: machine.payloads[l.payload].id.clone(),
                pick_up_s: fitted.pick_up_s,
                set_down_s: fitted.set_down_s,
                initial_kg: l.lift.mass_kg,
                mass_kg: fitted.mass_kg,
                standard_error_kg: se_all[l.mass_index],
            }
        })
        .collect();
    let correlations: Vec<Vec<f64>> = (0..np)
        .map(|i| {
            (0..np)
                .map(|k| minimum.covariance[(i, k)] / (se[i] * se[k]).max(1e-300))
                .collect()
        })
        .collect();
    let mut warnings = Vec::new();
    for i in 0..np {
        for k in i + 1..np {
            if correlations[i][k].abs() > CORRELATION_WARNING {
                warnings.push(format!(
                    "{} and {} cannot be told apart by these duty cycles (correlation {:.3})",
                    specs[i].path, specs[k].path, correlations[i][k]
                ));
            }
        }
        if let Some(p) = specs[i].prior
            && se[i] > 0.9 * p.sd
        {
            warnings.push(format!(
                "{}: the data barely observe it (standard error {:.4} against the prior's {:.4})",
                specs[i].path, se[i], p.sd
            ));
        }
    }
    let estimates: Vec<ParameterEstimate> = specs
        .iter()
        .enumerate()
        .map(|(k, s)| ParameterEstimate {
            path: s.path.clone(),
            initial: theta0[k],
            estimate: minimum.theta[k],
            standard_error: se[k],
            at_bound: minimum.theta[k] <= s.min || minimum.theta[k] >= s.max,
            prior: s.prior,
        })
        .collect();
    for e in estimates.iter().filter(|e| e.at_bound) {
        warnings.push(format!(
            "{} ends on a bound ({}): widen the bounds or check the model",
            e.path, e.estimate
        ));
    }
    let mut calibrated = problem.description_at(&minimum.theta[..np]).map_err(run_error)?;
    calibrated.calibration = description.calibration.clone();
    for e in &estimates {
        if let Some(spec) = calibrated.calibration.parameters.iter_mut().find(|s| s.path == e.path) {
            spec.estimate = Some(e.estimate);
            // the value at the path is the estimate now: a next fit begins there
            spec.start = None;
            spec.standard_error = Some(e.standard_error);
        }
    }
    calibrated.calibration.result = Some(CalibrationResultSpec {
        duty_cycles: duties.iter().map(|(n, _)| n.clone()).collect(),
        iterations: minimum.iterations,
        cost_before: minimum.cost_before,
        cost_after: minimum.cost,
        channels: channels
            .iter()
            .map(|c| ChannelFitSpec {
                channel: c.channel.clone(),
                noise_sd: c.noise_sd,
                rms_before: c.rms_before,
                rms_after: c.rms_after,
            })
            .collect(),
    });
    // the calibrated file must build like any other
    Machine::build(calibrated.clone())?;
    Ok(Calibration {
        parameters: estimates,
        lifts,
        correlations,
        warnings,
        channels,
        iterations: minimum.iterations,
        runs: problem.runs,
        cost_before: minimum.cost_before,
        cost_after: minimum.cost,
        description: calibrated,
    })
}

/// Adds to each sensor offset's variance the solver's resolution of the
/// level it shifts: the twin's pressures carry the integrator's error of
/// up to `rtol` times their value, a systematic error the noise-based
/// covariance does not see, and an offset, a level itself, cannot be told
/// more closely than that. Counted as a uniform distribution of half-width
/// `rtol` times the channel's mean absolute reading (standard uncertainty
/// `a / sqrt(3)`, JCGM 100:2008, GUM 4.3.7). Measured on the worn cmm-lift:
/// the p_A offset lands 0.027 bar from the truth's with a noise-only
/// standard error of 0.010 bar; the half-width there is 1e-3 of 100 bar.
fn add_level_resolution(
    covariance: &mut nalgebra::DMatrix<f64>,
    bindings: &[Binding],
    machine: &Machine,
    duties: &[(String, DutyCycle)],
) {
    let rtol = machine.description.simulation.rtol;
    for (k, binding) in bindings.iter().enumerate() {
        let Binding::Sensor(SensorTerm::Offset(sensor)) = binding else {
            continue;
        };
        let channel = &machine.sensors[*sensor].channel;
        let (sum, count) = duties
            .iter()
            .filter_map(|(_, d)| d.channel(channel))
            .flat_map(|c| c.values.iter())
            .filter(|v| v.is_finite())
            .fold((0.0, 0usize), |(sum, count), v| (sum + v.abs(), count + 1));
        if count > 0 {
            let half_width = rtol * sum / count as f64;
            covariance[(k, k)] += half_width * half_width / 3.0;
        }
    }
}

/// A run of `description` over `duty` (or its own scenario) with the
/// forward sensitivities of its sensors to the model parameters at `paths`
/// ([`super::RunOutput::sensitivities`], in the order of `paths`), the
/// start state's included.
pub fn sensitivity_run(
    description: &MachineDescription,
    duty: Option<&DutyCycle>,
    paths: &[&str],
) -> Result<super::RunOutput, CalibrationError> {
    let mut machine = Machine::build(description.clone())?;
    let mut parameters = Vec::new();
    for (k, p) in paths.iter().enumerate() {
        match bind(description, &machine, p)? {
            Binding::Model(m) => parameters.push((k, m)),
            Binding::Sensor(_) => {
                return Err(CalibrationError::NotListed {
                    path: p.to_string(),
                    listed: String::from("model parameters only (a sensor's offset or gain has no model sensitivity)"),
                });
            }
        }
    }
    let run_error = |source: RunError| CalibrationError::Run {
        duty: String::from("(scenario)"),
        source,
    };
    let started = Instant::now();
    let (corrected, reports) = super::run::prepare(&mut machine, duty).map_err(run_error)?;
    let data = corrected.as_ref().or(duty);
    let theta: Vec<f64> = paths
        .iter()
        .map(|p| get(description, p))
        .collect::<Result<_, _>>()
        .map_err(BindingError::from)?;
    let owned: Vec<String> = paths.iter().map(|p| p.to_string()).collect();
    let initial =
        evaluation::start_sensitivities(description, &owned, &theta, &machine, data, &parameters).map_err(run_error)?;
    let options = super::RunOptions {
        sensitivities: parameters.into_iter().map(|(_, m)| m).collect(),
        initial_sensitivities: Some(initial),
        ..super::RunOptions::default()
    };
    super::run::run_prepared(&machine, data, reports, &options, &mut |_| {}, started).map_err(run_error)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::builtin;
    use crate::twin::FieldRecipe;

    /// The share done grows with every step, stays below 1 however many
    /// evaluations it takes, and reads a typical calibration's half at half
    /// its evaluations.
    #[test]
    fn progress_only_grows_and_never_reads_done() {
        let at = |evaluations, duty, run_fraction| CalibrationProgress {
            evaluations,
            duty,
            duties: 2,
            run_fraction,
        };
        let mut last = -1.0;
        for e in 0..40 {
            for d in 0..2 {
                for f in [0.0, 0.5, 1.0] {
                    let p = at(e, d, f).fraction();
                    assert!(p >= last && p < 1.0, "{e} {d} {f}: {p} after {last}");
                    last = p;
                }
            }
        }
        assert!((at(3, 0, 0.0).fraction() - 0.5).abs() < 1e-12);
    }

    /// A raised cancel flag stops the calibration in its first run.
    #[test]
    fn a_raised_cancel_flag_stops_the_calibration() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/field/cmm-lift-aerated-1.toml");
        let recipe = FieldRecipe::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
        let nominal = builtin::find("cmm-lift").unwrap().build().unwrap().description;
        let field = recipe.make(&nominal).unwrap();
        let cancel = CancelFlag::new();
        cancel.cancel();
        let options = CalibrationOptions {
            parameters: vec!["fluid.bulk_modulus_mpa".into()],
            cancel: Some(cancel),
            ..CalibrationOptions::default()
        };
        let mut seen = 0;
        let result = calibrate_observed(
            &nominal,
            &[("aerated-1".into(), field.telemetry)],
            &options,
            &mut |_| seen += 1,
        );
        assert!(matches!(result, Err(CalibrationError::Cancelled)), "{result:?}");
        assert!(seen <= 1, "stopped within one output row, told {seen} times");
    }
}
