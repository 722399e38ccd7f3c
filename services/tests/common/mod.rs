//! The harness of the tests that run the real `hydrotwin serve` process:
//! a temporary directory, the server on a free loopback port, keys made
//! with `hydrotwin keys create`, authenticated calls of the HTTP API,
//! waiting for a run, a fresh PostgreSQL database, and the recorded duty
//! cycles of tests/data with the core's run of them to compare against.
//!
//! Each test binary (and the service benchmark) compiles this module and
//! uses a part of it.
#![allow(dead_code, unused_imports)]

mod client;
mod postgres;
mod recorded;
mod server;
mod temp_dir;

pub use client::{agent, call, get, get_bytes, login_response, post_csv, post_json, session_cookie};
pub use postgres::{fresh_postgres_database, postgres_database};
pub use recorded::{core_run, data, recorded_duty, repository, shifted};
pub use server::{BIN, Serve, Server, create_asset, create_key, wait_done};
pub use temp_dir::TempDir;
