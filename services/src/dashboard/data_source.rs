//! What the dashboard needs from the service: a data source that resolves an
//! API key to its tenant and builds the view models of that tenant's pages.
//! A tenant sees only its own assets and runs: an id of another tenant's
//! asset or run is `Ok(None)`, exactly like an id that does not exist.

use std::future::Future;

use super::view_model::{AssetView, FleetView, RunView, Tenant};

/// A failure of the data source (database unreachable, corrupt row).
#[derive(Debug, thiserror::Error)]
#[error("dashboard data source: {0}")]
pub struct DataSourceError(pub String);

/// The data behind the dashboard, per tenant.
pub trait DashboardData: Send + Sync + 'static {
    /// The tenant of an API key, `None` when the key is unknown or revoked.
    fn authenticate(&self, api_key: &str) -> impl Future<Output = Result<Option<Tenant>, DataSourceError>> + Send;

    /// Opens a session with an API key: its tenant and a new session token
    /// (the cookie's value; the data source keeps only its hash), `None`
    /// when the key is unknown or revoked.
    fn open_session(
        &self,
        api_key: &str,
    ) -> impl Future<Output = Result<Option<(Tenant, String)>, DataSourceError>> + Send;

    /// The tenant of an open session: not expired, not closed, its key valid.
    fn session(&self, token: &str) -> impl Future<Output = Result<Option<Tenant>, DataSourceError>> + Send;

    /// Closes a session (logout); the token stops working at once.
    fn close_session(&self, token: &str) -> impl Future<Output = Result<(), DataSourceError>> + Send;

    /// Every asset of the tenant.
    fn fleet(&self, tenant: &Tenant) -> impl Future<Output = Result<FleetView, DataSourceError>> + Send;

    /// One asset of the tenant, `None` when the tenant has no such asset.
    fn asset(
        &self,
        tenant: &Tenant,
        asset_id: &str,
    ) -> impl Future<Output = Result<Option<AssetView>, DataSourceError>> + Send;

    /// The Rerun recording (`.rrd`) of one run of the tenant, `None` when the
    /// tenant has no such run or the run has no recording (none by default).
    fn recording(
        &self,
        _tenant: &Tenant,
        _run_id: &str,
    ) -> impl Future<Output = Result<Option<Vec<u8>>, DataSourceError>> + Send {
        async { Ok(None) }
    }

    /// One run of the tenant, `None` when the tenant has no such run.
    fn run(
        &self,
        tenant: &Tenant,
        run_id: &str,
    ) -> impl Future<Output = Result<Option<RunView>, DataSourceError>> + Send;
}
