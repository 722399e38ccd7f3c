//! The Hydrotwin service side: command line, telemetry tables, the dashboard
//! (and later the HTTP API, store and jobs). No physics here: that is `hydrotwin-core`.

pub mod cli;
pub mod dashboard;
pub mod telemetry;
