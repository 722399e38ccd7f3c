//! The payload of each lift of a run (DESIGN.md, "Following the real
//! machine"): from a load cell when the duty cycle records one (averaged
//! over 0.1 s, see [`LOAD_CELL_WINDOW_S`]), estimated
//! from the chamber pressures and strokes otherwise (`force_balance`, then
//! `segments`), or, flagged, from the machine file when neither is
//! possible. The estimated lifts replace the payload's mass signal before
//! the run, so the stresses are those of the payload the machine carried.

mod force_balance;
mod motion;
mod segments;

use thiserror::Error;

use crate::machine::Machine;
use crate::machine::payload::{Lift, lifts_signal};

use super::duty_cycle::DutyCycle;

pub use force_balance::BLOCK_S;
pub use segments::{DETECTION_SHARE, DetectedLift, ForceSample, MEDIAN_WINDOW_S, detect_lifts};

/// Why a payload could not be estimated.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PayloadError {
    /// A channel that the force balance needs is not in the duty cycle.
    #[error("{}", missing_text(cylinder, quantity, channel.as_deref()))]
    MissingChannel {
        /// Cylinder id.
        cylinder: String,
        /// The model quantity the channel must measure.
        quantity: String,
        /// The sensor channel for it, if the machine has one.
        channel: Option<String>,
    },
    /// The machine has no cylinder whose forces carry the payload.
    #[error("the machine has no hydraulic cylinder to weigh the payload with")]
    NoCylinder,
    /// Too few complete samples.
    #[error("only {samples} complete samples of the chamber pressures and strokes")]
    TooFewSamples {
        /// Complete block samples.
        samples: usize,
    },
    /// The force-balance model could not be made.
    #[error("force-balance model: {0}")]
    Model(String),
    /// Its statics did not converge.
    #[error("force-balance statics: {0}")]
    Statics(String),
}

fn missing_text(cylinder: &str, quantity: &str, channel: Option<&str>) -> String {
    match channel {
        Some(c) => format!("cylinder {cylinder}: the duty cycle has no channel {c} ({quantity})"),
        None => format!("cylinder {cylinder}: the machine has no sensor for {quantity}"),
    }
}

/// Where a payload's mass came from in a run.
#[derive(Clone, Debug, PartialEq)]
pub enum PayloadSource {
    /// The machine file (its rated mass or scenario); `reason` says why not
    /// measured or estimated (empty for a run without telemetry).
    File {
        /// Why the file's mass was used.
        reason: String,
    },
    /// A load-cell channel of the duty cycle.
    LoadCell {
        /// Channel name.
        channel: String,
    },
    /// Estimated per lift from chamber pressures and strokes.
    Estimated,
}

/// One lift as reported.
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadLift {
    /// Start of the pick-up, s (`None`: carried from the start).
    pub pick_up_s: Option<f64>,
    /// Start of the set-down, s (`None`: carried to the end).
    pub set_down_s: Option<f64>,
    /// Mass carried, kg.
    pub mass_kg: f64,
    /// Standard error of an estimate, kg (`None` for a measured or given mass).
    pub standard_error_kg: Option<f64>,
    /// Why the estimate is doubtful (negative, beyond twice the rated mass).
    pub flag: Option<String>,
}

/// The payload of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadReport {
    /// Payload id.
    pub payload: String,
    /// Rated mass, kg.
    pub rated_mass_kg: f64,
    /// Where its mass came from.
    pub source: PayloadSource,
    /// Lifts found (estimated) or given (file); empty for a load cell.
    pub lifts: Vec<PayloadLift>,
}

/// Window over which a load cell's reading is averaged into the carried
/// mass, s.
pub const LOAD_CELL_WINDOW_S: f64 = 0.1;

/// The carried mass from a load-cell channel (kg): a moving average of its
/// samples over [`LOAD_CELL_WINDOW_S`], at the samples' own times. A load
/// cell reads the force `m (g + a)`; its noise and the dynamic part are
/// not mass and would shake the model at the logger's rate, while a
/// payload changes over its transfer time (half a second). `None` when the
/// channel has no valid sample or no unit.
fn load_cell_mass(time_s: &[f64], values: &[f64], channel: &str) -> Option<crate::model::Signal> {
    let (_, unit) = crate::units::Unit::split_suffix(channel)?;
    let (mut times, mut masses) = (Vec::with_capacity(time_s.len()), Vec::with_capacity(time_s.len()));
    let (mut lo, mut hi) = (0usize, 0usize);
    for &t in time_s {
        while time_s[lo] < t - 0.5 * LOAD_CELL_WINDOW_S {
            lo += 1;
        }
        while hi < time_s.len() && time_s[hi] <= t + 0.5 * LOAD_CELL_WINDOW_S {
            hi += 1;
        }
        let (sum, n) = values[lo..hi]
            .iter()
            .filter(|v| v.is_finite())
            .fold((0.0, 0usize), |(s, n), v| (s + unit.to_si(*v), n + 1));
        if n > 0 {
            times.push(t);
            masses.push((sum / n as f64).max(0.0));
        }
    }
    crate::model::Signal::table(times, masses, crate::model::Interpolation::Linear).ok()
}

