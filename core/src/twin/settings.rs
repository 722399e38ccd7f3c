//! The transient solver settings a machine's `[simulation]` section asks for.

use crate::machine::{IntegratorSpec, Machine};
use crate::solve::{AdaptiveOptions, FirstOrderScheme, Output, SecondOrderScheme, StepControl, TransientOptions};

/// Scheme, tolerance and largest step from the machine file; output at the
/// given times.
pub fn transient_options(machine: &Machine, output_times: Vec<f64>) -> TransientOptions {
    let sim = &machine.description.simulation;
    let (second_order, first_order) = match sim.integrator {
        IntegratorSpec::Newmark { alpha } => (SecondOrderScheme::Newmark { alpha }, FirstOrderScheme::FromSecondOrder),
        IntegratorSpec::GeneralizedAlpha {
            rho_inf,
            first_order_rho_inf,
        } => (
            SecondOrderScheme::GeneralizedAlpha { rho_inf },
            FirstOrderScheme::GeneralizedAlpha {
                rho_inf: first_order_rho_inf,
            },
        ),
    };
    TransientOptions {
        second_order,
        first_order,
        step: StepControl::Adaptive(AdaptiveOptions {
            rtol: sim.rtol,
            max_step: sim.max_step_ms * 1e-3,
            ..AdaptiveOptions::default()
        }),
        output: Output::Times(output_times),
        ..TransientOptions::default()
    }
}

/// Output times `0, dt, 2 dt, ...` up to and including `t_end`.
pub(super) fn output_times(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    let mut times: Vec<f64> = (0..=n).map(|i| (i as f64 * dt).min(t_end)).collect();
    if times.last().is_some_and(|&t| t < t_end) {
        times.push(t_end);
    }
    times.dedup();
    times
}
