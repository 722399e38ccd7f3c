//! `hydrotwin modes --machine FILE [--count N]`: natural frequencies and
//! damping ratios of the whole coupled system (structure, cylinders and
//! hydraulics) linearised about its static equilibrium, lowest first.

use anyhow::Context;
use clap::Args;
use hydrotwin_core::solve::modes::linearized_modes;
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

/// Runs the command.
pub fn run(args: &ModesArgs) -> anyhow::Result<String> {
    let machine = load_machine(&args.machine)?;
    let (state, _) = equilibrium(&machine, args.time)?;
    let modes = linearized_modes(&machine.model, state.t, &state.u, &state.v, &state.a)
        .with_context(|| format!("modes of machine {}", machine.description.name))?;
    let list: Vec<_> = modes
        .iter()
        .take(args.count)
        .map(|m| {
            json!({
                "frequency_hz": m.frequency_hz,
                "damping_ratio": m.damping_ratio,
                "oscillatory": m.oscillatory,
            })
        })
        .collect();
    Ok(serde_json::to_string_pretty(&json!({
        "machine": machine.description.name,
        "modes": list,
    }))?)
}
