//! Energy outputs of every hydraulic element against its own residual
//! (model::energy_check): the port power `sum p_i R_i` over the node rows
//! equals `-supplied + loss + compression + d/dt(fluid energy)` at random
//! states: `dp Q` in pumps, orifices and valves, `p (V/B) dp/dt` in a
//! volume (seed 000 eq. 91), the plug momentum balance of the inertial
//! orifice (eq. 90) and the modal energy of lines (seed 000 ch. 2.4).
//! Algebraic identities hold to rounding (1e-9); energy rates by central
//! differences to their truncation error (1e-6).

use crate::hyd::accumulator::Accumulator;
use crate::hyd::check_valve::{CheckValve, CheckValveParams};
use crate::hyd::directional_valve::{Centre, DirectionalValve, DirectionalValveParams, PortOpenings};
use crate::hyd::fluid::Fluid;
use crate::hyd::line::{EndKind, LineConstants, LineEnd, LineModel, LineParams, ModalStateSpace, TransmissionLine};
use crate::hyd::orifice::{CD_SHARP, InertialOrifice, Opening, Orifice, OrificeLaw};
use crate::hyd::pump::{Pump, PumpFlow};
use crate::hyd::relief_valve::{ReliefValve, ReliefValveParams};
use crate::hyd::spool::SpoolResponse;
use crate::hyd::volume::FixedVolume;
use crate::model::energy_check::{PortRow, check_power_balance};
use crate::model::jacobian_check::StateBox;
use crate::model::{Element, Field, Order, Signal, Signals, UnknownId, Unknowns};
use nalgebra::DVector;

use PortRow::{Internal, Pressure};

fn ids(n: usize) -> Vec<UnknownId> {
    (0..n).map(UnknownId).collect()
}

fn law(d: f64) -> OrificeLaw {
    OrificeLaw::new("t", &Fluid::seed000_table1(), CD_SHARP, d, 10.0).unwrap()
}

fn check(e: &dyn Element, signals: &Signals, rows: &[PortRow], sb: &StateBox, tol: f64) {
    check_power_balance(e, signals, rows, sb, 16, 11, tol, |_, _, _| {}).unwrap_or_else(|m| panic!("{m}"));
}

/// Pump (`(p_out - p_in) Q` supplied, leakage included), orifice and check
/// valve (`dp Q` lost), accumulator gas (`p dV_f/dt` stored), fixed volume
/// (`p (V/B) dp/dt`).
#[test]
fn pump_orifice_check_valve_and_volume_powers_match_the_port_power() {
    let i = ids(2);
    let pump = Pump::new("pump", i[0], i[1], PumpFlow::Constant(2.35e-4), 1e-12, None).unwrap();
    let sb = StateBox::uniform(2, (-1e5, 2e7), (0.0, 0.0), (0.0, 0.0));
    check(&pump, &Signals::new(), &[Pressure, Pressure], &sb, 1e-9);
    let ptr = law(2e-3).transition_pressure();
    let orifice = Orifice::new("or", i[0], i[1], law(2e-3), Opening::Fixed(3e-6)).unwrap();
    let sb = StateBox::uniform(2, (-3.0 * ptr, 3.0 * ptr), (0.0, 0.0), (0.0, 0.0));
    check(&orifice, &Signals::new(), &[Pressure, Pressure], &sb, 1e-9);
    let params = CheckValveParams {
        crack_pressure: 3e5,
        open_band: 5e5,
        max_area: 1e-5,
        leakage: 1e-11,
        law: law(4e-3),
    };
    let cv = CheckValve::new("cv", i[0], i[1], params).unwrap();
    let sb = StateBox::uniform(2, (-1e6, 1e6), (0.0, 0.0), (0.0, 0.0));
    check(&cv, &Signals::new(), &[Pressure, Pressure], &sb, 1e-9);
    let acc = Accumulator::new("acc", i[0], i[1], 1e-3, 5e6, 1.4).unwrap();
    let mut sb = StateBox::uniform(2, (2e6, 2e7), (-1e8, 1e8), (0.0, 0.0));
    sb.u[1] = (0.0, 8e-4);
    sb.v[1] = (-1e-3, 1e-3);
    check(&acc, &Signals::new(), &[Pressure, Internal], &sb, 1e-9);
    let vol = FixedVolume::new("v", i[0], 2e-4, Fluid::seed000_table1()).unwrap();
    let sb = StateBox::uniform(1, (0.0, 2e7), (-1e9, 1e9), (0.0, 0.0));
    check(&vol, &Signals::new(), &[Pressure], &sb, 1e-9);
}

