//! Energy balance of a mass lifted by a cylinder fed with a constant flow,
//! its rod-side chamber draining through one sharp orifice to the tank
//! (no seal friction): every term has a closed form once the piston runs
//! at its steady speed.
//!
//! ```text
//!        m g  |                     steady state (seed 002 eq. 6.3, seed 000 eq. 88):
//!         [mass]                    v   = Q / A_A
//!           |  rod                  Q_B = A_B v,  p_B = rho / 2 (Q_B / (Cd A_0))^2
//!     +-----+-----+                 p_A = (m g + A_B p_B) / A_A
//!     |  B  |     |--orifice--> tank
//!     |-----+-----|                 over a window dt at steady state:
//!     |  A        |<-- pump Q       E_pump = p_A Q dt, E_loss = p_B Q_B dt,
//!     +-----------+                 dE_pot = m g v dt, dE_kin = 0, dE_fluid = 0
//!          /// cap (fixed)
//! ```
//!
//! From rest (p_A = m g / A_A, p_B = 0) to the end the kinetic energy
//! grows by `m v^2 / 2` and the balance
//! `E_pump - E_loss - dE_fluid = dE_kin + dE_pot` closes; the closure left
//! is the integrator's energy error.

use hydrotwin_core::coupled::{Cylinder, CylinderConnection, CylinderGeometry, Friction};
use hydrotwin_core::hyd::{Fluid, Orifice, Pump, PumpFlow};
use hydrotwin_core::mech::{Gravity, GravityPoint, PointMass, add_node};
use hydrotwin_core::model::{EnergyTerm, Field, Model, Order, Prescribed};
use hydrotwin_core::solve::{Output, State, Transient, TransientOptions};
use hydrotwin_core::twin::EnergyMeter;
use nalgebra::{Matrix3, Vector3};

const MASS: f64 = 2000.0;
const G: f64 = 9.81;
const FLOW: f64 = 10e-3 / 60.0;
const ORIFICE_RADIUS: f64 = 1e-3;

/// The lift cylinder of seed 000 Table 1 (125/80 mm, stroke 454 mm), 0.2 l dead volumes.
fn geometry() -> CylinderGeometry {
    CylinderGeometry {
        piston_diameter: 0.125,
        rod_diameter: 0.08,
        stroke: 0.454,
        dead_volume_a: 2e-4,
        dead_volume_b: 2e-4,
        length_at_zero_stroke: 1.0,
    }
}

struct Rig {
    model: Model,
    initial: State,
    rod_x: usize,
    p_a: usize,
    p_b: usize,
}

/// The cylinder stands along x (gravity along -x) at 0.1 m stroke.
fn rig() -> Rig {
    let g = geometry();
    let fluid = Fluid::seed000_table1();
    let mut model = Model::new();
    let cap_node = add_node(&mut model, "cap", 1e-3, 1e-3);
    let rod_node = add_node(&mut model, "rod", 1e-3, 1e-3);
    let own = Cylinder::add_unknowns(&mut model.unknowns, "lift", &Friction::None);
    let cylinder = Cylinder::new(
        "lift",
        g,
        Friction::None,
        fluid,
        CylinderConnection {
            cap_position: [0.0; 3],
            rod_position: [g.length_at_zero_stroke + 0.1, 0.0, 0.0],
            cap: cap_node.translation,
            rod: rod_node.translation,
            pressure_a: own.pressure_a,
            pressure_b: own.pressure_b,
            bristle: own.bristle,
        },
    )
    .unwrap();
    model.add_element(Box::new(cylinder)).unwrap();
    let load = PointMass::new("load", rod_node, MASS, Matrix3::zeros()).unwrap();
    model.add_element(Box::new(load)).unwrap();
    let weight = Gravity::new(
        "gravity",
        Vector3::new(-G, 0.0, 0.0),
        None,
        &[GravityPoint::at_node(rod_node.translation, MASS)],
    )
    .unwrap();
    model.add_element(Box::new(weight)).unwrap();
    let tank = model.unknowns.add("tank.p", Order::First, Field::Pressure, 1e5);
    let pump = Pump::new("pump", tank, own.pressure_a, PumpFlow::Constant(FLOW), 0.0, None).unwrap();
    model.add_element(Box::new(pump)).unwrap();
    let orifice = Orifice::circular("orifice", own.pressure_b, tank, ORIFICE_RADIUS, &fluid).unwrap();
    model.add_element(Box::new(orifice)).unwrap();
    let rod = rod_node.translation;
    for id in cap_node
        .ids()
        .into_iter()
        .chain([rod[1], rod[2]])
        .chain(rod_node.rotation)
    {
        model.prescribe(id, Prescribed::Constant(0.0)).unwrap();
    }
    model.prescribe(tank, Prescribed::Constant(0.0)).unwrap();
    let mut u = vec![0.0; model.len()];
    u[own.pressure_a.0] = MASS * G / g.area_a();
    Rig {
        initial: State::at_rest(0.0, u),
        model,
        rod_x: rod[0].0,
        p_a: own.pressure_a.0,
        p_b: own.pressure_b.0,
    }
}

