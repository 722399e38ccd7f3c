//! Step response of the proportional valve's spool (seed 003 valve
//! dynamics: saturation, transport delay, second order) against the closed
//! form of `x'' + 2 zeta omega x' + omega^2 x = omega^2 sat(u(t - tau))` for a
//! step `u = c H(t - t0)` (Ogata, Modern Control Engineering, 5.3, underdamped):
//!
//! `x = c_sat (1 - exp(-zeta omega t') (cos(omega_d t') + zeta / sqrt(1 - zeta^2) sin(omega_d t')))`,
//! `t' = t - t0 - tau`, `omega_d = omega sqrt(1 - zeta^2)`;
//!
//! and of the Padé delays' step responses (see [`crate::hyd::pade_delay`]).

use crate::hyd::directional_valve::{Centre, DirectionalValveParams, PortOpenings};
use crate::hyd::fluid::Fluid;
use crate::hyd::orifice::{CD_SHARP, OrificeLaw};
use crate::hyd::proportional_valve::{CommandDelay, ProportionalValve, nominal_area};
use crate::hyd::smooth::OpeningTable;
use crate::hyd::spool::SpoolResponse;
use crate::model::jacobian_check::{JacobianCheck, StateBox, check_jacobians};
use crate::model::{Field, Interpolation, Model, Order, Prescribed, Signal, Signals, UnknownId};
use crate::solve::{FirstOrderScheme, SecondOrderScheme, State, StepControl, TransientOptions, solve_transient};

const OMEGA: f64 = 94.0;
const ZETA: f64 = 0.6;
const TAU: f64 = 0.02;
const T0: f64 = 0.01;

fn law() -> OrificeLaw {
    OrificeLaw::new("pv", &Fluid::seed000_table1(), CD_SHARP, 6e-3, 10.0).unwrap()
}

/// Tabled relative openings of seed 003's kind (P-A, B-T rising for x > 0; P-B, A-T for x < 0).
fn params() -> DirectionalValveParams {
    let rising = |c: &str| OpeningTable::new(c, vec![0.05, 0.3, 0.7, 1.0], vec![0.0, 0.15, 0.6, 1.0]).unwrap();
    let falling = |c: &str| OpeningTable::new(c, vec![-1.0, -0.7, -0.3, -0.05], vec![1.0, 0.6, 0.15, 0.0]).unwrap();
    let area = nominal_area("pv", &law(), 40.0 / 60_000.0, 35e5).unwrap();
    DirectionalValveParams {
        law: law(),
        areas: [area; 4],
        leakage: 1e-9,
        openings: PortOpenings::Tables {
            pa: Box::new(rising("pa")),
            bt: Box::new(rising("bt")),
            pb: Box::new(falling("pb")),
            at: Box::new(falling("at")),
        },
        centre: Centre::Closed,
        spool: SpoolResponse {
            omega: OMEGA,
            zeta: ZETA,
            delay: TAU,
            min: -1.0,
            max: 1.0,
        },
    }
}

/// The valve alone with its ports held at fixed pressures; returns the
/// model, the spool position unknown and the valve's element index.
fn valve_model(delay: CommandDelay, step: f64) -> (Model, UnknownId, usize) {
    let mut m = Model::new();
    let ports: Vec<UnknownId> = ["p", "t", "a", "b"]
        .iter()
        .map(|n| m.unknowns.add(format!("pv.{n}"), Order::First, Field::Pressure, 1e5))
        .collect();
    let x = m.unknowns.add("pv.x", Order::First, Field::Spool, 0.1);
    let v = m.unknowns.add("pv.v", Order::First, Field::Spool, 10.0);
    let states: Vec<UnknownId> = match delay {
        CommandDelay::Shift => vec![],
        CommandDelay::Pade(k) => (0..k)
            .map(|i| m.unknowns.add(format!("pv.delay{i}"), Order::First, Field::Spool, 0.1))
            .collect(),
    };
    let sig = m.signals.add(
        "spool_cmd",
        Signal::table(vec![0.0, T0], vec![0.0, step], Interpolation::Step).unwrap(),
    );
    let valve = ProportionalValve::new(
        "pv",
        [ports[0], ports[1], ports[2], ports[3]],
        [x, v],
        &states,
        sig,
        params(),
        delay,
    )
    .unwrap();
    let e = m.add_element(Box::new(valve)).unwrap();
    for (id, p) in ports.iter().zip([150e5, 0.0, 60e5, 20e5]) {
        m.prescribe(*id, Prescribed::Constant(p)).unwrap();
    }
    (m, x, e)
}

fn trapezoidal(h: f64) -> TransientOptions {
    TransientOptions {
        second_order: SecondOrderScheme::Newmark { alpha: 0.0 },
        first_order: FirstOrderScheme::Theta { theta: 0.5 },
        step: StepControl::Fixed(h),
        ..TransientOptions::default()
    }
}