/// Relief valve and 4/3 valve: the spool rows carry no port power; every
/// path's `dp Q` is lost.
#[test]
fn relief_and_directional_valve_losses_match_the_port_power() {
    let i = ids(6);
    let params = ReliefValveParams {
        mass: 0.05,
        damping: 140.0,
        spring: 2e5,
        area_inlet: 7.85e-5,
        area_outlet: 7.85e-5,
        opening_pressure: 1.2e7,
        full_stroke: 6e-3,
        max_area: 2.8e-5,
        leakage: 1e-11,
        law: law(6e-3),
    };
    let x_st = params.crack_position();
    let prv = ReliefValve::new("prv", i[0], i[1], i[2], i[3], params).unwrap();
    let mut sb = StateBox::uniform(4, (0.0, 2e7), (-1.0, 1.0), (0.0, 0.0));
    sb.u[2] = (x_st - 1e-3, x_st + 7e-3);
    check(
        &prv,
        &Signals::new(),
        &[Pressure, Pressure, Internal, Internal],
        &sb,
        1e-9,
    );
    let mut signals = Signals::new();
    let cmd = signals.add("u", Signal::constant(0.5));
    let params = DirectionalValveParams {
        law: law(4e-3),
        areas: [1e-5, 1e-5, 8e-6, 8e-6],
        leakage: 1e-10,
        openings: PortOpenings::Geometry {
            overlap: 0.1,
            fillet: 0.2,
        },
        centre: Centre::Open {
            area: 5e-6,
            travel: 0.3,
        },
        spool: SpoolResponse {
            omega: 200.0,
            zeta: 0.7,
            delay: 0.0,
            min: -1.0,
            max: 1.0,
        },
    };
    let valve = DirectionalValve::new("dv", [i[0], i[1], i[2], i[3]], [i[4], i[5]], cmd, params).unwrap();
    let mut sb = StateBox::uniform(6, (0.0, 2e7), (0.0, 0.0), (0.0, 0.0));
    sb.u[4] = (-1.0, 1.0);
    let rows = [Pressure, Pressure, Pressure, Pressure, Internal, Internal];
    check(&valve, &signals, &rows, &sb, 1e-9);
}

/// Inertial orifice at states where its flow row holds (`dQ/dt` from eq. 90):
/// `dp Q = rho Q^2 |Q| / (2 Cd^2 A^2) + d/dt(rho V Q^2 / (2 A^2))`.
#[test]
fn inertial_orifice_port_power_is_loss_plus_plug_energy_rate() {
    let i = ids(3);
    let fluid = Fluid::seed000_table1();
    let (area, length) = (3e-6, 5e-3);
    let o = InertialOrifice::new("io", i[0], i[1], i[2], area, length, CD_SHARP, &fluid).unwrap();
    let mut sb = StateBox::uniform(3, (-1e7, 1e7), (0.0, 0.0), (0.0, 0.0));
    sb.u[2] = (-3e-4, 3e-4);
    let rho = fluid.density;
    let prepare = |u: &mut [f64], v: &mut [f64], _: &mut [f64]| {
        let q = u[2];
        v[2] = (area * area * (u[0] - u[1]) / rho - q * q.abs() / (2.0 * CD_SHARP * CD_SHARP)) / (area * length);
    };
    check_power_balance(
        &o,
        &Signals::new(),
        &[Pressure, Pressure, Internal],
        &sb,
        16,
        3,
        1e-6,
        prepare,
    )
    .unwrap_or_else(|m| panic!("{m}"));
}

