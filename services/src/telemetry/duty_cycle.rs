//! A telemetry CSV as a duty cycle: the first column is time (`time_s`, s
//! from the start, or `t`, epoch seconds made relative to the first
//! sample), every other column a channel named `<what>_<unit>`.

use hydrotwin_core::twin::{Channel, DutyCycle, RunError};

use super::table::{ChannelTable, TelemetryError};
use crate::excerpt::excerpt;

/// A duty cycle read from a table, remembering where each sample came from.
#[derive(Clone, Debug, PartialEq)]
pub struct DutyCycleFile {
    /// The duty cycle.
    pub duty: DutyCycle,
    /// The table it came from (file lines and column positions).
    pub table: ChannelTable,
}

impl DutyCycleFile {
    /// Builds the duty cycle; time faults name their line.
    pub fn from_table(table: ChannelTable) -> Result<Self, TelemetryError> {
        let source_name = table.source_name.clone();
        let fault = |line: u64, message: String| TelemetryError::Csv {
            source_name: source_name.clone(),
            message: format!("line {line}{message}"),
        };
        let Some(first) = table.columns.first().cloned() else {
            return Err(fault(1, ": no columns".into()));
        };
        if !table.has_header || (first != "time_s" && first != "t") {
            return Err(fault(
                1,
                format!(
                    ", column 1: the first column must be time_s or t, found \"{}\"",
                    excerpt(&first)
                ),
            ));
        }
        let raw = table.complete_column(0)?;
        // Epoch seconds as f64 resolve only ~2.4e-7 s at today's dates, so the
        // offsets from the first sample are rounded to the microsecond: a
        // 100 Hz file then gives exactly the times of its decimal offsets
        // (0.01, 0.02, ...), not breakpoints scattered by rounding noise.
        let time_s: Vec<f64> = if first == "t" {
            raw.iter().map(|t| ((t - raw[0]) * 1e6).round() / 1e6).collect()
        } else {
            raw
        };
        for (i, w) in time_s.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(fault(
                    table.lines[i + 1],
                    format!(", column \"{first}\": time does not increase"),
                ));
            }
        }
        let channels = table
            .columns
            .iter()
            .zip(&table.samples)
            .skip(1)
            .map(|(name, samples)| Channel {
                name: name.clone(),
                values: samples.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
            })
            .collect();
        Ok(Self {
            duty: DutyCycle { time_s, channels },
            table,
        })
    }

    /// A run error about a channel, told as file line and column.
    pub fn locate(&self, error: &RunError) -> Option<String> {
        let RunError::Input {
            channel,
            sample,
            message,
        } = error
        else {
            return None;
        };
        let column = self.table.columns.iter().position(|c| c == channel)?;
        let line = sample.and_then(|s| self.table.lines.get(s).copied()).unwrap_or(1);
        Some(format!(
            "{}: line {line}, column {} (\"{}\"): {message}",
            self.table.source_name,
            column + 1,
            excerpt(channel)
        ))
    }
}