fn second_order_step(t: f64) -> f64 {
    let tp = t - T0 - TAU;
    if tp <= 0.0 {
        return 0.0;
    }
    let root = (1.0 - ZETA * ZETA).sqrt();
    let wd = OMEGA * root;
    1.0 - (-ZETA * OMEGA * tp).exp() * ((wd * tp).cos() + ZETA / root * (wd * tp).sin())
}

/// Index of the valve's `command` output.
fn command_output(m: &Model, e: usize) -> usize {
    m.elements()[e]
        .output_specs()
        .iter()
        .position(|s| s.name == "command")
        .unwrap()
}

/// A step command of 1.5 saturates to 1 and reaches the spool `tau` later:
/// the spool follows the closed form within 5e-4 (trapezoidal rule, h = 1e-5:
/// the step enters half a step late, `max|x'| h / 2 = 3e-4`, plus `(omega h)^2` terms).
#[test]
fn saturated_delayed_step_follows_the_second_order_closed_form() {
    let (m, x, e) = valve_model(CommandDelay::Shift, 1.5);
    let mut worst: f64 = 0.0;
    let n = m.len();
    let command = command_output(&m, e);
    solve_transient(&m, &State::zeros(n, 0.0), 0.15, &trapezoidal(1e-5), |s| {
        worst = worst.max((s.u[x.0] - second_order_step(s.t)).abs());
        // the command output reports the saturated, delayed command
        let out = m.element_outputs(e, s.t, &s.u, &s.v, &s.a);
        let expected = if s.t >= T0 + TAU { 1.0 } else { 0.0 };
        assert!((out[command] - expected).abs() < 1e-12 || (s.t - T0 - TAU).abs() < 1e-9);
    })
    .unwrap();
    assert!(worst < 5e-4, "worst deviation {worst}");
}

/// Padé delays: the command reaching the spool follows the approximants'
/// step responses (order 1: `1 - 2 exp(-2 t'/tau)`, order 2:
/// `1 - 4 sqrt 3 exp(-3 t'/tau) sin(sqrt 3 t'/tau)`, `t' = t - t0`) within
/// 1.2 `|y'(0+)| h / 2` (trapezoidal, h = 1e-5: the step enters half a step
/// late; `|y'(0+)|` = 4/tau and 12/tau, bounds 1e-3 and 3e-3), and the spool
/// settles at the command 1.
#[test]
fn pade_delays_follow_their_step_responses_and_settle_at_the_command() {
    for order in [1usize, 2] {
        let (m, x, e) = valve_model(CommandDelay::Pade(order), 1.0);
        let n = m.len();
        let mut worst: f64 = 0.0;
        let mut last = 0.0;
        let command = command_output(&m, e);
        solve_transient(&m, &State::zeros(n, 0.0), 0.2, &trapezoidal(1e-5), |s| {
            let tp = s.t - T0;
            if tp > 1e-4 {
                let exact = if order == 1 {
                    1.0 - 2.0 * (-2.0 * tp / TAU).exp()
                } else {
                    let r3 = 3f64.sqrt();
                    1.0 - 4.0 * r3 * (-3.0 * tp / TAU).exp() * (r3 * tp / TAU).sin()
                };
                let y = m.element_outputs(e, s.t, &s.u, &s.v, &s.a)[command];
                worst = worst.max((y - exact).abs());
            }
            last = s.u[x.0];
        })
        .unwrap();
        let slope = if order == 1 { 4.0 / TAU } else { 12.0 / TAU };
        assert!(worst < 1.2 * slope * 1e-5 / 2.0, "order {order}: worst {worst}");
        assert!((last - 1.0).abs() < 1e-3, "order {order}: spool at {last}");
    }
}

/// The nominal-flow sizing gives the nominal flow at the nominal pressure
/// drop through a fully open path (turbulent law `Q = Cd A sqrt(2 dp / rho)`).
#[test]
fn nominal_area_passes_the_nominal_flow() {
    let law = law();
    let q_n = 40.0 / 60_000.0;
    let a = nominal_area("pv", &law, q_n, 35e5).unwrap();
    let (q, _, _) = law.flow(35e5, a);
    assert!((q / q_n - 1.0).abs() < 1e-12, "{q} vs {q_n}");
    let err = nominal_area("pv", &law, q_n, 1.0).unwrap_err();
    assert!(err.to_string().contains("pv"), "{err}");
}

#[test]
fn proportional_valve_jacobians_match_finite_differences() {
    for delay in [CommandDelay::Shift, CommandDelay::Pade(1), CommandDelay::Pade(2)] {
        let (m, _, e) = valve_model(delay, 0.8);
        let el = &m.elements()[e];
        let k = el.unknowns().len();
        let mut b = StateBox::uniform(k, (-1.0, 1.0), (-10.0, 10.0), (0.0, 0.0));
        for i in 0..4 {
            b.u[i] = (0.0, 200e5);
            b.v[i] = (-1e6, 1e6);
        }
        let mut signals = Signals::new();
        signals.add("spool_cmd", Signal::constant(0.8));
        check_jacobians(el.as_ref(), &signals, &b, &JacobianCheck::default()).unwrap();
    }
}
