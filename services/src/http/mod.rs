//! What every HTTP handler of the service shares, the JSON API's and the
//! dashboard's alike: the state, the JSON error answer, the key and session
//! extractors with the limit on failed authentications, and the gate that
//! keeps CPU-bound work off the async runtime. `server` assembles the
//! router from `api` and `dashboard` over these.

pub mod auth;
pub mod auth_failures;
mod cpu_gate;
pub mod error;
mod state;

pub use cpu_gate::CpuGate;
pub use error::{ApiError, ErrorBody};
pub use state::{AppState, AuthPolicy};
