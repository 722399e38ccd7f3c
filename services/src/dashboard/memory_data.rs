//! A data source held in memory: view models per tenant behind an API key.
//! It serves the dashboard without a database (browser tests, previews of
//! exported view models).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use super::data_source::{DashboardData, DataSourceError};
use super::view_model::{AssetView, FleetRow, FleetView, RunView, Tenant};

/// One tenant's key and pages.
#[derive(Clone, Debug)]
pub struct MemoryTenant {
    pub api_key: String,
    pub tenant: Tenant,
    pub fleet: Vec<FleetRow>,
    pub assets: Vec<AssetView>,
    pub runs: Vec<RunView>,
}

/// View models of several tenants.
#[derive(Clone, Debug, Default)]
pub struct MemoryDashboardData {
    pub tenants: Vec<MemoryTenant>,
    /// Open sessions: SHA-256 of the token -> tenant id.
    sessions: Arc<Mutex<HashMap<String, String>>>,
}

impl MemoryDashboardData {
    /// The data of these tenants, no session open.
    pub fn new(tenants: Vec<MemoryTenant>) -> Self {
        MemoryDashboardData {
            tenants,
            sessions: Arc::default(),
        }
    }

    fn sessions(&self) -> std::sync::MutexGuard<'_, HashMap<String, String>> {
        self.sessions.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn tenant(&self, tenant: &Tenant) -> Option<&MemoryTenant> {
        self.tenants.iter().find(|t| t.tenant.id == tenant.id)
    }
}

/// Equality of two keys in time independent of where they differ.
fn keys_equal(a: &str, b: &str) -> bool {
    a.len() == b.len() && a.bytes().zip(b.bytes()).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

impl DashboardData for MemoryDashboardData {
    async fn authenticate(&self, api_key: &str) -> Result<Option<Tenant>, DataSourceError> {
        Ok(self
            .tenants
            .iter()
            .find(|t| keys_equal(&t.api_key, api_key))
            .map(|t| t.tenant.clone()))
    }

    async fn open_session(&self, api_key: &str) -> Result<Option<(Tenant, String)>, DataSourceError> {
        let Some(tenant) = self.authenticate(api_key).await? else {
            return Ok(None);
        };
        let token = format!("hts_{}", &crate::store::new_key()[3..]);
        self.sessions()
            .insert(crate::store::sha256_hex(&token), tenant.id.clone());
        Ok(Some((tenant, token)))
    }

    async fn session(&self, token: &str) -> Result<Option<Tenant>, DataSourceError> {
        let id = self.sessions().get(&crate::store::sha256_hex(token)).cloned();
        Ok(id.and_then(|id| {
            self.tenants
                .iter()
                .find(|t| t.tenant.id == id)
                .map(|t| t.tenant.clone())
        }))
    }

    async fn close_session(&self, token: &str) -> Result<(), DataSourceError> {
        self.sessions().remove(&crate::store::sha256_hex(token));
        Ok(())
    }

    async fn fleet(&self, tenant: &Tenant) -> Result<FleetView, DataSourceError> {
        Ok(FleetView {
            tenant: tenant.clone(),
            assets: self.tenant(tenant).map(|t| t.fleet.clone()).unwrap_or_default(),
        })
    }

    async fn asset(&self, tenant: &Tenant, asset_id: &str) -> Result<Option<AssetView>, DataSourceError> {
        Ok(self
            .tenant(tenant)
            .and_then(|t| t.assets.iter().find(|a| a.asset_id == asset_id).cloned()))
    }

    async fn run(&self, tenant: &Tenant, run_id: &str) -> Result<Option<RunView>, DataSourceError> {
        Ok(self
            .tenant(tenant)
            .and_then(|t| t.runs.iter().find(|r| r.run.run_id == run_id).cloned()))
    }
}
