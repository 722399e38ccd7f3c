//! Duty-cycle uploads: CSV (header row of channel names with units; the first
//! column `time_s`, s from the start, or `t`, epoch s) or JSON columns, checked
//! against the machine and the limits before anything is stored, and split
//! where the samples stop for longer than the gap limit.

use std::collections::BTreeMap;

use hydrotwin_core::machine::Machine;
use hydrotwin_core::twin::{Channel, DutyCycle, RunError};
use serde::{Deserialize, Deserializer};

use super::upload_limits::UploadLimits;
use super::{DutyCycleFile, Segment, SegmentError, TelemetryError, check_epoch_span, read_table, split_at_gaps};
use crate::excerpt::{excerpt, excerpt_list};

/// Why an upload is refused before anything of it is stored (the API
/// answers each with a 422 whose message is this text). Names and values
/// quoted from the upload are excerpts.
#[derive(Debug, thiserror::Error)]
pub enum UploadError {
    /// The CSV is not a table of channels this service reads.
    #[error(transparent)]
    Table(#[from] TelemetryError),
    /// Two CSV columns (1-based) carry the same name.
    #[error("upload: line 1, columns {first} and {second}: both are named \"{name}\" (each channel once)")]
    DuplicateColumn { first: usize, second: usize, name: String },
    /// An epoch time `t` of the CSV outside the years this service accepts.
    #[error("upload: line {line}, column \"t\": {reason}")]
    Epoch { line: u64, reason: String },
    /// The JSON does not parse or has another shape.
    #[error("JSON: line {line}, column {column}: {what}")]
    Json { line: usize, column: usize, what: String },
    /// A time or value that is not finite, or times that do not increase.
    #[error(transparent)]
    Sample(RunError),
    #[error("the duty cycle needs at least 2 samples, it has {samples}")]
    TooFewSamples { samples: usize },
    #[error("{samples} samples, more than the limit of {limit}")]
    TooManySamples { samples: usize, limit: usize },
    /// Two samples closer than the rate limit allows (`sample` is the later).
    #[error("channel \"time_s\", sample {sample}: step {step_s} s, faster than the limit of {limit_hz} Hz")]
    TooFast { sample: usize, step_s: f64, limit_hz: f64 },
    #[error("channel \"time_s\", sample 0: the first time must be 0, found {first_s}")]
    NotFromZero { first_s: f64 },
    /// A channel the machine has no input or sensor for (`known`: those it has).
    #[error("channel \"{channel}\": machine {machine} has no input or sensor with this channel (channels: {known})")]
    UnknownChannel {
        channel: String,
        machine: String,
        known: String,
    },
    #[error("channel \"{channel}\": no samples")]
    EmptyChannel { channel: String },
    #[error("no channels (machine {machine} knows: {known})")]
    NoChannels { machine: String, known: String },
    /// `what` (the duty cycle, or a stretch of it) drives no input of the
    /// machine and the caller did not ask for the machine's own scenario.
    #[error(
        "no channel drives an input of machine {machine}: {what} has only {channels} (channels that drive inputs: \
         {driving}); add ?scenario=true to run the machine's own scenario for its inputs"
    )]
    NoDrivingChannel {
        machine: String,
        what: String,
        channels: String,
        driving: String,
    },
    /// The upload cannot be split at its gaps (`at`: where, `line N` or `sample k`).
    #[error("{at}: {source}")]
    Gaps { at: String, source: SegmentError },
    #[error("duration {total_s} s exceeds the limit of {limit_s} s")]
    TooLong { total_s: f64, limit_s: f64 },
}

/// A JSON duty cycle: times and one array per channel (`null` = missing sample).
#[derive(Clone, Debug, Deserialize, utoipa::ToSchema)]
pub struct JsonDutyCycle {
    /// Start of the first sample, epoch s (default: the upload time).
    pub start_s: Option<f64>,
    /// Times from the start, s.
    pub time_s: Vec<f64>,
    /// Channel name (with unit suffix) -> values; a name given twice is an error.
    #[serde(deserialize_with = "unique_channels")]
    pub channels: BTreeMap<String, Vec<Option<f64>>>,
}

