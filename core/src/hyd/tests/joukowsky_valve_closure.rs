//! Joukowsky: closing a valve at the end of a line faster than the wave
//! round trip `2L/c` raises the pressure at the valve by `rho c dv`
//! (Joukowsky 1898; Wylie & Streeter, Fluid Transients, ch. 1).

use crate::hyd::fluid::{BulkModulus, Fluid};
use crate::hyd::line::{EndKind, LineEnd, LineParams, TransmissionLine};
use crate::hyd::orifice::{CD_SHARP, Opening, Orifice, OrificeLaw, RE_TRANSITION};
use crate::model::{Field, Interpolation, Model, Order, Prescribed, Signal};
use crate::solve::{State, StaticOptions, TransientOptions, solve_static, solve_transient};

/// A 20 m x 10 mm line (PQ-model, 16 modes, windowed) from a 100 bar
/// reservoir to a valve carrying 2 m/s; the valve closes in 1 ms
/// (`2L/c` = 34 ms). The peak valve pressure within the first round trip
/// exceeds the initial one by `rho c v0` within 5 %.
#[test]
fn fast_valve_closure_raises_pressure_by_rho_c_dv() {
    let fluid = Fluid::new(780.0, BulkModulus::Constant(1.1e9), 1e-6).unwrap();
    let (l, r) = (20.0, 5e-3);
    let mut m = Model::new();
    let src = m.unknowns.add("p_source", Order::First, Field::Pressure, 1e6);
    let tank = m.unknowns.add("p_tank", Order::First, Field::Pressure, 1e6);
    let valve = m.unknowns.add("p_valve", Order::Algebraic, Field::Pressure, 1e6);
    m.prescribe(src, Prescribed::Constant(100e5)).unwrap();
    m.prescribe(tank, Prescribed::Constant(0.0)).unwrap();
    let t_close = 0.01;
    let open = m.signals.add(
        "opening",
        Signal::ramp(t_close, t_close + 1e-3, 1.0, 0.0, Interpolation::Linear).unwrap(),
    );
    let params = LineParams {
        length: l,
        radius: r,
        modes: 16,
        window: true,
        reference_pressure: 0.0,
    };
    let line = TransmissionLine::new(
        "line",
        &mut m.unknowns,
        params,
        &fluid,
        LineEnd {
            node: src,
            kind: EndKind::Volume,
        },
        LineEnd {
            node: valve,
            kind: EndKind::Orifice,
        },
    )
    .unwrap();
    let c0 = line.constants().c0;
    m.add_element(Box::new(line)).unwrap();
    // valve area for 2 m/s at about 100 bar
    let a_line = std::f64::consts::PI * r * r;
    let a_valve = 2.0 * a_line / (CD_SHARP * (2.0 * 100e5 / 780.0f64).sqrt());
    let law = OrificeLaw::new(
        "valve",
        &fluid,
        CD_SHARP,
        2.0 * (a_valve / std::f64::consts::PI).sqrt(),
        RE_TRANSITION,
    )
    .unwrap();
    let orifice = Orifice::new(
        "valve",
        valve,
        tank,
        law,
        Opening::Signal {
            signal: open,
            max_area: a_valve,
        },
    )
    .unwrap();
    m.add_element(Box::new(orifice)).unwrap();
    let mut guess = vec![0.0; m.len()];
    guess[src.0] = 100e5;
    guess[valve.0] = 100e5;
    let s0 = solve_static(&m, &State::at_rest(0.0, guess), &[], &StaticOptions::default(), |_| {})
        .unwrap()
        .state;
    let q0 = m.element_outputs(1, 0.0, &s0.u, &s0.v, &s0.a)[0];
    let v0 = q0 / a_line;
    assert!((v0 / 2.0 - 1.0).abs() < 0.01, "initial velocity {v0}");
    let p0 = s0.u[valve.0];
    let mut peak = p0;
    let t_end = t_close + 0.9 * 2.0 * l / c0;
    solve_transient(&m, &s0, t_end, &TransientOptions::default(), |s| {
        peak = peak.max(s.u[valve.0])
    })
    .unwrap();
    let surge = peak - p0;
    let joukowsky = 780.0 * c0 * v0;
    assert!(
        (surge / joukowsky - 1.0).abs() < 0.05,
        "surge {surge:e} Pa, Joukowsky {joukowsky:e} Pa"
    );
}
