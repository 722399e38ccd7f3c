//! The transient solver settings a machine's `[simulation]` section asks for.

use crate::machine::{IntegratorSpec, Machine};
use crate::solve::{
    AdaptiveOptions, FirstOrderScheme, NewtonOptions, Output, SecondOrderScheme, StepControl, Tolerances,
    TransientOptions,
};

/// Scheme, tolerance and largest step from the machine file; output at the
/// given times. Newton stops when its corrections are a tenth of the local
/// error tolerance (increments `0.1 rtol`, scaled residuals `0.01 rtol`, in
/// units of the unknowns' scales): iterating further cannot make the step
/// more accurate than its truncation error (Hairer & Wanner, Solving ODEs
/// II, IV.8, the factor kappa = 0.1).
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
        newton: NewtonOptions {
            tolerances: Tolerances::uniform(0.01 * sim.rtol, 0.1 * sim.rtol, Tolerances::default().energy),
            ..NewtonOptions::default()
        },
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