/// Beyond this share of the rated mass an estimate is flagged as absurd.
const ABSURD_SHARE: f64 = 2.0;

fn flag(lift: &DetectedLift, rated: f64, channels: &str) -> Option<String> {
    if lift.mass_kg < 0.0 {
        Some(format!(
            "negative estimate {:.0} kg from {channels}: check the pressure channels' offsets",
            lift.mass_kg
        ))
    } else if lift.mass_kg > ABSURD_SHARE * rated {
        Some(format!(
            "estimate {:.0} kg is more than {ABSURD_SHARE} times the rated {rated:.0} kg (from {channels})",
            lift.mass_kg
        ))
    } else {
        None
    }
}

/// Lifts estimated from a duty cycle, and the channels they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// The lifts found.
    pub lifts: Vec<DetectedLift>,
    /// The chamber-pressure and stroke channels of every cylinder.
    pub channels: Vec<String>,
}

/// Estimates the lifts of payload `index` of `machine` from `duty`.
pub fn estimate_lifts(machine: &Machine, duty: &DutyCycle, index: usize) -> Result<Estimate, PayloadError> {
    let payload = &machine.payloads[index];
    let cylinders = force_balance::cylinder_channels(machine, duty)?;
    let samples = force_balance::force_samples(machine, duty, payload, &cylinders)?;
    Ok(Estimate {
        lifts: detect_lifts(&samples, payload.rated_mass_kg, payload.transfer_s, payload.dynamic),
        channels: cylinders.into_iter().flat_map(|c| c.channels).collect(),
    })
}

/// Decides every payload's mass for a run over `duty` (module docs) and
/// sets the machine's mass signals to it.
pub fn resolve_payloads(machine: &mut Machine, duty: Option<&DutyCycle>) -> Vec<PayloadReport> {
    let mut reports = Vec::new();
    for index in 0..machine.payloads.len() {
        let p = machine.payloads[index].clone();
        let file = |reason: String| PayloadReport {
            payload: p.id.clone(),
            rated_mass_kg: p.rated_mass_kg,
            source: PayloadSource::File { reason },
            lifts: Vec::new(),
        };
        let Some(duty) = duty else {
            reports.push(file(String::new()));
            continue;
        };
        if let Some(channel) = p.load_cell_channel.as_ref().filter(|c| duty.channel(c).is_some()) {
            if let Some(signal) = duty
                .channel(channel)
                .and_then(|c| load_cell_mass(&duty.time_s, &c.values, channel))
            {
                machine.model.signals.set(p.mass_signal, signal);
            }
            reports.push(PayloadReport {
                payload: p.id.clone(),
                rated_mass_kg: p.rated_mass_kg,
                source: PayloadSource::LoadCell {
                    channel: channel.clone(),
                },
                lifts: Vec::new(),
            });
            continue;
        }
        if !p.estimate {
            reports.push(file("estimation is switched off in the machine file".into()));
            continue;
        }
        let (detected, channels) = match estimate_lifts(machine, duty, index) {
            Ok(e) => (e.lifts, e.channels.join(", ")),
            Err(e) => {
                reports.push(file(format!("not estimated: {e}")));
                continue;
            }
        };
        let lifts: Vec<Lift> = detected
            .iter()
            .map(|l| Lift {
                pick_up_s: l.pick_up_s.unwrap_or(f64::NEG_INFINITY),
                set_down_s: l.set_down_s.unwrap_or(f64::INFINITY),
                mass_kg: l.mass_kg.max(0.0),
            })
            .collect();
        match lifts_signal(&lifts, p.transfer_s) {
            Ok(signal) => machine.model.signals.set(p.mass_signal, signal),
            Err(e) => {
                reports.push(file(format!("estimated lifts unusable: {e}")));
                continue;
            }
        }
        reports.push(PayloadReport {
            payload: p.id.clone(),
            rated_mass_kg: p.rated_mass_kg,
            source: PayloadSource::Estimated,
            lifts: detected
                .iter()
                .map(|l| PayloadLift {
                    pick_up_s: l.pick_up_s,
                    set_down_s: l.set_down_s,
                    mass_kg: l.mass_kg,
                    standard_error_kg: Some(l.standard_error_kg),
                    flag: flag(l, p.rated_mass_kg, &channels),
                })
                .collect(),
        });
    }
    reports
}
