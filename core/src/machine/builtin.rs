//! Built-in machines: description files shipped with Hydrotwin that a user
//! can list, print, copy and edit.

use super::build::Machine;
use super::fault::MachineError;
use super::load::Format;

/// A built-in machine: its name, a one-line summary and its file text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Builtin {
    /// Name, as `--machine NAME` takes it.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// The description file (TOML).
    pub text: &'static str,
}

/// All built-in machines.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "fig17-circuit",
        summary: "seed 000 Figure 17 hydraulic circuit: pump, relief valve, 4/3 valve, four lines, cylinder chambers as volumes",
        text: include_str!("../../machines/fig17-circuit.toml"),
    },
    Builtin {
        name: "cmm-lift",
        summary: "seed 000 ch. 3 CMM lift: lift and tilt arm beams, 9000 kg cassette, hydraulic lift cylinder on the Figure 17 circuit",
        text: include_str!("../../machines/cmm-lift.toml"),
    },
    Builtin {
        name: "cmm-lift-rod-linear",
        summary: "cmm-lift with the lift cylinder as a length-controlled rod, simulation case 1, linear length function",
        text: include_str!("../../machines/cmm-lift-rod-linear.toml"),
    },
    Builtin {
        name: "cmm-lift-rod-hermite",
        summary: "cmm-lift with the lift cylinder as a length-controlled rod, simulation case 1, Hermite length function",
        text: include_str!("../../machines/cmm-lift-rod-hermite.toml"),
    },
    Builtin {
        name: "cmm-lift-rod-combined",
        summary: "cmm-lift with the lift cylinder as a length-controlled rod, simulation case 2, Hermite ramp-in joined to a linear length function",
        text: include_str!("../../machines/cmm-lift-rod-combined.toml"),
    },
    Builtin {
        name: "hooklift",
        summary: "seed 001 hooklift: flexible middle frame, two cylinders on opposite sides, load holding valve, regenerative fast loading switched by limit switches",
        text: include_str!("../../machines/hooklift.toml"),
    },
    Builtin {
        name: "hooklift-reduced",
        summary: "hooklift with the middle frame as a Craig-Bampton reduced flexible body (seed 001 ch. 2.2) on its joints, cylinder pins and hook arm",
        text: include_str!("../../machines/hooklift-reduced.toml"),
    },
    Builtin {
        name: "forwarder-loader",
        summary: "seed 003 forwarder loader: slew, lift, tilt through a four-bar linkage, two telescopic extensions, four proportional valves with spool dynamics, hoses, tanh (extension) and LuGre (slew, lift, tilt) friction and end stops",
        text: include_str!("../../machines/forwarder-loader.toml"),
    },
];

/// The built-in machine of that name.
pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

impl Builtin {
    /// Builds the machine.
    pub fn build(&self) -> Result<Machine, MachineError> {
        Machine::from_text(self.text, Format::Toml)
    }
}
