//! `hydrotwin modes --machine FILE [--count N]`: natural frequencies and
//! damping ratios of the whole coupled system (structure, cylinders and
//! hydraulics) linearised about its static equilibrium, lowest first, each
//! with its kind (oscillatory, decaying, growing, neutral) and a note on
//! what the kinds and damping ratios mean.

use anyhow::Context;
use clap::Args;
use hydrotwin_core::solve::modes::{ModeKind, linearized_spectrum};
use serde_json::json;

use super::equilibrium::equilibrium;
use super::machine_arg::load_machine;

/// Arguments of `hydrotwin modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Built-in machine name or description file (.json/.toml).
    #[arg(long)]
    pub machine: String,
    /// How many modes to print (lowest first).
    #[arg(long, default_value_t = 10)]
    pub count: usize,
    /// Time of the inputs at which the equilibrium is taken, s.
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
}

/// What the kinds and the damping ratio mean, printed with the modes.
pub const MODES_NOTE: &str = "damping_ratio is -Re(lambda)/|lambda|: 1 for a real decaying eigenvalue, \
0 for an undamped vibration, negative only for a growing mode (kind `growing`: the equilibrium is unstable). \
kind `neutral` is an eigenvalue 0 (|lambda| below neutral_below_rad_s, the round-off of this spectrum): \
not a vibration and not an instability but a family of equilibria - a conserved quantity of the states, such as \
the oil trapped in a closed chamber (pressure and piston position both describe it) or the stuck LuGre bristle \
(dz/dt = v at rest), or a direction without stiffness; carried_by names the unknowns it moves; \
its damping_ratio is not defined and printed as null.";

/// Runs the command.
pub fn run(args: &ModesArgs) -> anyhow::Result<String> {
    let machine = load_machine(&args.machine)?;
    let (state, _) = equilibrium(&machine, args.time)?;
    let spectrum = linearized_spectrum(&machine.model, state.t, &state.u, &state.v, &state.a)
        .with_context(|| format!("modes of machine {}", machine.description.name))?;
    let list: Vec<_> = spectrum
        .modes
        .iter()
        .take(args.count)
        .map(|m| {
            let mut mode = json!({
                "frequency_hz": m.frequency_hz,
                "damping_ratio": (m.kind != ModeKind::Neutral).then_some(m.damping_ratio),
                "kind": m.kind,
                "oscillatory": m.oscillatory,
            });
            if !m.carried_by.is_empty() {
                mode["carried_by"] = json!(m.carried_by);
            }
            mode
        })
        .collect();
    Ok(serde_json::to_string_pretty(&json!({
        "machine": machine.description.name,
        "modes": list,
        "neutral_below_rad_s": spectrum.neutral_below_rad_s,
        "note": MODES_NOTE,
    }))?)
}
