//! `spool.pade_order` on a directional valve: the command delay becomes a
//! Padé approximant whose states are unknowns of the model (seed 003
//! proportional valve; the element is tested against closed forms in
//! hyd/tests/proportional_valve_step_response.rs).

use crate::machine::{Format, Machine};

fn fig17_with_spool(spool: &str) -> String {
    let text = crate::machine::builtin::find("fig17-circuit").unwrap().text;
    let old = "spool = { natural_frequency_hz = 47.75, damping_ratio = 0.8 }";
    assert!(text.contains(old), "fig17-circuit spool line changed");
    text.replace(old, spool)
}

/// Order 2 adds the two delay states `<valve>.delay_0`, `<valve>.delay_1`;
/// without the entry there are none.
#[test]
fn pade_order_two_adds_two_delay_states() {
    let plain = Machine::from_text(&fig17_with_spool("spool = { delay_ms = 5.0 }"), Format::Toml).unwrap();
    let pade = Machine::from_text(
        &fig17_with_spool("spool = { delay_ms = 5.0, pade_order = 2 }"),
        Format::Toml,
    )
    .unwrap();
    assert_eq!(pade.model.len(), plain.model.len() + 2);
    for k in 0..2 {
        assert!(pade.model.unknowns.find(&format!("valve.delay_{k}")).is_some());
        assert!(plain.model.unknowns.find(&format!("valve.delay_{k}")).is_none());
    }
}

/// An order the approximant does not have is a fault naming the valve.
#[test]
fn pade_order_three_is_a_named_fault() {
    let err = Machine::from_text(
        &fig17_with_spool("spool = { delay_ms = 5.0, pade_order = 3 }"),
        Format::Toml,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("directional_valve valve"), "{err}");
}
