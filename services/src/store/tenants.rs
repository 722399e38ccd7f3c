//! Tenants and their API keys (only the key's SHA-256 is stored).

use sqlx::Row;

use super::{Store, StoreError, new_id, new_key, now_ms, sha256_hex};

/// A tenant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tenant {
    pub id: String,
    pub name: String,
}

impl Store {
    /// The tenant of that name, created if new.
    pub async fn ensure_tenant(&self, name: &str) -> Result<Tenant, StoreError> {
        if let Some(t) = self.tenant_by_name(name).await? {
            return Ok(t);
        }
        let id = new_id();
        sqlx::query("INSERT INTO tenants (id, name, created_ms) VALUES ($1, $2, $3) ON CONFLICT (name) DO NOTHING")
            .bind(&id)
            .bind(name)
            .bind(now_ms())
            .execute(&self.pool)
            .await?;
        self.tenant_by_name(name)
            .await?
            .ok_or_else(|| StoreError::Conflict(format!("tenant {name} vanished")))
    }

    pub async fn tenant_by_name(&self, name: &str) -> Result<Option<Tenant>, StoreError> {
        let row = sqlx::query("SELECT id, name FROM tenants WHERE name = $1")
            .bind(name)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|r| Tenant {
            id: r.get(0),
            name: r.get(1),
        }))
    }

    /// Creates a key for the tenant (created if new); returns the key, shown only now.
    pub async fn create_key(&self, tenant_name: &str) -> Result<(Tenant, String), StoreError> {
        let tenant = self.ensure_tenant(tenant_name).await?;
        let key = new_key();
        sqlx::query("INSERT INTO api_keys (key_sha256, tenant_id, created_ms) VALUES ($1, $2, $3)")
            .bind(sha256_hex(&key))
            .bind(&tenant.id)
            .bind(now_ms())
            .execute(&self.pool)
            .await?;
        Ok((tenant, key))
    }

    /// The tenant a key belongs to.
    pub async fn tenant_for_key(&self, key: &str) -> Result<Option<Tenant>, StoreError> {
        let row = sqlx::query(
            "SELECT t.id, t.name FROM api_keys k JOIN tenants t ON t.id = k.tenant_id WHERE k.key_sha256 = $1",
        )
        .bind(sha256_hex(key))
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|r| Tenant {
            id: r.get(0),
            name: r.get(1),
        }))
    }
}
