//! The Hydrotwin service side: command line, telemetry tables (and later the
//! HTTP API, store and jobs). No physics here: that is `hydrotwin-core`.

pub mod cli;
pub mod recording;
pub mod telemetry;
