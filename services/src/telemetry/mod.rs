//! Telemetry and result tables (DESIGN.md, "Telemetry and result tables"):
//! CSV with a header row, the first column time (`time_s` or `t`), every
//! other column a channel named `<what>_<unit>`; an empty cell or `NaN` is a
//! missing sample, anything else non-numeric an error naming line and column.
//! A bare column of numbers without header is accepted as one channel.
//! A table with a time column is a duty cycle for a run; an upload is split
//! into several where its samples stop for longer than a limit.

mod duty_cycle;
mod epoch;
mod segments;
mod table;

pub use duty_cycle::DutyCycleFile;
pub use epoch::{EARLIEST_EPOCH_S, LATEST_EPOCH_S, check_epoch_span};
pub use segments::{Segment, SegmentError, split_at_gaps};
pub use table::{ChannelTable, TableReader, TelemetryError, read_table};
