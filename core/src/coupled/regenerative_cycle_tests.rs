//! The regenerative cycle of seed 001 ch. 3.2.1 switched by a limit
//! switch (seed 001 ch. 4: 10 cm from the cylinder ends). A cylinder with
//! `A_rod = A_A / 2` (so the annulus `A_B = A_A / 2`) extends under a
//! constant pump flow `Q` into chamber A:
//!
//! ```text
//!  pump Q --> [A | piston ]====rod==> m      normal:       B --(1 - s)--> tank
//!                 [  B     ]                  regenerative: B --(s)------> A
//! ```
//!
//! Continuity at steady speed gives the closed forms `v = Q / A_A` in the
//! normal cycle and `v = Q / (A_A - A_B) = 2 Q / A_A` in the regenerative
//! one, where the rod-side outflow joins the pump flow. The limit switch
//! state `s` is on from 10 cm stroke to 10 cm before the end.

use nalgebra::Matrix3;

use super::*;
use crate::hyd::orifice::CD_SHARP;
use crate::hyd::smooth::OpeningTable;
use crate::hyd::{Fluid, Opening, OpeningCurve, Orifice, OrificeLaw, Pump, PumpFlow};
use crate::mech::{PointMass, add_node};
use crate::model::{Field, Model, Order, Prescribed};
use crate::solve::{State, TransientOptions, solve_transient};

const X0: f64 = 0.02;

/// Records `(stroke, rod velocity)` of the run.
fn regenerative_run() -> (Vec<(f64, f64)>, f64, f64) {
    let fluid = Fluid::seed000_table1();
    let geometry = CylinderGeometry {
        piston_diameter: 0.1,
        rod_diameter: 0.1 / 2f64.sqrt(),
        stroke: 0.5,
        dead_volume_a: 1e-4,
        dead_volume_b: 1e-4,
        length_at_zero_stroke: 1.0,
    };
    let q = 60.0 / 60_000.0;
    let mut model = Model::new();
    let cap_node = add_node(&mut model, "cap", 1e-3, 1e-3);
    let rod_node = add_node(&mut model, "rod", 1e-3, 1e-3);
    let friction = Friction::Tanh(TanhFriction {
        static_force: 200.0,
        coulomb_force: 150.0,
        viscous_coefficient: 2000.0,
        stribeck_velocity: 0.01,
        tanh_velocity: 1e-3,
        pressure_coefficient: 0.0,
    });
    let own = Cylinder::add_unknowns(&mut model.unknowns, "cyl", &friction);
    let rod_position = [geometry.length_at_zero_stroke + X0, 0.0, 0.0];
    let cylinder = Cylinder::new(
        "cyl",
        geometry,
        friction,
        fluid,
        CylinderConnection {
            cap_position: [0.0; 3],
            rod_position,
            cap: cap_node.translation,
            rod: rod_node.translation,
            pressure_a: own.pressure_a,
            pressure_b: own.pressure_b,
            bristle: own.bristle,
        },
    )
    .unwrap();
    model.add_element(Box::new(cylinder)).unwrap();
    model
        .add_element(Box::new(
            PointMass::new("load", rod_node, 200.0, Matrix3::zeros()).unwrap(),
        ))
        .unwrap();
    let tank = model.unknowns.add("tank.p", Order::First, Field::Pressure, 1e5);
    model
        .add_element(Box::new(
            Pump::new("pump", tank, own.pressure_a, PumpFlow::Constant(q), 0.0, None).unwrap(),
        ))
        .unwrap();
    let state = model.unknowns.add("ls.s", Order::Algebraic, Field::Spool, 1.0);
    let window = SwitchWindow {
        on_above: Some(0.1),
        on_below: Some(geometry.stroke - 0.1),
        width: 0.01,
    };
    let switch = LimitSwitch::new(
        "ls",
        cap_node.translation,
        rod_node.translation,
        [0.0; 3],
        rod_position,
        geometry.length_at_zero_stroke,
        state,
        window,
        None,
    )
    .unwrap();
    model.add_element(Box::new(switch)).unwrap();
    // paths sized for 5 bar at the regenerative rod-side flow
    let law = OrificeLaw::new("path", &fluid, CD_SHARP, 8e-3, 10.0).unwrap();
    let area = geometry.area_b() * 2.0 * q / geometry.area_a() / (CD_SHARP * (2.0 * 5e5 / fluid.density).sqrt());
    let path = |name: &str, to, falling: bool| {
        let y = if falling { vec![1.0, 0.0] } else { vec![0.0, 1.0] };
        Orifice::new(
            name,
            own.pressure_b,
            to,
            law,
            Opening::Spool {
                spool: state,
                curve: OpeningCurve::Table(OpeningTable::new(name, vec![0.0, 1.0], y).unwrap()),
                max_area: area,
                leakage: 1e-10,
            },
        )
        .unwrap()
    };
    model.add_element(Box::new(path("return", tank, true))).unwrap();
    model
        .add_element(Box::new(path("regen", own.pressure_a, false)))
        .unwrap();
    for id in cap_node
        .ids()
        .into_iter()
        .chain([rod_node.translation[1], rod_node.translation[2]])
        .chain(rod_node.rotation)
    {
        model.prescribe(id, Prescribed::Constant(0.0)).unwrap();
    }
    model.prescribe(tank, Prescribed::Constant(1e5)).unwrap();
    let mut u = vec![0.0; model.len()];
    for p in [own.pressure_a, own.pressure_b, tank] {
        u[p.0] = 1e5;
    }
    let mut record = Vec::new();
    let rod_x = rod_node.translation[0].0;
    solve_transient(
        &model,
        &State::at_rest(0.0, u),
        2.3,
        &TransientOptions::default(),
        |s| {
            record.push((X0 + s.u[rod_x], s.v[rod_x]));
        },
    )
    .unwrap();
    (
        record,
        q / geometry.area_a(),
        q / (geometry.area_a() - geometry.area_b()),
    )
}

/// Normal, regenerative and again normal cycle as the stroke passes the
/// limit switches at 0.1 m and 0.4 m: mean speeds over stroke bands clear
/// of the transitions equal the closed forms within 0.1 % (measured 6e-5,
/// 3e-6, 5e-6: the oil-column transients after each switch decay within the
/// first centimetres), and the regenerative speed is twice the normal one.
#[test]
fn regenerative_connection_doubles_the_rod_speed_for_equal_pump_flow() {
    let (record, v_normal, v_regen) = regenerative_run();
    assert!(
        (v_regen / v_normal - 2.0).abs() < 1e-12,
        "A_rod = A_A / 2 gives twice the speed"
    );
    let mean = |lo: f64, hi: f64| {
        let v: Vec<f64> = record
            .iter()
            .filter(|(x, _)| *x > lo && *x < hi)
            .map(|(_, v)| *v)
            .collect();
        assert!(v.len() > 3, "stroke band {lo}..{hi} has {} samples", v.len());
        v.iter().sum::<f64>() / v.len() as f64
    };
    let before = mean(0.06, 0.09);
    let during = mean(0.2, 0.35);
    let after = mean(0.45, 0.48);
    for (name, got, exact) in [
        ("normal", before, v_normal),
        ("regenerative", during, v_regen),
        ("normal again", after, v_normal),
    ] {
        assert!((got / exact - 1.0).abs() < 1e-3, "{name}: {got} m/s vs {exact} m/s");
    }
    assert!((during / before - 2.0).abs() < 2e-3, "speed ratio {}", during / before);
}
