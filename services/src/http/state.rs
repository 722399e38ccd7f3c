//! What every handler shares.

use std::sync::Arc;

use super::auth_failures::AuthFailures;
use super::cpu_gate::CpuGate;
use crate::jobs::{Jobs, Metrics};
use crate::store::Store;
use crate::telemetry::UploadLimits;

/// Shared state of the HTTP handlers.
#[derive(Clone, Debug)]
pub struct AppState {
    pub store: Store,
    pub jobs: Jobs,
    pub metrics: Arc<Metrics>,
    pub limits: UploadLimits,
    /// CPU-bound work of the handlers, off the runtime.
    pub cpu: CpuGate,
    pub auth: AuthPolicy,
}

/// How clients authenticate beyond their keys.
#[derive(Clone, Debug, Default)]
pub struct AuthPolicy {
    /// Limit on failed authentications per client address (off: `None`).
    pub failures: Option<Arc<AuthFailures>>,
    /// The service is reached over https (its public URL says so): the
    /// dashboard's session cookie is always `Secure`.
    pub public_https: bool,
}
