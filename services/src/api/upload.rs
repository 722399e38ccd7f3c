//! Duty-cycle uploads: CSV (header row of channel names with units; the first
//! column `time_s`, s from the start, or `t`, epoch s) or JSON columns, checked
//! against the machine and the limits before anything is stored.

use std::collections::BTreeMap;

use hydrotwin_core::machine::Machine;
use hydrotwin_core::twin::{Channel, DutyCycle, RunError};
use serde::Deserialize;

use crate::excerpt::excerpt;
use crate::server::UploadLimits;
use crate::telemetry::{DutyCycleFile, read_table};

/// A JSON duty cycle: times and one array per channel (`null` = missing sample).
#[derive(Clone, Debug, Deserialize, utoipa::ToSchema)]
pub struct JsonDutyCycle {
    /// Start of the first sample, epoch s (default: the upload time).
    pub start_s: Option<f64>,
    /// Times from the start, s.
    pub time_s: Vec<f64>,
    /// Channel name (with unit suffix) -> values.
    pub channels: BTreeMap<String, Vec<Option<f64>>>,
}

/// A parsed upload: when it started (epoch s, if the data says) and the channels.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedUpload {
    pub start_s: Option<f64>,
    pub duty: DutyCycle,
}

/// Parses a CSV upload.
pub fn parse_csv(body: &[u8]) -> Result<ParsedUpload, String> {
    let table = read_table(body, "upload").map_err(|e| e.to_string())?;
    let epoch = table.columns.first().is_some_and(|c| c == "t");
    let first = table.samples.first().and_then(|c| c.first().copied().flatten());
    let file = DutyCycleFile::from_table(table).map_err(|e| e.to_string())?;
    Ok(ParsedUpload {
        start_s: if epoch { first } else { None },
        duty: file.duty,
    })
}

/// Parses a JSON upload.
pub fn parse_json(body: &[u8]) -> Result<ParsedUpload, String> {
    let json: JsonDutyCycle = serde_json::from_slice(body).map_err(|e| json_error(&e))?;
    Ok(ParsedUpload {
        start_s: json.start_s,
        duty: DutyCycle {
            time_s: json.time_s,
            channels: json
                .channels
                .into_iter()
                .map(|(name, values)| Channel {
                    name,
                    values: values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
                })
                .collect(),
        },
    })
}

/// A JSON syntax or shape error: where it is, and the parser's text (which
/// may quote the input) as an excerpt.
fn json_error(e: &serde_json::Error) -> String {
    let full = e.to_string();
    let position = format!(" at line {} column {}", e.line(), e.column());
    let what = full.strip_suffix(&position).unwrap_or(&full);
    format!("JSON: line {}, column {}: {}", e.line(), e.column(), excerpt(what))
}

