//! A telescopic extension driven by a cylinder (seed 003: extension 1 of the
//! forwarder loader): node B slides along x in a sliding joint on the fixed
//! node A, a cylinder between A and B is fed a constant flow `Q` into
//! chamber A and drains chamber B through an orifice to the tank. At steady
//! speed continuity gives the slide rate `Q / A_A`, and the slide
//! coordinate equals B's travel along the axis.
//!
//! ```text
//!   A (fixed) o==[ cylinder ]==> B (200 kg)     B slides along x on A
//! ```

use nalgebra::{Matrix3, Vector3};

use super::*;
use crate::hyd::orifice::CD_SHARP;
use crate::hyd::{Fluid, Opening, Orifice, OrificeLaw, Pump, PumpFlow};
use crate::mech::{PointMass, SlidingJoint, add_node};
use crate::model::{Field, Model, Order, Prescribed};
use crate::solve::{State, TransientOptions, solve_transient};

/// Slide rate from successive slide values in the last 0.3 s of a 1.5 s run
/// equals `Q / A_A` within 1e-3 (the start-up transient has decayed; the
/// joint's transverse penalty carries no load here), and the slide
/// coordinate equals B's displacement along x within the penalty compliance.
#[test]
fn cylinder_drives_the_slide_at_q_over_a_a() {
    let fluid = Fluid::seed000_table1();
    let geometry = CylinderGeometry {
        piston_diameter: 0.08,
        rod_diameter: 0.05,
        stroke: 1.0,
        dead_volume_a: 1e-4,
        dead_volume_b: 1e-4,
        length_at_zero_stroke: 0.9,
    };
    let q = 20.0 / 60_000.0;
    let mut model = Model::new();
    let a = add_node(&mut model, "a", 1e-3, 1e-3);
    let b = add_node(&mut model, "b", 1e-3, 1e-3);
    let slide = model.unknowns.add("ext.s", Order::Algebraic, Field::Displacement, 1e-3);
    let (xa, xb) = (Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0));
    model
        .add_element(Box::new(
            SlidingJoint::new("ext", [a, b], [xa, xb], Vector3::x(), slide, 1e9, 1e8).unwrap(),
        ))
        .unwrap();
    model
        .add_element(Box::new(
            PointMass::new("boom", b, 200.0, Matrix3::identity() * 5.0).unwrap(),
        ))
        .unwrap();
    let friction = Friction::None;
    let own = Cylinder::add_unknowns(&mut model.unknowns, "cyl", &friction);
    let cylinder = Cylinder::new(
        "cyl",
        geometry,
        friction,
        fluid,
        CylinderConnection {
            cap_position: [0.0; 3],
            rod_position: [1.0, 0.0, 0.0],
            cap: a.translation,
            rod: b.translation,
            pressure_a: own.pressure_a,
            pressure_b: own.pressure_b,
            bristle: own.bristle,
        },
    )
    .unwrap();
    model.add_element(Box::new(cylinder)).unwrap();
    let tank = model.unknowns.add("tank.p", Order::First, Field::Pressure, 1e5);
    model
        .add_element(Box::new(
            Pump::new("pump", tank, own.pressure_a, PumpFlow::Constant(q), 0.0, None).unwrap(),
        ))
        .unwrap();
    let law = OrificeLaw::new("return", &fluid, CD_SHARP, 6e-3, 10.0).unwrap();
    model
        .add_element(Box::new(
            Orifice::new("return", own.pressure_b, tank, law, Opening::Fixed(2e-5)).unwrap(),
        ))
        .unwrap();
    for id in a.ids() {
        model.prescribe(id, Prescribed::Constant(0.0)).unwrap();
    }
    model.prescribe(tank, Prescribed::Constant(1e5)).unwrap();
    let mut u = vec![0.0; model.len()];
    for p in [own.pressure_a, own.pressure_b, tank] {
        u[p.0] = 1e5;
    }
    let mut record = Vec::new();
    let (bx, s_id) = (b.translation[0].0, slide.0);
    solve_transient(
        &model,
        &State::at_rest(0.0, u),
        1.5,
        &TransientOptions::default(),
        |s| {
            record.push((s.t, s.u[s_id], s.u[bx]));
        },
    )
    .unwrap();
    let tail: Vec<_> = record.iter().filter(|r| r.0 > 1.2).collect();
    let (first, last) = (tail[0], tail[tail.len() - 1]);
    let rate = (last.1 - first.1) / (last.0 - first.0);
    let exact = q / geometry.area_a();
    assert!((rate / exact - 1.0).abs() < 1e-3, "slide rate {rate} vs {exact}");
    for r in &record {
        assert!((r.1 - r.2).abs() < 1e-6, "slide {} vs travel {}", r.1, r.2);
    }
}