/// The channels of a JSON duty cycle, refusing a name given twice (a plain
/// map would keep the last one silently).
fn unique_channels<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, Vec<Option<f64>>>, D::Error> {
    struct Unique;
    impl<'de> serde::de::Visitor<'de> for Unique {
        type Value = BTreeMap<String, Vec<Option<f64>>>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object of channel name -> array of numbers or null")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some((name, values)) = map.next_entry::<String, Vec<Option<f64>>>()? {
                if out.contains_key(&name) {
                    return Err(serde::de::Error::custom(format!(
                        "duplicate channel \"{}\"",
                        excerpt(&name)
                    )));
                }
                out.insert(name, values);
            }
            Ok(out)
        }
    }
    d.deserialize_map(Unique)
}

/// A parsed upload: when it started (epoch s, if the data says) and the channels.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedUpload {
    pub start_s: Option<f64>,
    pub duty: DutyCycle,
    /// File line of every sample (CSV); empty for JSON.
    pub lines: Vec<u64>,
}

impl ParsedUpload {
    /// Where sample `k` is in the upload: `line N` of a CSV, else `sample k`.
    pub fn place(&self, k: usize) -> String {
        match self.lines.get(k) {
            Some(line) => format!("line {line}"),
            None => format!("sample {k}"),
        }
    }
}

/// Parses a CSV upload: column names unique; epoch times `t` within
/// 1970..2200 (the error names the line and says when they look like
/// milliseconds).
pub fn parse_csv(body: &[u8]) -> Result<ParsedUpload, UploadError> {
    let table = read_table(body, "upload")?;
    for (j, name) in table.columns.iter().enumerate() {
        if let Some(i) = table.columns[..j].iter().position(|c| c == name) {
            return Err(UploadError::DuplicateColumn {
                first: i + 1,
                second: j + 1,
                name: excerpt(name).into_owned(),
            });
        }
    }
    let epoch = table.columns.first().is_some_and(|c| c == "t");
    let first = table.samples.first().and_then(|c| c.first().copied().flatten());
    let lines = table.lines.clone();
    if epoch
        && let Some(times) = table.samples.first()
        && let (Some(Some(t0)), Some(Some(t1))) = (times.first(), times.last())
    {
        let at = |line: u64| move |reason| UploadError::Epoch { line, reason };
        check_epoch_span(*t0, 0.0).map_err(at(lines[0]))?;
        check_epoch_span(*t1, 0.0).map_err(at(lines[lines.len() - 1]))?;
    }
    let file = DutyCycleFile::from_table(table)?;
    Ok(ParsedUpload {
        start_s: if epoch { first } else { None },
        duty: file.duty,
        lines,
    })
}

/// Parses a JSON upload (a channel named twice is an error).
pub fn parse_json(body: &[u8]) -> Result<ParsedUpload, UploadError> {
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
        lines: Vec::new(),
    })
}

/// A JSON syntax or shape error: where it is, and the parser's text (which
/// may quote the input) as an excerpt.
fn json_error(e: &serde_json::Error) -> UploadError {
    let full = e.to_string();
    let position = format!(" at line {} column {}", e.line(), e.column());
    let what = full.strip_suffix(&position).unwrap_or(&full);
    UploadError::Json {
        line: e.line(),
        column: e.column(),
        what: excerpt(what).into_owned(),
    }
}

/// The channels of `machine` that drive an input.
fn driving_channels(machine: &Machine) -> Vec<&str> {
    machine.inputs.iter().filter_map(|i| i.channel.as_deref()).collect()
}