/// Checks a duty cycle before it is stored: times finite and increasing,
/// values finite (gaps allowed), every channel known to the machine (an input
/// it drives or a sensor it is compared with), rate, length and duration limits.
pub fn validate(duty: &DutyCycle, machine: &Machine, limits: &UploadLimits) -> Result<(), String> {
    duty.check().map_err(|e| match e {
        RunError::Input {
            channel,
            sample,
            message,
        } => RunError::Input {
            channel: excerpt(&channel).into_owned(),
            sample,
            message,
        }
        .to_string(),
        other => other.to_string(),
    })?;
    let n = duty.time_s.len();
    if n < 2 {
        return Err(format!("the duty cycle needs at least 2 samples, it has {n}"));
    }
    if n > limits.max_samples {
        return Err(format!("{n} samples, more than the limit of {}", limits.max_samples));
    }
    let duration = duty.time_s[n - 1] - duty.time_s[0];
    if duration > limits.max_duration_s {
        return Err(format!(
            "duration {duration} s exceeds the limit of {} s",
            limits.max_duration_s
        ));
    }
    let min_step = 1.0 / limits.max_rate_hz;
    if let Some(i) = duty
        .time_s
        .windows(2)
        .position(|w| w[1] - w[0] < min_step * (1.0 - 1e-9))
    {
        return Err(format!(
            "channel \"time_s\", sample {}: step {} s, faster than the limit of {} Hz",
            i + 1,
            duty.time_s[i + 1] - duty.time_s[i],
            limits.max_rate_hz
        ));
    }
    if duty.time_s[0] != 0.0 {
        return Err(format!(
            "channel \"time_s\", sample 0: the first time must be 0, found {}",
            duty.time_s[0]
        ));
    }
    let mut known: Vec<&str> = machine.inputs.iter().filter_map(|i| i.channel.as_deref()).collect();
    known.extend(machine.sensors.iter().map(|s| s.channel.as_str()));
    for c in &duty.channels {
        if !known.contains(&c.name.as_str()) {
            return Err(format!(
                "channel \"{}\": machine {} has no input or sensor with this channel (channels: {})",
                excerpt(&c.name),
                machine.description.name,
                known.join(", ")
            ));
        }
        if c.values.iter().all(|v| v.is_nan()) {
            return Err(format!("channel \"{}\": no samples", excerpt(&c.name)));
        }
    }
    if duty.channels.is_empty() {
        return Err(format!(
            "no channels (machine {} knows: {})",
            machine.description.name,
            known.join(", ")
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydrotwin_core::machine::builtin;

    fn cmm() -> Machine {
        builtin::find("cmm-lift").unwrap().build().unwrap()
    }

    /// Faults are named before anything is stored: time going back, an unknown
    /// channel, a rate above the limit, an infinite value in JSON-free CSV.
    #[test]
    fn rejects_bad_uploads_naming_the_fault() {
        let m = cmm();
        let limits = UploadLimits::default();
        let ok = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.01,10\n0.02,20\n").unwrap();
        validate(&ok.duty, &m, &limits).unwrap();
        let back = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.02,10\n0.01,20\n").unwrap_err();
        assert!(
            back.contains("line 4") && back.contains("time does not increase"),
            "{back}"
        );
        let unknown = parse_csv(b"time_s,flux_capacitor_pct\n0,0\n0.01,1\n").unwrap();
        let e = validate(&unknown.duty, &m, &limits).unwrap_err();
        assert!(
            e.contains("flux_capacitor_pct") && e.contains("no input or sensor"),
            "{e}"
        );
        let fast = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.0001,10\n").unwrap();
        let e = validate(&fast.duty, &m, &limits).unwrap_err();
        assert!(e.contains("1000 Hz"), "{e}");
        let inf = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.01,inf\n").unwrap_err();
        assert!(inf.contains("line 3") && inf.contains("not a number"), "{inf}");
    }

    /// A huge bad value or channel name in JSON is quoted as an excerpt, with
    /// its line and column.
    #[test]
    fn json_errors_quote_an_excerpt() {
        let bad = format!(r#"{{"time_s":[0,"{}"],"channels":{{}}}}"#, "q".repeat(100_000));
        let e = parse_json(bad.as_bytes()).unwrap_err();
        assert!(
            e.len() < 200 && e.starts_with("JSON: line 1, column ") && e.contains('…'),
            "{e}"
        );
        let name = "n".repeat(100_000);
        let json = format!(r#"{{"time_s":[0,0.5],"channels":{{"{name}":[0,1]}}}}"#);
        let parsed = parse_json(json.as_bytes()).unwrap();
        let e = validate(&parsed.duty, &cmm(), &UploadLimits::default()).unwrap_err();
        assert!(e.len() < 600 && e.contains("no input or sensor"), "{e}");
    }

    /// Epoch time `t` gives the start; JSON `null` is a gap.
    #[test]
    fn epoch_start_and_json_gaps() {
        let csv = parse_csv(b"t,spool_lift_pct\n1700000000,0\n1700000000.5,10\n").unwrap();
        assert_eq!(csv.start_s, Some(1.7e9));
        assert_eq!(csv.duty.time_s, vec![0.0, 0.5]);
        let json = parse_json(br#"{"time_s":[0,0.5,1],"channels":{"spool_lift_pct":[0,null,3]}}"#).unwrap();
        assert!(json.duty.channels[0].values[1].is_nan());
        validate(&json.duty, &cmm(), &UploadLimits::default()).unwrap();
    }
}
