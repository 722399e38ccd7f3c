//! Every fault of a description is reported at once, naming where it is.

use crate::machine::{Format, Machine, MachineError};

const BROKEN: &str = r#"
name = "broken"

[fluid]
density_kg_m3 = 870.0
bulk_modulus_mpa = 1500.0
viscosity_cst = 46.0

[[inputs]]
id = "cmd"
unit = "furlongs"

[[inputs]]
id = "cmd2"
unit = "pct"
channel = "spool_lift_bar"

[[hydraulics.nodes]]
id = "a"
volume_l = -1.0

[[hydraulics.nodes]]
id = "a"

[[hydraulics.components]]
type = "orifice"
id = "or-1"
from = "a"
to = "b"
diameter_mm = 2.0
opening = "nothing"

[[structure.nodes]]
id = "n1"
position_m = [0.0, 0.0, 0.0]

[[structure.elements]]
type = "beam"
id = "beam-12"
nodes = ["n1", "n40"]
section = "box"
"#;

#[test]
fn every_fault_is_listed_with_its_location() {
    let err = Machine::from_text(BROKEN, Format::Toml).unwrap_err();
    let MachineError::Invalid(faults) = &err else {
        panic!("expected consistency faults, got {err}")
    };
    let text = err.to_string();
    let expect = [
        "inputs[0] (cmd): unit \"furlongs\" is not a known unit",
        "inputs[1] (cmd2): channel \"spool_lift_bar\" is in bar, which cannot drive an input in pct",
        "hydraulics.nodes[1] (a): id \"a\" is used twice in hydraulics.nodes",
        "hydraulics.nodes[0] (a): volume_l must be zero or positive, got -1",
        "hydraulics.components[0] (orifice or-1): to refers to hydraulic node \"b\", which does not exist",
        "hydraulics.components[0] (orifice or-1): opening refers to input \"nothing\", which does not exist",
        "structure.elements[0] (beam-12): nodes[1] refers to node \"n40\", which does not exist",
        "structure.elements[0] (beam-12): section refers to section \"box\", which does not exist",
    ];
    for e in expect {
        assert!(text.contains(e), "missing fault `{e}` in:\n{text}");
    }
    assert_eq!(faults.len(), expect.len(), "{text}");
}

#[test]
fn syntax_errors_name_line_and_column() {
    let toml = "name = \"x\"\n[fluid]\ndensity_kg_m3 = \"heavy\"\n";
    match Machine::from_text(toml, Format::Toml).unwrap_err() {
        MachineError::Syntax { format, line, .. } => {
            assert_eq!(format, "TOML");
            assert_eq!(line, 3);
        }
        other => panic!("{other}"),
    }
    let json = "{\n  \"name\": \"x\",\n  \"hydraulics\": { \"nodes\": [ { \"id\": 3 } ] }\n}";
    match Machine::from_text(json, Format::Json).unwrap_err() {
        MachineError::Syntax {
            format, line, column, ..
        } => {
            assert_eq!(format, "JSON");
            assert_eq!(line, 3);
            assert!(column > 30, "column {column}");
        }
        other => panic!("{other}"),
    }
    let unknown_field = "name = \"x\"\ncolour = \"red\"\n";
    let err = Machine::from_text(unknown_field, Format::Toml).unwrap_err().to_string();
    assert!(err.contains("colour") && err.contains("line 2"), "{err}");
}

const BROKEN_SWITCHES: &str = r#"
name = "broken-switches"

[fluid]
density_kg_m3 = 870.0
bulk_modulus_mpa = 1500.0
viscosity_cst = 46.0

[[inputs]]
id = "cmd"
unit = "frac"
scenario = { kind = "constant", value = 1.0 }

[[hydraulics.nodes]]
id = "a"
volume_l = 1.0

[[hydraulics.nodes]]
id = "b"
volume_l = 1.0

[[hydraulics.components]]
type = "orifice"
id = "switched"
from = "a"
to = "b"
diameter_mm = 2.0
switch = "missing"

[[hydraulics.components]]
type = "orifice"
id = "both"
from = "a"
to = "b"
diameter_mm = 2.0
opening = "cmd"
switch = "missing"

[[limit_switches]]
id = "ls"
cylinder = "nope"
on_above_mm = 100.0
"#;

/// A limit switch on a missing cylinder, an orifice naming a missing switch
/// and one given both an opening input and a switch are each reported.
#[test]
fn limit_switch_faults_name_the_switch_and_the_orifice() {
    let text = Machine::from_text(BROKEN_SWITCHES, Format::Toml)
        .unwrap_err()
        .to_string();
    for expected in [
        "limit_switches[0] (ls): cylinder refers to cylinder \"nope\", which does not exist",
        "hydraulics.components[0] (orifice switched): switch refers to limit switch \"missing\", which does not exist",
        "hydraulics.components[1] (orifice both): give either opening or switch, not both",
    ] {
        assert!(text.contains(expected), "missing fault {expected:?} in\n{text}");
    }
}
