//! The Hydrotwin service side: command line, telemetry tables, the store,
//! the job worker and the HTTP API. No physics here: that is `hydrotwin-core`.

pub mod api;
pub mod cli;
pub mod jobs;
pub mod machine_source;
pub mod recording;
pub mod server;
pub mod store;
pub mod telemetry;
