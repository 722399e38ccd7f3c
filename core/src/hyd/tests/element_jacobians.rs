//! Every hydraulic element's analytic K, C, M against central differences
//! (model::jacobian_check) at random states, including states across the
//! laminar/turbulent transition and across valve openings.

use crate::hyd::accumulator::Accumulator;
use crate::hyd::check_valve::{CheckValve, CheckValveParams};
use crate::hyd::directional_valve::{Centre, DirectionalValve, DirectionalValveParams, PortOpenings};
use crate::hyd::fluid::{BulkModulus, Fluid};
use crate::hyd::line::{EndKind, LineEnd, LineParams, TransmissionLine};
use crate::hyd::load_holding_valve::{LoadHoldingValve, PilotReliefParams};
use crate::hyd::orifice::{CD_SHARP, InertialOrifice, Opening, OpeningCurve, Orifice, OrificeLaw};
use crate::hyd::pump::{PressureLimit, Pump, PumpFlow};
use crate::hyd::relief_valve::{ReliefValve, ReliefValveParams};
use crate::hyd::smooth::OpeningTable;
use crate::hyd::spool::{Spool, SpoolResponse};
use crate::model::jacobian_check::{
    JacobianCheck, StateBox, check_jacobians, check_parameter_derivatives, check_residual_only,
};
use crate::model::{Element, Interpolation, Signal, Signals, UnknownId, Unknowns};

fn ids(n: usize) -> Vec<UnknownId> {
    (0..n).map(UnknownId).collect()
}

fn law(d: f64) -> OrificeLaw {
    OrificeLaw::new("t", &Fluid::seed000_table1(), CD_SHARP, d, 10.0).unwrap()
}

fn cfg(samples: usize) -> JacobianCheck {
    JacobianCheck {
        samples,
        ..JacobianCheck::default()
    }
}

fn check(e: &dyn Element, signals: &Signals, sb: &StateBox, samples: usize) {
    check_jacobians(e, signals, sb, &cfg(samples)).unwrap_or_else(|m| panic!("{m}"));
    check_residual_only(e, signals, sb, &cfg(samples)).unwrap_or_else(|m| panic!("{m}"));
    if !e.parameter_specs().is_empty() {
        check_parameter_derivatives(e, signals, sb, &cfg(samples)).unwrap_or_else(|m| panic!("{m}"));
    }
}

fn spool_response() -> SpoolResponse {
    SpoolResponse {
        omega: 200.0,
        zeta: 0.7,
        delay: 0.01,
        min: -1.0,
        max: 1.0,
    }
}

/// Orifice, zeroth order: pressure differences within a few transition
/// pressures (p_tr = 1.5 MPa here) so samples fall on both branches, and a
/// spool-driven opening across its closed, rounded and open parts.
#[test]
fn orifice_jacobians_across_the_transition_and_the_opening() {
    let l = law(2e-3);
    let ptr = l.transition_pressure();
    let i = ids(3);
    let fixed = Orifice::new("or", i[0], i[1], l, Opening::Fixed(3e-6)).unwrap();
    let sb = StateBox::uniform(2, (-3.0 * ptr, 3.0 * ptr), (0.0, 0.0), (0.0, 0.0));
    check(&fixed, &Signals::new(), &sb, 24);
    let spool = Orifice::new(
        "or-spool",
        i[0],
        i[1],
        l,
        Opening::Spool {
            spool: i[2],
            curve: OpeningCurve::Edge {
                start: 0.1,
                stroke: 0.8,
                fillet: 0.2,
            },
            max_area: 3e-6,
            leakage: 1e-10,
        },
    )
    .unwrap();
    let mut sb = StateBox::uniform(3, (-3.0 * ptr, 3.0 * ptr), (0.0, 0.0), (0.0, 0.0));
    sb.u[2] = (-0.2, 1.1);
    check(&spool, &Signals::new(), &sb, 24);
    let mut signals = Signals::new();
    let s = signals.add("open", Signal::ramp(0.0, 1.0, 0.0, 1.0, Interpolation::Linear).unwrap());
    let sig = Orifice::new(
        "or-sig",
        i[0],
        i[1],
        l,
        Opening::Signal {
            signal: s,
            max_area: 3e-6,
        },
    )
    .unwrap();
    let sb = StateBox::uniform(2, (-3.0 * ptr, 3.0 * ptr), (0.0, 0.0), (0.0, 0.0));
    check_jacobians(&sig, &signals, &sb, &JacobianCheck { t: 0.4, ..cfg(8) }).unwrap();
    check_residual_only(&sig, &signals, &sb, &JacobianCheck { t: 0.4, ..cfg(8) }).unwrap();
}

