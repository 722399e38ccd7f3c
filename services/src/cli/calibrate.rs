//! `hydrotwin calibrate --machine M --input T1.csv [--input T2.csv ...]
//! [--parameters P1,P2] --out calibrated.toml`: fits the machine file's
//! `[[calibration.parameters]]` (or the named subset) to the sensor
//! channels of the duty cycles (`hydrotwin_core::twin::calibration`, see
//! docs/calibration.md), prints the estimates with their standard errors and
//! correlations, the warnings, the fit per channel before and after and the
//! lifts estimated with them, and writes the calibrated machine file. On any
//! error nothing is written.

use std::io::Write;

use anyhow::{Context, anyhow};
use clap::Args;
use hydrotwin_core::machine::Format as FileFormat;
use hydrotwin_core::twin::calibration::{Calibration, CalibrationOptions, calibrate};
use serde_json::json;

use super::Format;
use super::machine_arg::load_machine;
use crate::telemetry::{DutyCycleFile, read_table};
use crate::twin::CalibrationReport;

/// Arguments of `hydrotwin calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Built-in machine name or description file (.json/.toml) with `[[calibration.parameters]]`.
    #[arg(long)]
    pub machine: String,
    /// Telemetry CSV of a duty cycle (repeat for several).
    #[arg(long, required = true)]
    pub input: Vec<String>,
    /// Comma-separated paths to calibrate (default: every listed parameter).
    #[arg(long, value_delimiter = ',')]
    pub parameters: Option<Vec<String>>,
    /// Where to write the calibrated machine file (.toml or .json).
    #[arg(long)]
    pub out: String,
    /// Levenberg-Marquardt iterations before giving up.
    #[arg(long, default_value_t = 15)]
    pub max_iterations: usize,
    /// Report format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// Runs the command.
pub fn run(args: &CalibrateArgs) -> anyhow::Result<String> {
    let machine = load_machine(&args.machine)?;
    let mut duties = Vec::new();
    for path in &args.input {
        let file = std::fs::File::open(path).with_context(|| format!("{path}: cannot open"))?;
        let duty = DutyCycleFile::from_table(read_table(file, path)?).with_context(|| path.clone())?;
        duties.push((path.clone(), duty.duty));
    }
    let options = CalibrationOptions {
        parameters: args.parameters.clone().unwrap_or_default(),
        max_iterations: args.max_iterations,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&machine.description, &duties, &options).map_err(|e| anyhow!("calibration: {e}"))?;
    let format = FileFormat::from_path(&args.out).unwrap_or(FileFormat::Toml);
    let text = result.description.to_text(format);
    // write beside the target and rename, so a failed write leaves no half file
    let partial = format!("{}.partial", args.out);
    let written = std::fs::File::create(&partial)
        .and_then(|mut f| f.write_all(text.as_bytes()).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&partial, &args.out));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&partial);
        return Err(anyhow!("{}: cannot write: {e}", args.out));
    }
    Ok(match args.format {
        Format::Json => serde_json::to_string_pretty(&report_json(&result, &args.out)?)?,
        Format::Table => table(&result, &args.out),
    })
}

/// The report as the service gives it (`crate::twin::CalibrationReport`)
/// with the file written.
fn report_json(c: &Calibration, out: &str) -> anyhow::Result<serde_json::Value> {
    let mut report = serde_json::to_value(CalibrationReport::of(c))?;
    report["machine_file"] = json!(out);
    Ok(report)
}

fn table(c: &Calibration, out: &str) -> String {
    let mut s = format!(
        "calibrated in {} iterations ({} runs); weighted squares {:.4e} -> {:.4e}\n\nparameter{:>44} {:>14} {:>14}\n",
        c.iterations, c.runs, c.cost_before, c.cost_after, "before", "estimate", "+- 1 sigma"
    );
    for p in &c.parameters {
        s.push_str(&format!(
            "{:<53} {:>14.6} {:>14.6} {:>14.6}{}\n",
            p.path,
            p.initial,
            p.estimate,
            p.standard_error,
            if p.at_bound { "  (on a bound)" } else { "" }
        ));
    }
    if c.parameters.len() > 1 {
        s.push_str("\ncorrelations\n");
        for (i, row) in c.correlations.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:>7.3}")).collect();
            s.push_str(&format!("  {:<51} {}\n", c.parameters[i].path, cells.join(" ")));
        }
    }
    s.push_str(&format!(
        "\nchannel{:>26} {:>12} {:>12}\n",
        "noise", "rms before", "rms after"
    ));
    for f in &c.channels {
        s.push_str(&format!(
            "{:<22} {:>10.4} {:>12.4} {:>12.4}\n",
            f.channel, f.noise_sd, f.rms_before, f.rms_after
        ));
    }
    if !c.lifts.is_empty() {
        s.push_str("\nlifts (estimated with the parameters)\n");
        for l in &c.lifts {
            s.push_str(&format!(
                "  {} {}: {:>8.2} s to {:>8.2} s  {:>9.1} kg +- {:.1} (static estimate {:.1})\n",
                l.duty, l.payload, l.pick_up_s, l.set_down_s, l.mass_kg, l.standard_error_kg, l.initial_kg
            ));
        }
    }
    for w in &c.warnings {
        s.push_str(&format!("\nwarning: {w}"));
    }
    s.push_str(&format!("\nwrote {out}\n"));
    s
}
