//! The Figure 17 circuit of seed 000 (Table 1 parameters, a fixed volume in
//! place of the cylinder) over its 2.5 s scenario: valve opening at 0.05 s
//! over 0.1 s, closing at 2 s over 0.1 s.

use crate::hyd::circuits::{Fig17Params, fig17_circuit};
use crate::solve::{State, StaticOptions, TransientOptions, solve_static, solve_transient};

/// Seed 000 ch. 3.4.3 (Figure 22-23) and volume conservation:
/// - the system pressure starts at 150 bar, dips while the A side fills and
///   returns to 150 bar (within 0.2 %) once the flow stops;
/// - with the valve open and the flow stopped, A is at system pressure
///   (within 0.5 bar) and B has drained to the tank (below 0.5 bar);
/// - after the valve closes all pump flow passes the relief valve again (1 %);
/// - the volume that left the tank (pump - relief - tank line) equals the
///   compressed volume stored in the node volumes and lines (1 % of the
///   largest term): every element's sign convention agrees.
#[test]
fn fig17_circuit_fills_the_a_side_and_returns_to_the_relief_setting() {
    let p = Fig17Params::default();
    let c = fig17_circuit(&p).unwrap();
    let m = &c.model;
    let guess = State::at_rest(0.0, c.initial_guess(&p));
    let s0 = solve_static(m, &guess, &[], &StaticOptions::default(), |_| {})
        .unwrap()
        .state;
    assert!((s0.u[c.pump.0] / 150e5 - 1.0).abs() < 1e-3);
    let idx = |n: &str| m.element_index(n).unwrap();
    let (pump, prv, l4) = (idx("pump"), idx("prv"), idx("line-4"));
    let lines: Vec<usize> = ["line-1", "line-2", "line-3", "line-4"]
        .iter()
        .map(|n| idx(n))
        .collect();
    let flows = |s: &State| {
        let out = |e: usize| m.element_outputs(e, s.t, &s.u, &s.v, &s.a);
        let from_tank = out(pump)[0] - out(prv)[0] + out(l4)[1];
        let into_lines: f64 = lines.iter().map(|&e| out(e)[..2].iter().sum::<f64>()).sum();
        (from_tank, into_lines)
    };
    let mut last = (s0.t, flows(&s0));
    let (mut from_tank, mut into_lines) = (0.0, 0.0);
    let mut p_min = f64::INFINITY;
    let mut at_2s = None;
    let sol = solve_transient(m, &s0, 2.5, &TransientOptions::default(), |s| {
        let f = flows(s);
        let dt = s.t - last.0;
        from_tank += 0.5 * dt * (f.0 + last.1.0);
        into_lines += 0.5 * dt * (f.1 + last.1.1);
        last = (s.t, f);
        p_min = p_min.min(s.u[c.pump.0]);
        if at_2s.is_none() && s.t >= 1.999 {
            at_2s = Some(s.clone());
        }
    })
    .unwrap();
    let s2 = at_2s.unwrap();
    assert!(p_min < 149e5, "no dip while filling: {} bar", p_min / 1e5);
    assert!((s2.u[c.pump.0] / 150e5 - 1.0).abs() < 2e-3);
    assert!((s2.u[c.chambers[0].0] - s2.u[c.pump.0]).abs() < 0.5e5);
    assert!(s2.u[c.chambers[1].0] < 0.5e5);
    let s = &sol.state;
    assert!((s.u[c.pump.0] / 150e5 - 1.0).abs() < 2e-3);
    let q_prv = m.element_outputs(prv, s.t, &s.u, &s.v, &s.a)[0];
    assert!((q_prv / p.pump_flow - 1.0).abs() < 1e-2, "relief flow {q_prv}");
    // compressed volume stored in the node volumes
    let b = 1.1e9;
    let stored_nodes = p.volume_pump * (s.u[c.pump.0] - s0.u[c.pump.0]) / b
        + p.volume_a * (s.u[c.chambers[0].0] - s0.u[c.chambers[0].0]) / b
        + p.volume_b * (s.u[c.chambers[1].0] - s0.u[c.chambers[1].0]) / b;
    let total = stored_nodes + into_lines;
    let scale = stored_nodes.abs().max(into_lines.abs());
    assert!(
        (from_tank - total).abs() < 1e-2 * scale,
        "from tank {from_tank:e}, stored {total:e}"
    );
    assert!(sol.report.steps < 2000, "{:?}", sol.report);
}