/// Steady state `(v, p_A, p_B, Q_B)` in closed form (turbulent orifice, Cd = 0.611).
fn steady() -> (f64, f64, f64, f64) {
    let g = geometry();
    let fluid = Fluid::seed000_table1();
    let v = FLOW / g.area_a();
    let q_b = g.area_b() * v;
    let a0 = std::f64::consts::PI * ORIFICE_RADIUS * ORIFICE_RADIUS;
    let p_b = 0.5 * fluid.density * (q_b / (0.611 * a0)).powi(2);
    let p_a = (MASS * G + g.area_b() * p_b) / g.area_a();
    (v, p_a, p_b, q_b)
}

fn relative(x: f64, of: f64) -> f64 {
    (x / of - 1.0).abs()
}

/// Whole run from rest (0-6 s) and a steady window (4-6 s): the steady
/// speed and pressures within 1e-4 (the oil-column mode has died out by
/// 4 s), every window term within 1e-4 of its closed form, the kinetic
/// energy at the end within 1e-4 of `m v^2 / 2`, and both balances closed
/// within 1e-4 of the pump energy.
#[test]
fn mass_on_cylinder_energy_terms_match_their_closed_forms() {
    let r = rig();
    let options = TransientOptions {
        output: Output::EveryStep,
        ..TransientOptions::default()
    };
    let mut transient = Transient::new(&r.model, &r.initial, &options).unwrap();
    let mut whole = EnergyMeter::new(&r.model);
    transient.run_to(4.0, |s| whole.record(s)).unwrap();
    let (v, p_a, p_b, q_b) = steady();
    let s = &transient.state;
    assert!(relative(s.v[r.rod_x], v) < 1e-4, "v {} vs {v}", s.v[r.rod_x]);
    assert!(relative(s.u[r.p_a], p_a) < 1e-4, "p_A {} vs {p_a}", s.u[r.p_a]);
    assert!(relative(s.u[r.p_b], p_b) < 1e-4, "p_B {} vs {p_b}", s.u[r.p_b]);

    let mut steady_window = EnergyMeter::new(&r.model);
    steady_window.record(&transient.state);
    transient
        .run_to(6.0, |s| {
            whole.record(s);
            steady_window.record(s);
        })
        .unwrap();
    let w = steady_window.balance();
    let dt = w.t_end_s - w.t_start_s;
    assert!((dt - 2.0).abs() < 1e-12);
    assert!(relative(w.supplied_j, p_a * FLOW * dt) < 1e-4, "{w:?}");
    assert!(relative(w.losses_j, p_b * q_b * dt) < 1e-4, "{w:?}");
    assert!(relative(w.potential_j, MASS * G * v * dt) < 1e-4, "{w:?}");
    assert!(w.kinetic_j.abs() < 1e-4 * w.supplied_j, "{w:?}");
    assert!(w.fluid_j.abs() < 1e-4 * w.supplied_j, "{w:?}");
    assert!(w.relative_closure().abs() < 1e-4, "{w:?}");
    // the cylinder passes the pump energy, less the orifice loss, to the load
    let transfer = w.of_element("lift", EnergyTerm::TransferPower);
    assert!(
        relative(
            transfer,
            (p_a * geometry().area_a() - p_b * geometry().area_b()) * v * dt
        ) < 1e-4
    );

    let b = whole.balance();
    eprintln!("steady window {w:?}\nwhole run {b:?}");
    assert!(relative(b.kinetic_j, 0.5 * MASS * v * v) < 1e-4, "{b:?}");
    let x = transient.state.u[r.rod_x];
    assert!(relative(b.potential_j, MASS * G * x) < 1e-9, "{b:?}");
    assert!(
        b.relative_closure().abs() < 1e-4,
        "closure {:.3e} of {b:?}",
        b.relative_closure()
    );
}