/// Orifice, first order (eq. 90), flows of both signs.
#[test]
fn inertial_orifice_jacobians() {
    let i = ids(3);
    let o = InertialOrifice::new("io", i[0], i[1], i[2], 3e-6, 5e-3, CD_SHARP, &Fluid::seed000_table1()).unwrap();
    let mut sb = StateBox::uniform(3, (-1e7, 1e7), (-1e9, 1e9), (0.0, 0.0));
    sb.u[2] = (-3e-4, 3e-4);
    sb.v[2] = (-1.0, 1.0);
    check(&o, &Signals::new(), &sb, 16);
}

/// Transmission lines, all three models (linear: exact Jacobians), with
/// the constant-modulus oil and with 0.5 % entrained air at a 50 bar
/// reference pressure: the derivatives to the oil modulus and the air
/// fraction included (central differences cannot step below zero air).
#[test]
fn line_jacobians_for_all_models() {
    let aerated = |air_fraction: f64| {
        Fluid::new(
            780.0,
            BulkModulus::EntrainedAir {
                oil: 1.1e9,
                air_fraction,
                kappa: 1.4,
            },
            1.6e-4,
        )
        .unwrap()
    };
    for (fluid, reference_pressure) in [(Fluid::seed000_table1(), 0.0), (aerated(0.005), 50e5)] {
        let p = LineParams {
            length: 2.0,
            radius: 2e-3,
            modes: 3,
            window: true,
            reference_pressure,
        };
        for (a, b) in [
            (EndKind::Volume, EndKind::Volume),
            (EndKind::Orifice, EndKind::Orifice),
            (EndKind::Volume, EndKind::Orifice),
            (EndKind::Orifice, EndKind::Volume),
        ] {
            let mut u = Unknowns::new();
            let pa = u.add("pa", crate::model::Order::First, crate::model::Field::Pressure, 1e6);
            let pb = u.add("pb", crate::model::Order::First, crate::model::Field::Pressure, 1e6);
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
            let sb = StateBox::uniform(n, (-1e6, 1e6), (-1e8, 1e8), (0.0, 0.0));
            check(&line, &Signals::new(), &sb, 4);
        }
    }
}

/// Pump with leakage and pressure limit, across the limit band.
#[test]
fn pump_jacobians_across_the_pressure_limit() {
    let i = ids(2);
    let p = Pump::new(
        "pump",
        i[0],
        i[1],
        PumpFlow::Constant(2.35e-4),
        1e-12,
        Some(PressureLimit {
            pressure: 2e7,
            band: 1e6,
        }),
    )
    .unwrap();
    let mut sb = StateBox::uniform(2, (-1e5, 1e5), (0.0, 0.0), (0.0, 0.0));
    sb.u[1] = (1.9e7, 2.2e7);
    check(&p, &Signals::new(), &sb, 16);
}

/// Spool dynamics and the 4/3 valve (geometry with overlap, open centre;
/// table openings), spool positions across every opening edge.
#[test]
fn directional_valve_jacobians_across_the_openings() {
    let mut signals = Signals::new();
    let s = signals.add("u", Signal::constant(0.5));
    let i = ids(6);
    let spool = Spool::new("sp", i[0], i[1], s, spool_response()).unwrap();
    let sb = StateBox::uniform(2, (-1.0, 1.0), (-50.0, 50.0), (0.0, 0.0));
    check(&spool, &signals, &sb, 8);
    let l = law(4e-3);
    let ptr = l.transition_pressure();
    let geometry = DirectionalValveParams {
        law: l,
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
        spool: spool_response(),
    };
    let table = |c: &str| OpeningTable::new(c, vec![-1.0, 0.0, 0.1, 0.5, 1.0], vec![0.0, 0.0, 0.05, 0.6, 1.0]).unwrap();
    let mirror =
        |c: &str| OpeningTable::new(c, vec![-1.0, -0.5, -0.1, 0.0, 1.0], vec![1.0, 0.6, 0.05, 0.0, 0.0]).unwrap();
    let tables = DirectionalValveParams {
        openings: PortOpenings::Tables {
            pa: Box::new(table("pa")),
            bt: Box::new(table("bt")),
            pb: Box::new(mirror("pb")),
            at: Box::new(mirror("at")),
        },
        centre: Centre::Closed,
        ..geometry.clone()
    };
    for p in [geometry, tables] {
        let v = DirectionalValve::new("dv", [i[0], i[1], i[2], i[3]], [i[4], i[5]], s, p).unwrap();
        let mut sb = StateBox::uniform(6, (-3.0 * ptr, 3.0 * ptr), (-1e8, 1e8), (0.0, 0.0));
        sb.u[0] = (0.0, 3.0 * ptr);
        sb.u[4] = (-1.05, 1.05);
        sb.u[5] = (-30.0, 30.0);
        sb.v[4] = (-30.0, 30.0);
        sb.v[5] = (-1e4, 1e4);
        check(&v, &signals, &sb, 40);
    }
}

