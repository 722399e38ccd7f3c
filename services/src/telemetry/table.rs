//! Reading a channel table from CSV.

use std::io::Read;

use thiserror::Error;

use crate::excerpt::{excerpt, excerpt_list};

/// Problems with a telemetry table; every one names where it is.
#[derive(Debug, Error)]
pub enum TelemetryError {
    #[error("{source_name}: {message}")]
    Csv { source_name: String, message: String },
    #[error("{source_name}: line {line}, column \"{column}\": `{text}` is not a number")]
    NotANumber {
        source_name: String,
        line: u64,
        column: String,
        text: String,
    },
    #[error("{source_name}: line {line}, column \"{column}\": missing sample (empty or NaN)")]
    MissingSample {
        source_name: String,
        line: u64,
        column: String,
    },
    #[error("{source_name}: line {line}: empty input, no samples")]
    Empty { source_name: String, line: u64 },
    #[error("{source_name}: line 1: no column \"{column}\" (columns: {available})")]
    MissingColumn {
        source_name: String,
        column: String,
        available: String,
    },
    #[error("{source_name}: line 1: {count} channel columns ({available}), choose one with --column")]
    AmbiguousColumn {
        source_name: String,
        count: usize,
        available: String,
    },
}

/// A table of channels: column names and, per column, one optional sample
/// per data row (`None` = missing), with the file line of every row.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelTable {
    pub source_name: String,
    pub columns: Vec<String>,
    /// Column-major samples.
    pub samples: Vec<Vec<Option<f64>>>,
    /// 1-based file line of each data row.
    pub lines: Vec<u64>,
    /// Whether the file had a header row.
    pub has_header: bool,
}

/// Names of the time column.
const TIME_COLUMNS: [&str; 2] = ["time_s", "t"];

/// Reads a CSV channel table. Without a header (first row numeric) the
/// columns are named `column 1`, `column 2`, ...
pub fn read_table<R: Read>(reader: R, source_name: &str) -> Result<ChannelTable, TelemetryError> {
    let csv_error = |e: csv::Error| TelemetryError::Csv {
        source_name: source_name.to_string(),
        message: match e.position() {
            Some(p) => format!("line {}: {}", p.line(), e),
            None => e.to_string(),
        },
    };
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(reader);
    let mut records = csv.records();
    let first = match records.next() {
        None => {
            return Err(TelemetryError::Empty {
                source_name: source_name.to_string(),
                line: 1,
            });
        }
        Some(r) => r.map_err(csv_error)?,
    };
    let has_header = first.iter().any(|cell| parse_cell(cell).is_err());
    let columns: Vec<String> = if has_header {
        first.iter().map(str::to_string).collect()
    } else {
        (1..=first.len()).map(|i| format!("column {i}")).collect()
    };
    let mut table = ChannelTable {
        source_name: source_name.to_string(),
        samples: vec![Vec::new(); columns.len()],
        columns,
        lines: Vec::new(),
        has_header,
    };
    if !has_header {
        table.push_row(&first)?;
    }
    for record in records {
        table.push_row(&record.map_err(csv_error)?)?;
    }
    if table.lines.is_empty() {
        return Err(TelemetryError::Empty {
            source_name: source_name.to_string(),
            line: first.position().map_or(1, |p| p.line()) + 1,
        });
    }
    Ok(table)
}

/// A cell: a number, `None` for empty or NaN, `Err` for anything else.
fn parse_cell(cell: &str) -> Result<Option<f64>, ()> {
    if cell.is_empty() || cell.eq_ignore_ascii_case("nan") {
        return Ok(None);
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(()),
    }
}

impl ChannelTable {
    fn push_row(&mut self, record: &csv::StringRecord) -> Result<(), TelemetryError> {
        let line = record.position().map_or(0, |p| p.line());
        for (k, cell) in record.iter().enumerate() {
            let value = parse_cell(cell).map_err(|_| TelemetryError::NotANumber {
                source_name: self.source_name.clone(),
                line,
                column: excerpt(&self.columns[k]).into_owned(),
                text: excerpt(cell).into_owned(),
            })?;
            self.samples[k].push(value);
        }
        self.lines.push(line);
        Ok(())
    }

