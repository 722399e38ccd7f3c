//! What every handler shares.

use std::sync::Arc;

use crate::jobs::{Jobs, Metrics};
use crate::store::Store;

/// Upload limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UploadLimits {
    /// Largest request body, bytes.
    pub max_body_bytes: usize,
    /// Most samples (rows) per duty cycle.
    pub max_samples: usize,
    /// Highest sample rate, Hz (smallest time step 1/rate).
    pub max_rate_hz: f64,
    /// Longest duty cycle, s.
    pub max_duration_s: f64,
}

impl Default for UploadLimits {
    fn default() -> Self {
        UploadLimits {
            max_body_bytes: 32 * 1024 * 1024,
            max_samples: 1_000_000,
            max_rate_hz: 1000.0,
            max_duration_s: 3600.0,
        }
    }
}

/// Shared state of the HTTP handlers.
#[derive(Clone, Debug)]
pub struct AppState {
    pub store: Store,
    pub jobs: Jobs,
    pub metrics: Arc<Metrics>,
    pub limits: UploadLimits,
}