/// Checks a duty cycle before it is stored: times finite and increasing,
/// values finite (gaps allowed), every channel known to the machine (an input
/// it drives or a sensor it is compared with), at least one channel driving
/// an input unless `scenario` (the caller asks for the machine's own
/// scenario for the inputs no channel drives), rate and length limits.
pub fn validate(duty: &DutyCycle, machine: &Machine, limits: &UploadLimits, scenario: bool) -> Result<(), UploadError> {
    duty.check().map_err(|e| {
        UploadError::Sample(match e {
            RunError::Input {
                channel,
                sample,
                message,
            } => RunError::Input {
                channel: excerpt(&channel).into_owned(),
                sample,
                message,
            },
            other => other,
        })
    })?;
    let n = duty.time_s.len();
    if n < 2 {
        return Err(UploadError::TooFewSamples { samples: n });
    }
    if n > limits.max_samples {
        return Err(UploadError::TooManySamples {
            samples: n,
            limit: limits.max_samples,
        });
    }
    let min_step = 1.0 / limits.max_rate_hz;
    if let Some(i) = duty
        .time_s
        .windows(2)
        .position(|w| w[1] - w[0] < min_step * (1.0 - 1e-9))
    {
        return Err(UploadError::TooFast {
            sample: i + 1,
            step_s: duty.time_s[i + 1] - duty.time_s[i],
            limit_hz: limits.max_rate_hz,
        });
    }
    if duty.time_s[0] != 0.0 {
        return Err(UploadError::NotFromZero {
            first_s: duty.time_s[0],
        });
    }
    let driving = driving_channels(machine);
    let mut known = driving.clone();
    known.extend(machine.sensors.iter().map(|s| s.channel.as_str()));
    for c in &duty.channels {
        if !known.contains(&c.name.as_str()) {
            return Err(UploadError::UnknownChannel {
                channel: excerpt(&c.name).into_owned(),
                machine: machine.description.name.clone(),
                known: known.join(", "),
            });
        }
        if c.values.iter().all(|v| v.is_nan()) {
            return Err(UploadError::EmptyChannel {
                channel: excerpt(&c.name).into_owned(),
            });
        }
    }
    if duty.channels.is_empty() {
        return Err(UploadError::NoChannels {
            machine: machine.description.name.clone(),
            known: known.join(", "),
        });
    }
    if !scenario && !duty.channels.iter().any(|c| driving.contains(&c.name.as_str())) {
        return Err(no_driving_channel(machine, duty, "the duty cycle"));
    }
    Ok(())
}

/// The error of telemetry that drives no input of `machine`.
fn no_driving_channel(machine: &Machine, duty: &DutyCycle, what: &str) -> UploadError {
    let names: Vec<&str> = duty.channels.iter().map(|c| c.name.as_str()).collect();
    UploadError::NoDrivingChannel {
        machine: machine.description.name.clone(),
        what: what.to_string(),
        channels: excerpt_list(&names),
        driving: driving_channels(machine).join(", "),
    }
}

