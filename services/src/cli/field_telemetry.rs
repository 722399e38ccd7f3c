//! `hydrotwin field-telemetry --recipe RECIPE.toml --out FILE.csv`: runs the
//! truth variant a recipe describes (tests/field/, docs/validation.md) and
//! writes what its logger records, in the telemetry convention (epoch `t`
//! when the recipe gives a start time, else `time_s`; one column per
//! channel with its unit; a missing sample is an empty cell). Prints a JSON
//! summary of the truth: its lifts and the channels written.

use std::io::Write;

use anyhow::Context;
use clap::Args;
use hydrotwin_core::twin::FieldRecipe;
use hydrotwin_core::units::{Dimension, Unit};
use serde_json::json;

use super::machine_arg::load_machine;

/// Arguments of `hydrotwin field-telemetry`.
#[derive(Debug, Args)]
pub struct FieldTelemetryArgs {
    /// The recipe (TOML): machine, truth variant, logger.
    #[arg(long)]
    pub recipe: String,
    /// Output CSV file.
    #[arg(long)]
    pub out: String,
}

/// Decimals a channel is written with: pressures to 0.1 mbar, lengths to
/// 1 um, other channels as computed.
fn decimals(channel: &str) -> Option<usize> {
    let (_, unit) = Unit::split_suffix(channel)?;
    match unit.dimension() {
        Dimension::Pressure => Some(4 + unit.from_si(Unit::Bar.to_si(1.0)).log10().round().max(0.0) as usize),
        Dimension::Length => Some(3 + unit.from_si(Unit::Millimetre.to_si(1.0)).log10().round().max(0.0) as usize),
        _ => None,
    }
}

/// Runs the command.
pub fn run(args: &FieldTelemetryArgs) -> anyhow::Result<String> {
    let text = std::fs::read_to_string(&args.recipe).with_context(|| format!("{}: cannot read", args.recipe))?;
    let recipe = FieldRecipe::parse(&text).with_context(|| args.recipe.clone())?;
    let nominal = load_machine(&recipe.machine)?;
    let field = recipe.make(&nominal.description).with_context(|| args.recipe.clone())?;
    let duty = &field.telemetry;
    let mut out = std::io::BufWriter::new(
        std::fs::File::create(&args.out).with_context(|| format!("{}: cannot create", args.out))?,
    );
    let time_column = if recipe.start_unix_s.is_some() { "t" } else { "time_s" };
    let names: Vec<&str> = duty.channels.iter().map(|c| c.name.as_str()).collect();
    writeln!(out, "{time_column},{}", names.join(","))?;
    let places: Vec<Option<usize>> = names.iter().map(|n| decimals(n)).collect();
    for (i, t) in duty.time_s.iter().enumerate() {
        let mut line = match recipe.start_unix_s {
            Some(start) => format!("{:.3}", start + t),
            None => format!("{t:.4}"),
        };
        for (c, p) in duty.channels.iter().zip(&places) {
            let v = c.values[i];
            line.push(',');
            if v.is_finite() {
                match p {
                    Some(p) => line.push_str(&format!("{v:.p$}")),
                    None => line.push_str(&format!("{v}")),
                }
            }
        }
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    let lifts: Vec<_> = recipe
        .truth
        .lifts
        .iter()
        .map(|l| json!({"pick_up_s": l.pick_up_s, "set_down_s": l.set_down_s, "mass_kg": l.mass_kg}))
        .collect();
    Ok(serde_json::to_string_pretty(&json!({
        "machine": recipe.machine,
        "samples": duty.time_s.len(),
        "channels": names,
        "truth_lifts": lifts,
        "truth_steps": field.output.report.steps,
    }))?)
}
