//! `hydrotwin rainflow`: the cycles of a stress history in counting order.

use std::fmt::Write;

use clap::Args;
use hydrotwin_core::fatigue::{Cycle, RainflowCounter, Reversal};
use serde::Serialize;

use super::Format;
use super::input::HistoryArgs;

#[derive(Debug, Args)]
pub struct RainflowArgs {
    #[command(flatten)]
    pub history: HistoryArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: Format,
}

/// The JSON output: every cycle in ASTM E1049-85 counting order (those closed
/// during the history, those its last point closes, then the residue's half
/// cycles), and the residue: the reversals left unmatched at the end.
#[derive(Debug, Serialize)]
struct RainflowOutput {
    cycles: Vec<Cycle>,
    residue: Vec<Reversal>,
}

pub fn run(args: &RainflowArgs) -> anyhow::Result<String> {
    let samples = args.history.read_mpa()?;
    let mut counter = RainflowCounter::new(args.history.hysteresis)?;
    let mut cycles = Vec::new();
    for chunk in samples.chunks(args.history.chunk()) {
        counter.feed_transactional(chunk, &mut cycles)?;
    }
    let residue = counter.residue_cycles(&mut cycles);
    let output = RainflowOutput { cycles, residue };
    Ok(match args.format {
        Format::Json => serde_json::to_string_pretty(&output)?,
        Format::Table => table(&output),
    })
}

fn table(output: &RainflowOutput) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>12} {:>12} {:>6} {:>10} {:>10}",
        "range_mpa", "mean_mpa", "count", "start", "end"
    );
    for c in &output.cycles {
        let _ = writeln!(
            s,
            "{:>12.4} {:>12.4} {:>6.1} {:>10} {:>10}",
            c.range, c.mean, c.count, c.start, c.end
        );
    }
    let total: f64 = output.cycles.iter().map(|c| c.count).sum();
    let _ = writeln!(s, "total cycles {total}");
    let residue: Vec<String> = output
        .residue
        .iter()
        .map(|r| format!("{}@{}", r.value, r.index))
        .collect();
    let _ = write!(s, "residue (value@index) {}", residue.join(" "));
    s
}