    fn available(&self) -> String {
        excerpt_list(&self.columns)
    }

    /// Channel columns: all but a leading time column.
    pub fn channel_names(&self) -> Vec<&str> {
        let skip = usize::from(self.columns.first().is_some_and(|c| TIME_COLUMNS.contains(&c.as_str())));
        self.columns.iter().skip(skip).map(String::as_str).collect()
    }

    /// The column `name`, or the only channel when `name` is `None`.
    pub fn column_index(&self, name: Option<&str>) -> Result<usize, TelemetryError> {
        match name {
            Some(name) => self
                .columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| TelemetryError::MissingColumn {
                    source_name: self.source_name.clone(),
                    column: excerpt(name).into_owned(),
                    available: self.available(),
                }),
            None => {
                let channels = self.channel_names();
                if channels.len() == 1 {
                    Ok(self.columns.len() - 1)
                } else {
                    Err(TelemetryError::AmbiguousColumn {
                        source_name: self.source_name.clone(),
                        count: channels.len(),
                        available: self.available(),
                    })
                }
            }
        }
    }

    /// Every sample of a column that may not have gaps; a gap is an error
    /// naming its line.
    pub fn complete_column(&self, index: usize) -> Result<Vec<f64>, TelemetryError> {
        self.samples[index]
            .iter()
            .zip(&self.lines)
            .map(|(v, &line)| {
                v.ok_or_else(|| TelemetryError::MissingSample {
                    source_name: self.source_name.clone(),
                    line,
                    column: excerpt(&self.columns[index]).into_owned(),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table with a time column and two channels; the empty cell is a gap.
    #[test]
    fn reads_header_time_and_gaps() {
        let csv = "time_s,p_lift_a_bar,stress_hs_mpa\n0.0,10,1.5\n0.1,,2.5\n0.2,NaN,-1\n";
        let table = read_table(csv.as_bytes(), "t.csv").unwrap();
        assert_eq!(table.channel_names(), vec!["p_lift_a_bar", "stress_hs_mpa"]);
        assert_eq!(table.samples[1], vec![Some(10.0), None, None]);
        assert_eq!(table.lines, vec![2, 3, 4]);
        let k = table.column_index(Some("stress_hs_mpa")).unwrap();
        assert_eq!(table.complete_column(k).unwrap(), vec![1.5, 2.5, -1.0]);
        let err = table.complete_column(1).unwrap_err().to_string();
        assert_eq!(
            err,
            "t.csv: line 3, column \"p_lift_a_bar\": missing sample (empty or NaN)"
        );
        assert!(matches!(
            table.column_index(None),
            Err(TelemetryError::AmbiguousColumn { .. })
        ));
    }

    /// A bare column of numbers is one channel, first line included.
    #[test]
    fn reads_bare_column() {
        let table = read_table("1\n-2\n3.5\n".as_bytes(), "-").unwrap();
        assert!(!table.has_header);
        assert_eq!(
            table.complete_column(table.column_index(None).unwrap()).unwrap(),
            vec![1.0, -2.0, 3.5]
        );
    }

    #[test]
    fn names_line_and_column_of_bad_cells() {
        let err = read_table("time_s,s_mpa\n0,1\n1,abc\n".as_bytes(), "x.csv").unwrap_err();
        assert_eq!(
            err.to_string(),
            "x.csv: line 3, column \"s_mpa\": `abc` is not a number"
        );
        let huge = format!("time_s,s_mpa\n0,1\n1,{}\n", "z".repeat(1_000_000));
        let err = read_table(huge.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(err.len() < 200, "{} bytes", err.len());
        assert!(
            err.starts_with("x.csv: line 3, column \"s_mpa\": `zzz") && err.contains("…` is not a number"),
            "{err}"
        );
        let err = read_table("".as_bytes(), "x.csv").unwrap_err();
        assert_eq!(err.to_string(), "x.csv: line 1: empty input, no samples");
        let err = read_table("s_mpa\n".as_bytes(), "x.csv").unwrap_err();
        assert_eq!(err.to_string(), "x.csv: line 2: empty input, no samples");
    }
}
