//! The consistent initial state under a load that pulls its cylinders: a
//! container hanging on the hooklift's frame, which its two cylinders lift
//! by retracting. Seed 000 ch. 3.2 sets the rod side at its low pressure
//! and the cap side to `F / A`; for a pulling load that gives a cap side
//! far below vacuum (about -35 bar gauge with 3500 kg). Oil cannot carry
//! tension: the rod side carries the load, the cap side stays at its
//! initial pressure, and the state satisfies the coupled residual.

use hydrotwin_core::machine::payload::{LiftSpec, PayloadMassSpec};
use hydrotwin_core::machine::{Machine, builtin};
use hydrotwin_core::twin::{INITIAL_RESIDUAL_LIMIT, initial_state};

/// Gauge pressure of vacuum, Pa.
const VACUUM_GAUGE_PA: f64 = -101_325.0;

#[test]
fn a_pulling_container_is_held_by_the_rod_sides() {
    let mut d = builtin::find("hooklift").unwrap().build().unwrap().description;
    d.payloads[0].mass = PayloadMassSpec::Lifts {
        lifts: vec![LiftSpec {
            pick_up_s: None,
            set_down_s: None,
            mass_kg: 3500.0,
        }],
    };
    let machine = Machine::build(d).unwrap();
    let start = initial_state(&machine).unwrap();
    assert!(start.residual_norm < INITIAL_RESIDUAL_LIMIT, "{start:?}");
    for c in &machine.cylinders {
        let chambers = c.unknowns.unwrap();
        let (p_a, p_b) = (
            start.state.u[chambers.pressure_a.0],
            start.state.u[chambers.pressure_b.0],
        );
        assert!(p_a >= VACUUM_GAUGE_PA, "{}: cap side {} bar", c.id, p_a * 1e-5);
        // the container's weight on the rod side: tens of bar
        assert!(p_b > 50e5, "{}: rod side {} bar", c.id, p_b * 1e-5);
    }
}
