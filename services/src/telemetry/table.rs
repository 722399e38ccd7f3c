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

/// Bytes the CSV reader buffers at a time.
const READ_BUFFER_BYTES: usize = 1 << 16;

/// A CSV channel table read row by row: one reused byte record, cells
/// parsed straight from its bytes (`lexical-core`), so a row costs no
/// allocation. [`read_table`] builds a [`ChannelTable`] with it; the fatigue
/// commands take one column from it as they go.
pub struct TableReader<R> {
    source_name: String,
    csv: csv::Reader<R>,
    record: csv::ByteRecord,
    columns: Vec<String>,
    has_header: bool,
    /// The first record is data (no header) and not yet returned.
    first_is_pending: bool,
    /// Line of the header, or 0 without one.
    header_line: u64,
}

impl<R: Read> TableReader<R> {
    /// Reads the first row: the header, or the first data row of a bare
    /// table (first row numeric), whose columns are named `column 1`, ...
    pub fn new(reader: R, source_name: &str) -> Result<Self, TelemetryError> {
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .buffer_capacity(READ_BUFFER_BYTES)
            .from_reader(reader);
        let mut record = csv::ByteRecord::new();
        let csv_error = |e: csv::Error| csv_error(source_name, e);
        if !csv.read_byte_record(&mut record).map_err(csv_error)? {
            return Err(TelemetryError::Empty {
                source_name: source_name.to_string(),
                line: 1,
            });
        }
        let has_header = record.iter().any(|cell| parse_cell(cell).is_err());
        let columns: Vec<String> = if has_header {
            record
                .iter()
                .map(|cell| String::from_utf8_lossy(cell).into_owned())
                .collect()
        } else {
            (1..=record.len()).map(|i| format!("column {i}")).collect()
        };
        Ok(TableReader {
            source_name: source_name.to_string(),
            header_line: if has_header {
                record.position().map_or(1, |p| p.line())
            } else {
                0
            },
            csv,
            record,
            columns,
            has_header,
            first_is_pending: !has_header,
        })
    }

    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    pub fn has_header(&self) -> bool {
        self.has_header
    }

    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// The line after the header (where the first sample was expected).
    pub fn first_data_line(&self) -> u64 {
        self.header_line + 1
    }

    /// Reads the next data row into `row` (one value per column, `None` for
    /// a missing sample); its 1-based file line, or `None` at the end.
    pub fn next_row(&mut self, row: &mut [Option<f64>]) -> Result<Option<u64>, TelemetryError> {
        if self.first_is_pending {
            self.first_is_pending = false;
        } else if !self
            .csv
            .read_byte_record(&mut self.record)
            .map_err(|e| csv_error(&self.source_name, e))?
        {
            return Ok(None);
        }
        let line = self.record.position().map_or(0, |p| p.line());
        for ((k, cell), slot) in self.record.iter().enumerate().zip(row.iter_mut()) {
            *slot = parse_cell(cell).map_err(|_| TelemetryError::NotANumber {
                source_name: self.source_name.clone(),
                line,
                column: excerpt(&self.columns[k]).into_owned(),
                text: excerpt(&String::from_utf8_lossy(cell)).into_owned(),
            })?;
        }
        Ok(Some(line))
    }

    /// The column `name`, or the only channel when `name` is `None`.
    pub fn column_index(&self, name: Option<&str>) -> Result<usize, TelemetryError> {
        column_index(&self.source_name, &self.columns, name)
    }
}

fn csv_error(source_name: &str, e: csv::Error) -> TelemetryError {
    TelemetryError::Csv {
        source_name: source_name.to_string(),
        message: match e.position() {
            Some(p) => format!("line {}: {}", p.line(), e),
            None => e.to_string(),
        },
    }
}

/// Reads a CSV channel table. Without a header (first row numeric) the
/// columns are named `column 1`, `column 2`, ...
pub fn read_table<R: Read>(reader: R, source_name: &str) -> Result<ChannelTable, TelemetryError> {
    let mut rows = TableReader::new(reader, source_name)?;
    let mut table = ChannelTable {
        source_name: source_name.to_string(),
        samples: vec![Vec::new(); rows.columns.len()],
        columns: rows.columns.clone(),
        lines: Vec::new(),
        has_header: rows.has_header,
    };
    let mut row = vec![None; table.columns.len()];
    while let Some(line) = rows.next_row(&mut row)? {
        for (column, value) in table.samples.iter_mut().zip(&row) {
            column.push(*value);
        }
        table.lines.push(line);
    }
    if table.lines.is_empty() {
        return Err(TelemetryError::Empty {
            source_name: source_name.to_string(),
            line: rows.first_data_line(),
        });
    }
    Ok(table)
}

/// A cell: a number, `None` for empty or NaN, `Err` for anything else.
fn parse_cell(cell: &[u8]) -> Result<Option<f64>, ()> {
    if cell.is_empty() || cell.eq_ignore_ascii_case(b"nan") {
        return Ok(None);
    }
    match lexical_core::parse::<f64>(cell) {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(()),
    }
}

/// Channel columns: all but a leading time column.
fn channel_names(columns: &[String]) -> Vec<&str> {
    let skip = usize::from(columns.first().is_some_and(|c| TIME_COLUMNS.contains(&c.as_str())));
    columns.iter().skip(skip).map(String::as_str).collect()
}

/// The column `name` of `columns`, or the only channel when `name` is `None`.
fn column_index(source_name: &str, columns: &[String], name: Option<&str>) -> Result<usize, TelemetryError> {
    match name {
        Some(name) => columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| TelemetryError::MissingColumn {
                source_name: source_name.to_string(),
                column: excerpt(name).into_owned(),
                available: excerpt_list(columns),
            }),
        None => {
            let channels = channel_names(columns);
            if channels.len() == 1 {
                Ok(columns.len() - 1)
            } else {
                Err(TelemetryError::AmbiguousColumn {
                    source_name: source_name.to_string(),
                    count: channels.len(),
                    available: excerpt_list(columns),
                })
            }
        }
    }
}

impl ChannelTable {
    /// Channel columns: all but a leading time column.
    pub fn channel_names(&self) -> Vec<&str> {
        channel_names(&self.columns)
    }

    /// The column `name`, or the only channel when `name` is `None`.
    pub fn column_index(&self, name: Option<&str>) -> Result<usize, TelemetryError> {
        column_index(&self.source_name, &self.columns, name)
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

    /// The fast parser takes and refuses what Rust's own `f64` parser does
    /// (non-finite values are refused as numbers).
    #[test]
    fn cells_parse_as_rust_parses_them() {
        for text in [
            "1",
            "-2.5",
            "+3",
            ".5",
            "5.",
            "1e3",
            "1E-3",
            "-0",
            "0.1",
            "123456789012345678901234567890",
            "1.7976931348623157e308",
            "2.2250738585072014e-308",
            "4.9e-324",
            "3.141592653589793238",
        ] {
            let expected: f64 = text.parse().unwrap();
            assert_eq!(parse_cell(text.as_bytes()), Ok(Some(expected)), "{text}");
        }
        for text in [
            "1e",
            "abc",
            "0x10",
            "1,5",
            "--1",
            "1e400",
            "inf",
            "-infinity",
            "1 2",
            "e5",
        ] {
            assert_eq!(parse_cell(text.as_bytes()), Err(()), "{text}");
        }
        for text in ["", "nan", "NaN", "NAN"] {
            assert_eq!(parse_cell(text.as_bytes()), Ok(None), "{text}");
        }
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
