//! The shared check of an element's energy outputs ([`EnergyTerm`]) against
//! its own residual: at a state, the port power
//!
//! ```text
//! P_port = sum over node-pressure rows of R_i p_i + sum over mechanical rows of R_i v_i
//! ```
//!
//! must equal `-supplied + losses + compression + d/dt(energies)`, the
//! energy rates taken by central differences along the motion
//! `(u + h v, v + h a)`. Elements whose internal-state rows enter the
//! identity (an inertial orifice's flow) are checked at states where those
//! rows hold.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use super::element::{Element, EvalContext, LocalContribution, LocalState};
use super::energy::EnergyTerm;
use super::jacobian_check::StateBox;
use super::signal::Signals;

/// What a local unknown's residual row means for the port power.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortRow {
    /// A node pressure: the row is minus the flow into the node, weight `p`.
    Pressure,
    /// A mechanical displacement or rotation: the row is a generalised
    /// force, weight the rate `v`.
    Mechanical,
    /// An internal state or algebraic unknown: no port power.
    Internal,
}

/// Port power of an element at a local state, W.
pub fn port_power(element: &dyn Element, ctx: &EvalContext, state: &LocalState, rows: &[PortRow]) -> f64 {
    let n = element.unknowns().len();
    let mut out = LocalContribution::new(n);
    element.evaluate_residual(ctx, state, &mut out);
    rows.iter()
        .enumerate()
        .map(|(i, r)| match r {
            PortRow::Pressure => out.residual[i] * state.u[i],
            PortRow::Mechanical => out.residual[i] * state.v[i],
            PortRow::Internal => 0.0,
        })
        .sum()
}

/// `-supplied + losses + compression + d/dt(energies)` from the element's
/// outputs at a state (energy rates by central differences with time step `h`), W.
pub fn reported_power(element: &dyn Element, ctx: &EvalContext, state: &LocalState, h: f64) -> f64 {
    let specs = element.output_specs();
    let terms: Vec<Option<EnergyTerm>> = specs.iter().map(EnergyTerm::of).collect();
    let outputs = |u: &[f64], v: &[f64]| {
        let mut out = vec![0.0; specs.len()];
        element.outputs(ctx, &LocalState { u, v, a: state.a }, &mut out);
        out
    };
    let now = outputs(state.u, state.v);
    let shifted = |sign: f64| {
        let u: Vec<f64> = state.u.iter().zip(state.v).map(|(u, v)| u + sign * h * v).collect();
        let v: Vec<f64> = state.v.iter().zip(state.a).map(|(v, a)| v + sign * h * a).collect();
        outputs(&u, &v)
    };
    let (plus, minus) = (shifted(1.0), shifted(-1.0));
    let mut p = 0.0;
    for (k, term) in terms.iter().enumerate() {
        match term {
            Some(EnergyTerm::SuppliedPower) => p -= now[k],
            Some(EnergyTerm::PowerLoss | EnergyTerm::CompressionPower) => p += now[k],
            Some(EnergyTerm::TransferPower) | None => {}
            Some(_) => p += (plus[k] - minus[k]) / (2.0 * h),
        }
    }
    p
}

/// Checks the identity at `samples` random states of `ranges` (seed `seed`),
/// `prepare` may adjust each state (make internal rows hold). The error
/// allowed is `rel_tol` times the largest of `|P_port|` and the terms'
/// magnitudes. Returns the worst relative error, or a message naming the
/// element and the state.
#[allow(clippy::too_many_arguments)]
pub fn check_power_balance(
    element: &dyn Element,
    signals: &Signals,
    rows: &[PortRow],
    ranges: &StateBox,
    samples: usize,
    seed: u64,
    rel_tol: f64,
    mut prepare: impl FnMut(&mut [f64], &mut [f64], &mut [f64]),
) -> Result<f64, String> {
    let n = element.unknowns().len();
    if rows.len() != n || ranges.u.len() != n {
        return Err(format!(
            "{}: {} rows / {} ranges for {n} unknowns",
            element.name(),
            rows.len(),
            ranges.u.len()
        ));
    }
    let ctx = EvalContext { t: 0.0, signals };
    let mut rng = StdRng::seed_from_u64(seed);
    let draw = |rng: &mut StdRng, r: &[(f64, f64)]| -> Vec<f64> {
        r.iter()
            .map(|&(lo, hi)| if hi > lo { rng.random_range(lo..hi) } else { lo })
            .collect()
    };
    let mut worst: f64 = 0.0;
    for sample in 0..samples {
        let (mut u, mut v, mut a) = (
            draw(&mut rng, &ranges.u),
            draw(&mut rng, &ranges.v),
            draw(&mut rng, &ranges.a),
        );
        prepare(&mut u, &mut v, &mut a);
        let state = LocalState { u: &u, v: &v, a: &a };
        let port = port_power(element, &ctx, &state, rows);
        let reported = reported_power(element, &ctx, &state, 1e-6);
        let scale = port.abs().max(reported.abs()).max(1e-300);
        let err = (port - reported).abs() / scale;
        worst = worst.max(err);
        if err > rel_tol {
            return Err(format!(
                "{}: port power {port:.9e} W but the outputs give {reported:.9e} W (sample {sample}, seed {seed}, \
                 u {u:?}, v {v:?}, a {a:?})",
                element.name()
            ));
        }
    }
    Ok(worst)
}
