//! Bad input to load handling never gives a silent nominal payload: a
//! load-cell input in the wrong unit is a fault naming the payload and the
//! input; a duty cycle without the channels estimation needs keeps the
//! file's payload and says which channel is missing; an absurd estimate is
//! flagged naming the channels it came from.

use hydrotwin_core::machine::payload::PayloadMassSpec;
use hydrotwin_core::machine::{InputSpec, Machine, builtin};
use hydrotwin_core::twin::payload::PayloadSource;
use hydrotwin_core::twin::{FieldRecipe, RunOptions, run};

fn recipe() -> FieldRecipe {
    let path = format!(
        "{}/../tests/field/cmm-lift-payloads-1000hz.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut r = FieldRecipe::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
    r.logger.rate_hz = 100.0;
    r
}

/// A payload whose mass input is in bar is a fault naming both.
#[test]
fn a_load_cell_input_in_a_pressure_unit_is_a_named_fault() {
    let mut d = builtin::find("cmm-lift").unwrap().build().unwrap().description;
    d.inputs.push(InputSpec {
        id: "load-cell".into(),
        unit: "bar".into(),
        channel: Some("payload_bar".into()),
        scenario: None,
    });
    d.payloads[0].mass = PayloadMassSpec::Input {
        input: "load-cell".into(),
    };
    let e = Machine::build(d).unwrap_err().to_string();
    assert!(
        e.contains("payloads[0] (cassette)") && e.contains("\"load-cell\" is not in a mass unit"),
        "{e}"
    );
}

/// Without the stroke channel the run keeps the file's rated cassette and
/// its report names the missing channel.
#[test]
fn missing_stroke_channel_is_reported_not_silent() {
    let nominal = builtin::find("cmm-lift").unwrap().build().unwrap();
    let mut r = recipe();
    r.logger.omit = vec!["x_lift_mm".into()];
    let telemetry = r.make(&nominal.description).unwrap().telemetry;
    let mut twin = nominal;
    let out = run(&mut twin, Some(&telemetry), &RunOptions::default(), &mut |_| {}).unwrap();
    match &out.payloads[0].source {
        PayloadSource::File { reason } => {
            assert!(
                reason.contains("x_lift_mm") && reason.contains("lift-cylinder"),
                "{reason}"
            )
        }
        other => panic!("expected the file's payload with a reason, got {other:?}"),
    }
}

/// A 200 bar offset on the A-chamber transmitter makes the cassette look
/// several times heavier than rated: the lift is flagged with the channels.
#[test]
fn an_absurd_estimate_is_flagged_with_its_channels() {
    let nominal = builtin::find("cmm-lift").unwrap().build().unwrap();
    let mut r = recipe();
    r.logger.offsets.insert("p_lift_a_bar".into(), 200.0);
    let telemetry = r.make(&nominal.description).unwrap().telemetry;
    let mut twin = nominal;
    let out = run(&mut twin, Some(&telemetry), &RunOptions::default(), &mut |_| {}).unwrap();
    let lifts = &out.payloads[0].lifts;
    assert!(!lifts.is_empty(), "{:?}", out.payloads);
    let flag = lifts[0].flag.as_deref().unwrap_or_else(|| panic!("no flag: {lifts:?}"));
    assert!(flag.contains("p_lift_a_bar") && flag.contains("rated"), "{flag}");
}
