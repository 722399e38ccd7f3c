//! A data source held in memory: view models per tenant behind an API key.
//! It serves the dashboard without a database (browser tests, previews of
//! exported view models).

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
}

impl MemoryDashboardData {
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
