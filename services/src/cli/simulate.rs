//! `hydrotwin simulate --machine NAME|FILE [--input SIGNALS.csv] --out OUT.csv [--rrd RUN.rrd]`:
//! runs the machine from its static equilibrium over its scenario or over
//! recorded signals (`hydrotwin_core::twin::run`), writes the requested
//! quantities as CSV (time_s plus columns named with their units),
//! optionally a Rerun recording of the run (docs/recordings.md), and
//! prints a JSON summary. A long run shows its progress on a terminal.

use std::io::Write;

use anyhow::{Context, anyhow};
use clap::Args;
use hydrotwin_core::twin::{self, RunOptions};
use serde_json::json;

use super::machine_arg::load_machine;
use super::progress::TerminalProgress;
use crate::domain::PayloadSummary;
use crate::recording::{RecordingData, RecordingOptions, RecordingProperties, UpAxis, save_rrd};
use crate::telemetry::{DutyCycleFile, read_table};

/// Arguments of `hydrotwin simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Built-in machine name or description file (.json/.toml).
    #[arg(long)]
    pub machine: String,
    /// Signals CSV: `time_s` (or `t`, epoch seconds) and one column per
    /// channel named `<what>_<unit>`; each channel drives the machine input
    /// that names it. Without it the machine's own scenario runs.
    #[arg(long)]
    pub input: Option<String>,
    /// Output CSV file.
    #[arg(long)]
    pub out: String,
    /// End time, s (default: the last input sample, or the machine's `t_end_s`).
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Comma-separated output columns (default: all; an unknown name lists them).
    #[arg(long, value_delimiter = ',')]
    pub outputs: Option<Vec<String>>,
    /// Keep the machine file's payloads instead of estimating their lifts
    /// from the chamber pressures and strokes of `--input`.
    #[arg(long)]
    pub payload_from_file: bool,
    /// Also write a Rerun recording of the run (deformed structure, cylinders,
    /// pressures, flows, strokes, stresses, valve events); open it with `rerun RUN.rrd`.
    #[arg(long)]
    pub rrd: Option<String>,
}

fn read_duty_cycle(path: &str) -> anyhow::Result<DutyCycleFile> {
    let file = std::fs::File::open(path).with_context(|| format!("{path}: cannot open"))?;
    Ok(DutyCycleFile::from_table(read_table(file, path)?)?)
}

/// The CSV column of a hot spot's stress.
fn hot_spot_column(id: &str) -> String {
    format!("stress_hs_{id}_mpa")
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> anyhow::Result<String> {
    let mut machine = load_machine(&args.machine)?;
    if args.payload_from_file {
        machine.payloads.iter_mut().for_each(|p| p.estimate = false);
    }
    let duty = args.input.as_deref().map(read_duty_cycle).transpose()?;
    // columns: every quantity, then every hot-spot stress (MPa)
    let mut names: Vec<String> = machine.quantities.iter().map(|q| q.name.clone()).collect();
    names.extend(machine.hot_spots.iter().map(|h| hot_spot_column(&h.id)));
    let columns: Vec<usize> = match &args.outputs {
        None => (0..names.len()).collect(),
        Some(wanted) => wanted
            .iter()
            .map(|n| {
                names.iter().position(|q| q == n).ok_or_else(|| {
                    anyhow!(
                        "--outputs: machine {} has no output {n} (outputs: {})",
                        machine.description.name,
                        names.join(", ")
                    )
                })
            })
            .collect::<Result<_, _>>()?,
    };
    let options = RunOptions {
        t_end_s: args.t_end,
        ..RunOptions::default()
    };
    let mut progress = TerminalProgress::new(&machine.description.name);
    let output = twin::run(&mut machine, duty.as_ref().map(|d| &d.duty), &options, &mut |p| {
        progress.update(p)
    })
    .map_err(|e| match duty.as_ref().and_then(|d| d.locate(&e)) {
        Some(located) => anyhow!(located),
        None => anyhow!(e),
    })?;
    drop(progress);

    let mut out = std::io::BufWriter::new(
        std::fs::File::create(&args.out).with_context(|| format!("{}: cannot create", args.out))?,
    );
    let header: Vec<&str> = std::iter::once("time_s")
        .chain(columns.iter().map(|&c| names[c].as_str()))
        .collect();
    writeln!(out, "{}", header.join(","))?;
    let nq = output.quantities.len();
    for (row, t) in output.time_s.iter().enumerate() {
        let mut line = format!("{t}");
        for &c in &columns {
            let value = if c < nq {
                output.quantities[c].values[row]
            } else {
                output.hot_spots[c - nq].stress_pa[row] * 1e-6
            };
            line.push(',');
            line.push_str(&value.to_string());
        }
        writeln!(out, "{line}")?;
    }
    out.flush()?;

    if let Some(path) = &args.rrd {
        let options = RecordingOptions {
            up_axis: machine
                .description
                .structure
                .gravity_m_s2
                .map_or(UpAxis::Y, UpAxis::from_gravity),
            ..RecordingOptions::default()
        };
        let mut data = RecordingData::from_run(&machine.description.name, &output).with_layout_of(&machine.description);
        data.properties = RecordingProperties::default()
            .with("machine", machine.description.name.as_str())
            .with("input", args.input.as_deref().unwrap_or("the machine's scenario"));
        save_rrd(std::path::Path::new(path), &data, &options).context("--rrd")?;
    }

    let r = output.report;
    let t_end = output.time_s.last().copied().unwrap_or(0.0);
    Ok(serde_json::to_string_pretty(&json!({
        "machine": machine.description.name,
        "unknowns": machine.model.len(),
        "simulated_time_s": t_end,
        "wall_time_s": output.wall_time_s,
        "real_time_factor": t_end / output.wall_time_s.max(1e-9),
        "steps": r.steps,
        "rejected_steps": r.rejected_steps,
        "newton_iterations": r.newton_iterations,
        "factorizations": r.factorizations,
        "jacobian_assemblies": r.jacobian_assemblies,
        "residual_evaluations": r.residual_evaluations,
        "static_newton_iterations": output.static_newton_iterations,
        "initial_residual_norm": output.initial_residual_norm,
        "rows": output.time_s.len(),
        "sensors": output.sensors.iter().map(|f| json!({
            "sensor": f.sensor,
            "quantity": f.quantity,
            "channel": f.channel,
            "unit": f.unit,
            "rms_error": f.rms_error,
            "max_error": f.max_error,
            "samples": f.samples,
            "noise_sd": f.noise_sd,
            "follows": f.follows,
        })).collect::<Vec<_>>(),
        "payloads": output.payloads.iter().map(PayloadSummary::of).collect::<Vec<_>>(),
        "drive_modes": output.drive_modes.iter().map(|(id, m)| (id.clone(), json!(format!("{m:?}").to_lowercase())))
            .collect::<serde_json::Map<_, _>>(),
        "events": output.events.iter().map(|(t, e)| json!({"time_s": t, "event": e})).collect::<Vec<_>>(),
        "out": args.out,
        "rrd": args.rrd,
    }))?)
}
