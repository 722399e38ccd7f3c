//! Uploaded machine descriptions, per tenant.

use sqlx::Row;
use sqlx::any::AnyRow;

use super::{Store, StoreError, new_id, now_ms};

/// An uploaded machine file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StoredMachine {
    pub id: String,
    pub name: String,
    /// `json` or `toml`.
    pub format: String,
    pub text: String,
}

fn machine(r: &AnyRow) -> StoredMachine {
    StoredMachine {
        id: r.get(0),
        name: r.get(1),
        format: r.get(2),
        text: r.get(3),
    }
}

impl Store {
    /// Stores (or replaces, by name) a validated machine file.
    pub async fn put_machine(
        &self,
        tenant: &str,
        name: &str,
        format: &str,
        text: &str,
    ) -> Result<StoredMachine, StoreError> {
        sqlx::query(
            "INSERT INTO machines (id, tenant_id, name, format, text, created_ms) VALUES ($1, $2, $3, $4, $5, $6) \
             ON CONFLICT (tenant_id, name) DO UPDATE SET format = excluded.format, text = excluded.text",
        )
        .bind(new_id())
        .bind(tenant)
        .bind(name)
        .bind(format)
        .bind(text)
        .bind(now_ms())
        .execute(&self.pool)
        .await?;
        self.machine(tenant, name)
            .await?
            .ok_or_else(|| StoreError::Conflict(format!("machine {name} vanished")))
    }

    /// The tenant's uploaded machine of that name.
    pub async fn machine(&self, tenant: &str, name: &str) -> Result<Option<StoredMachine>, StoreError> {
        let row = sqlx::query("SELECT id, name, format, text FROM machines WHERE tenant_id = $1 AND name = $2")
            .bind(tenant)
            .bind(name)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.as_ref().map(machine))
    }

    /// The tenant's uploaded machines, by name.
    pub async fn machines(&self, tenant: &str) -> Result<Vec<StoredMachine>, StoreError> {
        let rows = sqlx::query("SELECT id, name, format, text FROM machines WHERE tenant_id = $1 ORDER BY name")
            .bind(tenant)
            .fetch_all(&self.pool)
            .await?;
        Ok(rows.iter().map(machine).collect())
    }
}