/// Relief valve (eq. 104-113): spool across closed, Hermite and fully open.
#[test]
fn relief_valve_jacobians_across_the_opening() {
    let i = ids(4);
    let p = ReliefValveParams {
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
    let x_st = p.crack_position();
    let prv = ReliefValve::new("prv", i[0], i[1], i[2], i[3], p).unwrap();
    let mut sb = StateBox::uniform(4, (0.0, 2e7), (-1e8, 1e8), (0.0, 0.0));
    sb.u[1] = (-1e5, 2e5);
    sb.u[2] = (x_st - 1e-3, x_st + 7e-3);
    sb.u[3] = (-0.5, 0.5);
    sb.v[2] = (-0.5, 0.5);
    sb.v[3] = (-100.0, 100.0);
    check(&prv, &Signals::new(), &sb, 40);
}

/// Check valve and load holding valve (seed 001 eq. 4.1) across their
/// cracking bands and the laminar/turbulent transition.
#[test]
fn check_and_load_holding_valve_jacobians() {
    let i = ids(3);
    let check_p = CheckValveParams {
        crack_pressure: 3e5,
        open_band: 5e5,
        max_area: 1e-5,
        leakage: 1e-11,
        law: law(4e-3),
    };
    let cv = CheckValve::new("cv", i[0], i[1], check_p).unwrap();
    let sb = StateBox::uniform(2, (-1e6, 1e6), (0.0, 0.0), (0.0, 0.0));
    check(&cv, &Signals::new(), &sb, 24);
    let relief = PilotReliefParams {
        setting: 8e6,
        pilot_ratio: 4.0,
        open_band: 2e6,
        max_area: 1e-5,
        leakage: 1e-11,
        law: law(4e-3),
    };
    let lhv = LoadHoldingValve::new("lhv", i[0], i[1], i[2], check_p, relief).unwrap();
    let mut sb = StateBox::uniform(3, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0));
    sb.u[0] = (1.4e7, 1.6e7);
    sb.u[1] = (1.3e7, 1.7e7);
    // opening measure p1 - p2 + 4 px - 8 MPa spans -9 .. 5 MPa: closed, opening, open
    sb.u[2] = (0.5e6, 2.5e6);
    check(&lhv, &Signals::new(), &sb, 40);
}

/// Accumulator (seed 002 eq. 6.5-6.6) below, around and above the precharge.
#[test]
fn accumulator_jacobians_around_the_precharge() {
    let i = ids(2);
    let acc = Accumulator::new("acc", i[0], i[1], 1e-3, 5e6, 1.4).unwrap();
    let mut sb = StateBox::uniform(2, (2e6, 2e7), (-1e8, 1e8), (0.0, 0.0));
    sb.u[1] = (0.0, 8e-4);
    sb.v[1] = (-1e-3, 1e-3);
    check(&acc, &Signals::new(), &sb, 24);
}

/// Constructors name the faulty parameter.
#[test]
fn bad_parameters_are_named() {
    let i = ids(4);
    let e = Orifice::new("o7", i[0], i[1], law(1e-3), Opening::Fixed(-1.0)).unwrap_err();
    assert!(e.to_string().contains("o7") && e.to_string().contains("area"), "{e}");
    let e = Accumulator::new("a1", i[0], i[1], 1e-3, 5e6, 0.0).unwrap_err();
    assert!(e.to_string().contains("exponent"), "{e}");
    let e = OrificeLaw::new("x", &Fluid::seed000_table1(), 0.6, 0.0, 10.0).unwrap_err();
    assert!(e.to_string().contains("diameter"), "{e}");
    let mut r = spool_response();
    r.max = -2.0;
    let mut signals = Signals::new();
    let s = signals.add("u", Signal::constant(0.0));
    let e = Spool::new("sp", i[0], i[1], s, r).unwrap_err();
    assert!(e.to_string().contains("spool.max"), "{e}");
}
