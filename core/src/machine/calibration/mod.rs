//! `[calibration]` of a machine file: the parameters a calibration may move
//! (a path into the file, bounds, a prior), and what the last calibration
//! found (the estimate is also written at the path itself, so a calibrated
//! file loads like any other). See `docs/calibration.md`.

mod binding;
mod path;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use binding::{Binding, BindingError, SensorTerm, bind};
pub use path::{PathError, get, set};

use super::description::MachineDescription;
use super::fault::Faults;

/// The calibration section.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSpec {
    /// Parameters to calibrate.
    #[serde(default)]
    pub parameters: Vec<CalibrationParameterSpec>,
    /// What the last calibration found (written by `hydrotwin calibrate`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<CalibrationResultSpec>,
}

/// One calibratable parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationParameterSpec {
    /// Path into the file, in the file's units: table keys and array
    /// entries by their `id`, e.g. `fluid.bulk_modulus_mpa`,
    /// `cylinders.lift-cylinder.friction.coulomb_n`,
    /// `hydraulics.components.valve.discharge_coefficient`,
    /// `hydraulics.components.line-3.loss_factor`, `sensors.p-lift-a.offset`.
    pub path: String,
    /// Lower bound (file units).
    pub min: f64,
    /// Upper bound (file units).
    pub max: f64,
    /// Prior knowledge of the value (file units); none: bounds only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior: Option<PriorSpec>,
    /// Where the fit begins (file units, within the bounds); none: the
    /// file's value. For a value whose file figure is a degenerate limit,
    /// such as no free air at all in the oil: an air-free model cavitates
    /// into negative absolute pressure, where the derivative of the
    /// pressures to the first trace of air is that of a vacuum bubble, and
    /// Gauss-Newton steps from zero grow by a factor of a few per iteration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// The last calibration's estimate (also written at `path`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimate: Option<f64>,
    /// Its standard error (one sigma, file units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub standard_error: Option<f64>,
}

/// A normal prior.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PriorSpec {
    /// Mean (file units).
    pub mean: f64,
    /// Standard deviation (file units, > 0).
    pub sd: f64,
}

/// The summary a calibration writes into the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationResultSpec {
    /// The duty cycles it was fitted to.
    pub duty_cycles: Vec<String>,
    /// Gauss-Newton / Levenberg-Marquardt iterations.
    pub iterations: usize,
    /// Weighted sum of squares (data and prior) before.
    pub cost_before: f64,
    /// The same after.
    pub cost_after: f64,
    /// Fit per channel.
    #[serde(default)]
    pub channels: Vec<ChannelFitSpec>,
}

/// The fit of one channel before and after.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ChannelFitSpec {
    /// Channel name (with its unit suffix).
    pub channel: String,
    /// Noise standard deviation used as its weight (channel units).
    pub noise_sd: f64,
    /// RMS error before (channel units).
    pub rms_before: f64,
    /// RMS error after (channel units).
    pub rms_after: f64,
}

/// Checks every parameter: the path exists and holds a number, the bounds
/// are ordered and hold the file's value, a prior has a positive standard
/// deviation and a mean within the bounds.
pub(crate) fn validate(description: &MachineDescription, faults: &mut Faults) {
    for (i, p) in description.calibration.parameters.iter().enumerate() {
        let location = format!("calibration.parameters[{i}] ({})", p.path);
        let value = match get(description, &p.path) {
            Ok(v) => v,
            Err(e) => {
                faults.push(&location, e.to_string());
                continue;
            }
        };
        if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
            faults.push(
                &location,
                format!("bounds must be finite with min < max, got [{}, {}]", p.min, p.max),
            );
            continue;
        }
        if !(p.min..=p.max).contains(&value) {
            faults.push(
                &location,
                format!(
                    "the file's value {value} lies outside the bounds [{}, {}]",
                    p.min, p.max
                ),
            );
        }
        if let Some(start) = p.start
            && !(p.min..=p.max).contains(&start)
        {
            faults.push(
                &location,
                format!("the start {start} lies outside the bounds [{}, {}]", p.min, p.max),
            );
        }
        if let Some(prior) = p.prior {
            if !(prior.sd.is_finite() && prior.sd > 0.0) {
                faults.push(
                    &location,
                    format!("prior.sd must be a positive number, got {}", prior.sd),
                );
            }
            if !(p.min..=p.max).contains(&prior.mean) {
                faults.push(
                    &location,
                    format!(
                        "the bounds [{}, {}] exclude the prior mean {}",
                        p.min, p.max, prior.mean
                    ),
                );
            }
        }
        if description.calibration.parameters[..i].iter().any(|q| q.path == p.path) {
            faults.push(&location, "the path is listed twice".to_string());
        }
    }
}
