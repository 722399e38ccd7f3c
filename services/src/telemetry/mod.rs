//! Telemetry and result tables (DESIGN.md, "Telemetry and result tables"):
//! CSV with a header row, the first column time (`time_s` or `t`), every
//! other column a channel named `<what>_<unit>`; an empty cell or `NaN` is a
//! missing sample, anything else non-numeric an error naming line and column.
//! A bare column of numbers without header is accepted as one channel.
//! A table with a time column is a duty cycle for a run; an upload is split
//! into several where its samples stop for longer than a limit. An upload
//! (CSV or JSON columns) is parsed and checked against the machine and the
//! upload limits before anything is stored.

mod duty_cycle;
mod epoch;
mod segments;
mod table;
mod upload;
mod upload_limits;

pub use duty_cycle::DutyCycleFile;
pub use epoch::{EARLIEST_EPOCH_S, LATEST_EPOCH_S, check_epoch_span};
pub use segments::{Segment, SegmentError, split_at_gaps};
pub use table::{ChannelTable, TableReader, TelemetryError, read_table};
pub use upload::{JsonDutyCycle, ParsedUpload, UploadError, parse_csv, parse_json, split, validate};
pub use upload_limits::UploadLimits;
