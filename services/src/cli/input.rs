//! The stress-history input shared by the fatigue subcommands.

use std::fs::File;
use std::io::{self, Read};
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};

use crate::excerpt::excerpt;
use crate::telemetry::{TableReader, TelemetryError};

/// Stress unit of the input column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StressUnit {
    #[value(name = "MPa", alias = "mpa")]
    MPa,
    #[value(name = "Pa", alias = "pa")]
    Pa,
}

#[derive(Debug, Args)]
pub struct HistoryArgs {
    /// CSV file with a header row (or a bare column of numbers); `-` reads stdin.
    #[arg(long, short)]
    pub input: PathBuf,
    /// Column holding the stress; may be left out when the file has one channel.
    #[arg(long)]
    pub column: Option<String>,
    /// Unit of the stress column.
    #[arg(long, value_enum, default_value = "MPa")]
    pub unit: StressUnit,
    /// Feed the streaming counter this many samples at a time (the result does not change).
    #[arg(long, default_value_t = 65_536, value_parser = clap::value_parser!(u64).range(1..))]
    pub chunk_size: u64,
    /// Hysteresis gate in MPa: reversals smaller than this are dropped.
    #[arg(long, default_value_t = 0.0)]
    pub hysteresis: f64,
}

impl HistoryArgs {
    /// The stress history in MPa: the chosen column, read row by row (the
    /// other columns are checked, not kept).
    pub fn read_mpa(&self) -> anyhow::Result<Vec<f64>> {
        let name = self.input.display().to_string();
        if name == "-" {
            return self.read_mpa_from(io::stdin().lock(), &name);
        }
        let file = File::open(&self.input).with_context(|| format!("{name}: cannot read"))?;
        self.read_mpa_from(file, &name)
    }

    fn read_mpa_from(&self, reader: impl Read, name: &str) -> anyhow::Result<Vec<f64>> {
        let mut rows = TableReader::new(reader, name)?;
        let column = rows.column_index(self.column.as_deref())?;
        let scale = match self.unit {
            StressUnit::MPa => 1.0,
            StressUnit::Pa => 1e-6,
        };
        let mut row = vec![None; rows.columns().len()];
        let mut samples = Vec::new();
        while let Some(line) = rows.next_row(&mut row)? {
            let value = row[column].ok_or_else(|| TelemetryError::MissingSample {
                source_name: name.to_string(),
                line,
                column: excerpt(&rows.columns()[column]).into_owned(),
            })?;
            samples.push(value * scale);
        }
        if samples.is_empty() {
            return Err(TelemetryError::Empty {
                source_name: name.to_string(),
                line: rows.first_data_line(),
            }
            .into());
        }
        Ok(samples)
    }

    pub fn chunk(&self) -> usize {
        usize::try_from(self.chunk_size).unwrap_or(usize::MAX)
    }
}
