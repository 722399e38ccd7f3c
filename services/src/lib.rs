//! The Hydrotwin service side: command line, telemetry tables, the store,
//! the job worker, the HTTP API, the dashboard and Rerun recordings. No
//! physics here: that is `hydrotwin-core`.

pub mod alerts;
pub mod api;
pub mod calendar;
pub mod cli;
pub mod dashboard;
pub mod domain;
pub mod excerpt;
pub mod http;
pub mod jobs;
pub mod machine_source;
pub mod recording;
pub mod server;
pub mod store;
pub mod telemetry;
pub mod test_prerequisite;
#[cfg(test)]
mod testing;
pub mod twin;
