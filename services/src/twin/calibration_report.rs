//! What a calibration found, as the API, the dashboard and `hydrotwin
//! calibrate --format json` report it (`core::twin::calibration::Calibration`
//! without the machine file).

use hydrotwin_core::twin::calibration::Calibration;
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One parameter's estimate, in the unit of its field in the machine file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct ParameterReport {
    /// Path into the machine file.
    pub path: String,
    /// Value before the calibration.
    pub initial: f64,
    pub estimate: f64,
    /// One standard error of the estimate.
    pub standard_error: f64,
    /// The estimate ended on a bound.
    pub at_bound: bool,
    /// The prior's mean and standard deviation, when the file gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_sd: Option<f64>,
}

/// A sensor channel's fit before and after, in the channel's unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct ChannelFitReport {
    pub channel: String,
    /// The weight's noise: the sensor's `noise_sd`, else estimated from the data.
    pub noise_sd: f64,
    pub rms_before: f64,
    pub rms_after: f64,
    pub samples: usize,
}

/// A lift estimated jointly with the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct LiftReport {
    /// The duty cycle (its id in the service, its file in the CLI).
    pub duty_cycle: String,
    pub payload: String,
    /// Start of the pick-up and of the set-down, s from the duty cycle's start (absent: before it began, after it ended).
    pub pick_up_s: Option<f64>,
    pub set_down_s: Option<f64>,
    pub mass_kg: f64,
    pub standard_error_kg: f64,
    /// The static estimate it started from.
    pub initial_kg: f64,
}

/// A calibration's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct CalibrationReport {
    /// Levenberg-Marquardt iterations.
    pub iterations: usize,
    /// Runs of the machine it took.
    pub runs: usize,
    /// Noise-weighted sum of squares (and priors) before and after.
    pub cost_before: f64,
    pub cost_after: f64,
    pub parameters: Vec<ParameterReport>,
    /// Correlations of the estimates, in the order of `parameters`.
    pub correlations: Vec<Vec<f64>>,
    /// Parameters the data cannot tell apart, barely observe, or that end on a bound.
    pub warnings: Vec<String>,
    pub channels: Vec<ChannelFitReport>,
    pub lifts: Vec<LiftReport>,
    /// Per hot spot, the relative standard uncertainty of its stress scale
    /// that the estimates leave (`core::twin::calibration::stress_scale_uncertainty`),
    /// the life band's u_cal; absent when not computed.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub stress_scale_uncertainty: BTreeMap<String, f64>,
}

impl CalibrationReport {
    /// The report of `c`.
    pub fn of(c: &Calibration) -> Self {
        let finite = |t: f64| t.is_finite().then_some(t);
        CalibrationReport {
            iterations: c.iterations,
            runs: c.runs,
            cost_before: c.cost_before,
            cost_after: c.cost_after,
            parameters: c
                .parameters
                .iter()
                .map(|p| ParameterReport {
                    path: p.path.clone(),
                    initial: p.initial,
                    estimate: p.estimate,
                    standard_error: p.standard_error,
                    at_bound: p.at_bound,
                    prior_mean: p.prior.map(|q| q.mean),
                    prior_sd: p.prior.map(|q| q.sd),
                })
                .collect(),
            correlations: c.correlations.clone(),
            warnings: c.warnings.clone(),
            channels: c
                .channels
                .iter()
                .map(|f| ChannelFitReport {
                    channel: f.channel.clone(),
                    noise_sd: f.noise_sd,
                    rms_before: f.rms_before,
                    rms_after: f.rms_after,
                    samples: f.samples,
                })
                .collect(),
            lifts: c
                .lifts
                .iter()
                .map(|l| LiftReport {
                    duty_cycle: l.duty.clone(),
                    payload: l.payload.clone(),
                    pick_up_s: finite(l.pick_up_s),
                    set_down_s: finite(l.set_down_s),
                    mass_kg: l.mass_kg,
                    standard_error_kg: l.standard_error_kg,
                    initial_kg: l.initial_kg,
                })
                .collect(),
            stress_scale_uncertainty: BTreeMap::new(),
        }
    }
}