/// Splits a validated upload where its samples stop for longer than
/// `limits.max_gap_s` ([`split_at_gaps`]); in each stretch a channel
/// without samples is left out, and a stretch that then drives no input
/// (unless `scenario`) is an error naming its first line. The stretches
/// together may last at most `limits.max_duration_s`.
pub fn split(
    parsed: &ParsedUpload,
    machine: &Machine,
    limits: &UploadLimits,
    scenario: bool,
) -> Result<Vec<Segment>, UploadError> {
    let mut segments =
        split_at_gaps(&parsed.duty, limits.max_gap_s, limits.max_segments).map_err(|source| UploadError::Gaps {
            at: parsed.place(source.sample()),
            source,
        })?;
    let driving = driving_channels(machine);
    for s in &mut segments {
        s.duty.channels.retain(|c| c.values.iter().any(|v| !v.is_nan()));
        if !scenario && !s.duty.channels.iter().any(|c| driving.contains(&c.name.as_str())) {
            let what = format!("the stretch of samples from {}", parsed.place(s.first));
            return Err(no_driving_channel(machine, &s.duty, &what));
        }
    }
    let total: f64 = segments.iter().map(|s| s.duty.end_time().unwrap_or(0.0)).sum();
    if total > limits.max_duration_s {
        return Err(UploadError::TooLong {
            total_s: total,
            limit_s: limits.max_duration_s,
        });
    }
    Ok(segments)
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
        validate(&ok.duty, &m, &limits, false).unwrap();
        let back = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.02,10\n0.01,20\n")
            .unwrap_err()
            .to_string();
        assert!(
            back.contains("line 4") && back.contains("time does not increase"),
            "{back}"
        );
        let unknown = parse_csv(b"time_s,flux_capacitor_pct\n0,0\n0.01,1\n").unwrap();
        let e = validate(&unknown.duty, &m, &limits, false).unwrap_err().to_string();
        assert!(
            e.contains("flux_capacitor_pct") && e.contains("no input or sensor"),
            "{e}"
        );
        let fast = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.0001,10\n").unwrap();
        let e = validate(&fast.duty, &m, &limits, false).unwrap_err().to_string();
        assert!(e.contains("1000 Hz"), "{e}");
        let inf = parse_csv(b"time_s,spool_lift_pct\n0,0\n0.01,inf\n")
            .unwrap_err()
            .to_string();
        assert!(inf.contains("line 3") && inf.contains("not a number"), "{inf}");
    }

    /// A huge bad value or channel name in JSON is quoted as an excerpt, with
    /// its line and column.
    #[test]
    fn json_errors_quote_an_excerpt() {
        let bad = format!(r#"{{"time_s":[0,"{}"],"channels":{{}}}}"#, "q".repeat(100_000));
        let e = parse_json(bad.as_bytes()).unwrap_err().to_string();
        assert!(
            e.len() < 200 && e.starts_with("JSON: line 1, column ") && e.contains('…'),
            "{e}"
        );
        let name = "n".repeat(100_000);
        let json = format!(r#"{{"time_s":[0,0.5],"channels":{{"{name}":[0,1]}}}}"#);
        let parsed = parse_json(json.as_bytes()).unwrap();
        let e = validate(&parsed.duty, &cmm(), &UploadLimits::default(), false)
            .unwrap_err()
            .to_string();
        assert!(e.len() < 600 && e.contains("no input or sensor"), "{e}");
    }

    /// A stretch after a long gap whose spool channel has no samples drives
    /// no input: the error names the stretch's first line; with `scenario`
    /// it is taken, its empty channel left out.
    #[test]
    fn a_stretch_that_drives_no_input_is_named_by_its_line() {
        let m = cmm();
        let limits = UploadLimits::default();
        let csv = b"time_s,spool_lift_pct,p_lift_a_bar\n0,0,100\n0.01,10,101\n60,,102\n60.01,,103\n";
        let parsed = parse_csv(csv).unwrap();
        validate(&parsed.duty, &m, &limits, false).unwrap();
        let e = split(&parsed, &m, &limits, false).unwrap_err().to_string();
        assert!(
            e.contains("no channel drives") && e.contains("the stretch of samples from line 4"),
            "{e}"
        );
        let segments = split(&parsed, &m, &limits, true).unwrap();
        assert_eq!(segments.len(), 2);
        let names: Vec<&str> = segments[1].duty.channels.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, vec!["p_lift_a_bar"]);
    }

    /// Epoch time `t` gives the start; JSON `null` is a gap.
    #[test]
    fn epoch_start_and_json_gaps() {
        let csv = parse_csv(b"t,spool_lift_pct\n1700000000,0\n1700000000.5,10\n").unwrap();
        assert_eq!(csv.start_s, Some(1.7e9));
        assert_eq!(csv.duty.time_s, vec![0.0, 0.5]);
        let json = parse_json(br#"{"time_s":[0,0.5,1],"channels":{"spool_lift_pct":[0,null,3]}}"#).unwrap();
        assert!(json.duty.channels[0].values[1].is_nan());
        validate(&json.duty, &cmm(), &UploadLimits::default(), false).unwrap();
    }
}