/// Lines of every model: port power = loss + rate of the modal fluid energy.
#[test]
fn line_port_power_is_loss_plus_modal_energy_rate() {
    let fluid = Fluid::seed000_table1();
    let p = LineParams {
        length: 2.0,
        radius: 2e-3,
        modes: 3,
        window: true,
        reference_pressure: 0.0,
    };
    for (a, b) in [
        (EndKind::Volume, EndKind::Volume),
        (EndKind::Orifice, EndKind::Orifice),
        (EndKind::Volume, EndKind::Orifice),
        (EndKind::Orifice, EndKind::Volume),
    ] {
        let mut u = Unknowns::new();
        let pa = u.add("pa", Order::First, Field::Pressure, 1e6);
        let pb = u.add("pb", Order::First, Field::Pressure, 1e6);
        let line = TransmissionLine::new(
            "l",
            &mut u,
            p,
            &fluid,
            LineEnd { node: pa, kind: a },
            LineEnd { node: pb, kind: b },
        )
        .unwrap();
        let n = line.unknowns().len();
        let mut rows = vec![Internal; n];
        rows[0] = Pressure;
        rows[1] = Pressure;
        // physical ranges: pressures +-10 bar (rates 1e8 Pa/s), flows +-6 l/min (rates 0.1 m3/s^2)
        let mut sb = StateBox::uniform(n, (-1e-4, 1e-4), (-0.1, 0.1), (0.0, 0.0));
        let states = line.state_space();
        let x0 = n - states.states();
        for k in 0..n {
            let pressure = k < 2 || (k >= x0 && states.fields[k - x0] == Field::Pressure);
            if pressure {
                sb.u[k] = (-1e6, 1e6);
                sb.v[k] = (-1e8, 1e8);
            }
        }
        check(&line, &Signals::new(), &rows, &sb, 1e-6);
    }
}

/// The modal energy of a line held at a uniform static pressure `p` is the
/// work `integral p dV = C_dc p^2 / 2` of compressing it slowly, with the
/// model's own quasi-static compliance `C_dc` (flow taken in per pressure
/// rate, `-T C A^-2 B` from `T x' = A x + B u`), to 1e-9, windowed or not:
/// the storage weights are the model's exact storage function. The Q-model
/// compliance is the exact `V / B`; the P- and PQ-models, whose compliance
/// comes from the static deflection of their modes, are within 35% of it
/// at this line's friction number eps = 0.54 (2 m x 4 mm, 160 cSt; found
/// P +15% / +8.5% windowed, PQ +27% / +24% with 8 modes): the friction
/// shift of the modal frequencies (eq. 76) raises their `1 / omega_i^2`.
#[test]
fn line_modal_energy_at_uniform_pressure_is_the_compression_work() {
    let fluid = Fluid::seed000_table1();
    let p = 1.5e7;
    for window in [false, true] {
        let params = LineParams {
            length: 2.0,
            radius: 2e-3,
            modes: 8,
            window,
            reference_pressure: 0.0,
        };
        let k = LineConstants::new(&params, &fluid);
        assert!((k.eps - 0.54).abs() < 0.01, "eps {}", k.eps);
        let volume = std::f64::consts::PI * params.radius.powi(2) * params.length;
        let exact = volume / (fluid.density * k.c0 * k.c0);
        for model in [LineModel::Q, LineModel::P, LineModel::PQ] {
            let ss = ModalStateSpace::new(model, params.modes, params.window, &k);
            let w = ss.storage_weights(&k);
            let energy = |x: &DVector<f64>| -> f64 { x.iter().zip(&w).map(|(x, w)| 0.5 * w * x * x).sum() };
            let (e, compliance) = match model {
                // the mean-pressure mode integrates the net inflow: p0' = Z0 (Q_a + Q_b) / T
                LineModel::Q => {
                    let mut x = DVector::zeros(ss.states());
                    x[0] = p;
                    (energy(&x), k.t / ss.b[(0, 0)])
                }
                _ => {
                    // pressure inputs: both ends (P) or end a with end b blocked (PQ)
                    let u = if model == LineModel::P {
                        DVector::from_vec(vec![1.0, 1.0])
                    } else {
                        DVector::from_vec(vec![1.0, 0.0])
                    };
                    let lu = ss.a.clone().lu();
                    let x_static = lu.solve(&(-&ss.b * &u)).unwrap() * p;
                    let second = lu.solve(&lu.solve(&(&ss.b * &u)).unwrap()).unwrap() * -k.t;
                    let flows = &ss.c * second;
                    let c_dc = if model == LineModel::P {
                        flows[0] + flows[1]
                    } else {
                        flows[0]
                    };
                    (energy(&x_static), c_dc)
                }
            };
            let work = 0.5 * compliance * p * p;
            assert!(
                (e / work - 1.0).abs() < 1e-9,
                "{model:?} window {window}: {e} J vs {work} J"
            );
            let off = compliance / exact - 1.0;
            if model == LineModel::Q {
                assert!(off.abs() < 1e-12, "{model:?}: compliance {off:+.3e} off V/B");
            } else {
                assert!(
                    off.abs() < 0.35,
                    "{model:?} window {window}: compliance {off:+.4} off V/B"
                );
            }
            eprintln!("{model:?} window {window}: compliance {off:+.4} off V/B");
        }
    }
}
