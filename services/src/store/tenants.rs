//! Tenants, their API keys and the dashboard's sessions. Only SHA-256s of
//! keys and session tokens are stored; a key's public id is the first
//! [`KEY_ID_HEX`] hex digits of its SHA-256.

use sqlx::Row;

use super::{Store, StoreError, new_id, new_key, now_ms, sha256_hex};

/// A tenant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tenant {
    pub id: String,
    pub name: String,
}

/// Hex digits of a key's SHA-256 that make its public id.
pub const KEY_ID_HEX: usize = 16;

/// How long a dashboard session lasts, s (7 days).
pub const SESSION_LIFETIME_S: i64 = 7 * 24 * 3600;

/// What a valid key is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KeyAuth {
    pub tenant: Tenant,
    /// The key's public id.
    pub key_id: String,
    /// A tenant admin key: may list, create and revoke the tenant's keys.
    pub admin: bool,
}

/// A key as listed (never the key itself).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, utoipa::ToSchema)]
pub struct KeyInfo {
    /// Public id: the first 16 hex digits of the key's SHA-256.
    pub id: String,
    pub tenant: String,
    pub admin: bool,
    pub created_ms: i64,
    /// When it was revoked; absent while it is valid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub revoked_ms: Option<i64>,
}

/// Whether `id` has the shape of a key id (so it is safe as a prefix).
pub fn is_key_id(id: &str) -> bool {
    id.len() == KEY_ID_HEX && id.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

fn key_id_of(sha256: &str) -> String {
    sha256[..KEY_ID_HEX.min(sha256.len())].to_string()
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
        self.create_key_with(tenant_name, false).await
    }

    /// Creates a key, a tenant admin key when `admin`; returns the key, shown only now.
    pub async fn create_key_with(&self, tenant_name: &str, admin: bool) -> Result<(Tenant, String), StoreError> {
        let tenant = self.ensure_tenant(tenant_name).await?;
        let key = new_key();
        sqlx::query("INSERT INTO api_keys (key_sha256, tenant_id, created_ms, admin) VALUES ($1, $2, $3, $4)")
            .bind(sha256_hex(&key))
            .bind(&tenant.id)
            .bind(now_ms())
            .bind(i64::from(admin))
            .execute(&self.pool)
            .await?;
        Ok((tenant, key))
    }

    /// The tenant a valid (not revoked) key belongs to.
    pub async fn tenant_for_key(&self, key: &str) -> Result<Option<Tenant>, StoreError> {
        Ok(self.key_auth(key).await?.map(|k| k.tenant))
    }

    /// What a valid (not revoked) key is.
    pub async fn key_auth(&self, key: &str) -> Result<Option<KeyAuth>, StoreError> {
        let row = sqlx::query(
            "SELECT t.id, t.name, k.key_sha256, k.admin FROM api_keys k JOIN tenants t ON t.id = k.tenant_id \
             WHERE k.key_sha256 = $1 AND k.revoked_ms IS NULL",
        )
        .bind(sha256_hex(key))
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|r| KeyAuth {
            tenant: Tenant {
                id: r.get(0),
                name: r.get(1),
            },
            key_id: key_id_of(&r.get::<String, _>(2)),
            admin: r.get::<i64, _>(3) != 0,
        }))
    }

    /// The keys of one tenant (`Some(tenant id)`) or of all, oldest first.
    pub async fn keys(&self, tenant_id: Option<&str>) -> Result<Vec<KeyInfo>, StoreError> {
        let rows = sqlx::query(
            "SELECT k.key_sha256, t.name, k.admin, k.created_ms, k.revoked_ms FROM api_keys k \
             JOIN tenants t ON t.id = k.tenant_id WHERE (CAST($1 AS TEXT) IS NULL OR k.tenant_id = $1) \
             ORDER BY t.name, k.created_ms, k.key_sha256",
        )
        .bind(tenant_id)
        .fetch_all(&self.pool)
        .await?;
        Ok(rows
            .iter()
            .map(|r| KeyInfo {
                id: key_id_of(&r.get::<String, _>(0)),
                tenant: r.get(1),
                admin: r.get::<i64, _>(2) != 0,
                created_ms: r.get(3),
                revoked_ms: r.get(4),
            })
            .collect())
    }

    /// Revokes the key with public id `key_id` (of the tenant `tenant_id`
    /// when given) and ends its dashboard sessions. `false` when there is no
    /// such key that is still valid.
    pub async fn revoke_key(&self, tenant_id: Option<&str>, key_id: &str) -> Result<bool, StoreError> {
        if !is_key_id(key_id) {
            return Ok(false);
        }
        let now = now_ms();
        let mut tx = self.pool.begin().await?;
        let pattern = format!("{key_id}%");
        let rows = sqlx::query(
            "SELECT key_sha256 FROM api_keys WHERE key_sha256 LIKE $1 AND revoked_ms IS NULL \
             AND (CAST($2 AS TEXT) IS NULL OR tenant_id = $2)",
        )
        .bind(&pattern)
        .bind(tenant_id)
        .fetch_all(&mut *tx)
        .await?;
        let [row] = rows.as_slice() else {
            // none, or (with odds of 2^-64) two keys sharing the id: revoke neither
            return Ok(false);
        };
        let sha: String = row.get(0);
        sqlx::query("UPDATE api_keys SET revoked_ms = $1 WHERE key_sha256 = $2")
            .bind(now)
            .bind(&sha)
            .execute(&mut *tx)
            .await?;
        sqlx::query("UPDATE dashboard_sessions SET revoked_ms = $1 WHERE key_sha256 = $2 AND revoked_ms IS NULL")
            .bind(now)
            .bind(&sha)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(true)
    }

    /// Opens a dashboard session with a valid key: its tenant and the
    /// session token (shown only now; only its SHA-256 is kept).
    pub async fn open_session(&self, key: &str) -> Result<Option<(Tenant, String)>, StoreError> {
        let Some(auth) = self.key_auth(key).await? else {
            return Ok(None);
        };
        let token = format!("hts_{}", &new_key()[3..]);
        let now = now_ms();
        sqlx::query(
            "INSERT INTO dashboard_sessions (token_sha256, key_sha256, tenant_id, created_ms, expires_ms) \
             VALUES ($1, $2, $3, $4, $5)",
        )
        .bind(sha256_hex(&token))
        .bind(sha256_hex(key))
        .bind(&auth.tenant.id)
        .bind(now)
        .bind(now + SESSION_LIFETIME_S * 1000)
        .execute(&self.pool)
        .await?;
        Ok(Some((auth.tenant, token)))
    }

    /// The tenant of a session that is open: not expired, not logged out,
    /// its key not revoked.
    pub async fn session_tenant(&self, token: &str) -> Result<Option<Tenant>, StoreError> {
        let row = sqlx::query(
            "SELECT t.id, t.name FROM dashboard_sessions s JOIN api_keys k ON k.key_sha256 = s.key_sha256 \
             JOIN tenants t ON t.id = s.tenant_id WHERE s.token_sha256 = $1 AND s.revoked_ms IS NULL \
             AND s.expires_ms > $2 AND k.revoked_ms IS NULL",
        )
        .bind(sha256_hex(token))
        .bind(now_ms())
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|r| Tenant {
            id: r.get(0),
            name: r.get(1),
        }))
    }

    /// Ends a session (logout); removes the sessions that ended more than a
    /// lifetime ago.
    pub async fn close_session(&self, token: &str) -> Result<(), StoreError> {
        let now = now_ms();
        sqlx::query("UPDATE dashboard_sessions SET revoked_ms = $1 WHERE token_sha256 = $2 AND revoked_ms IS NULL")
            .bind(now)
            .bind(sha256_hex(token))
            .execute(&self.pool)
            .await?;
        sqlx::query("DELETE FROM dashboard_sessions WHERE expires_ms < $1")
            .bind(now - SESSION_LIFETIME_S * 1000)
            .execute(&self.pool)
            .await?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn a_revoked_key_and_its_sessions_stop_working() {
        for (store, _dir) in super::super::tests::stores().await {
            let (tenant, key) = store.create_key("acme").await.unwrap();
            let (_, admin_key) = store.create_key_with("acme", true).await.unwrap();
            let (_, other) = store.create_key("globex").await.unwrap();
            let auth = store.key_auth(&key).await.unwrap().unwrap();
            assert!(!auth.admin && is_key_id(&auth.key_id));
            assert!(store.key_auth(&admin_key).await.unwrap().unwrap().admin);

            let (session_tenant, token) = store.open_session(&key).await.unwrap().unwrap();
            assert_eq!(session_tenant, tenant);
            assert!(token.starts_with("hts_") && !token.contains(&key[3..]));
            assert_eq!(store.session_tenant(&token).await.unwrap(), Some(tenant.clone()));
            assert_eq!(
                store.session_tenant(&key).await.unwrap(),
                None,
                "a key is no session token"
            );

            let listed = store.keys(Some(&tenant.id)).await.unwrap();
            assert_eq!(listed.len(), 2);
            assert!(listed.iter().all(|k| k.tenant == "acme" && k.revoked_ms.is_none()));
            assert_eq!(store.keys(None).await.unwrap().len(), 3);

            // another tenant's id, a malformed id: nothing revoked
            let other_id = store.key_auth(&other).await.unwrap().unwrap().key_id;
            assert!(!store.revoke_key(Some(&tenant.id), &other_id).await.unwrap());
            assert!(!store.revoke_key(None, "%").await.unwrap());
            assert!(store.key_auth(&other).await.unwrap().is_some());

            assert!(store.revoke_key(Some(&tenant.id), &auth.key_id).await.unwrap());
            assert!(!store.revoke_key(Some(&tenant.id), &auth.key_id).await.unwrap(), "once");
            assert_eq!(store.key_auth(&key).await.unwrap(), None);
            assert_eq!(store.session_tenant(&token).await.unwrap(), None);
            assert_eq!(store.open_session(&key).await.unwrap(), None);
            let listed = store.keys(Some(&tenant.id)).await.unwrap();
            let revoked = listed.iter().find(|k| k.id == auth.key_id).unwrap();
            assert!(revoked.revoked_ms.is_some());
            store.close().await;
        }
    }

    #[tokio::test]
    async fn a_closed_or_expired_session_is_over() {
        for (store, _dir) in super::super::tests::stores().await {
            let (_, key) = store.create_key("acme").await.unwrap();
            let (_, token) = store.open_session(&key).await.unwrap().unwrap();
            let (_, kept) = store.open_session(&key).await.unwrap().unwrap();
            store.close_session(&token).await.unwrap();
            assert_eq!(store.session_tenant(&token).await.unwrap(), None);
            assert!(
                store.session_tenant(&kept).await.unwrap().is_some(),
                "logout ends one session"
            );
            sqlx::query("UPDATE dashboard_sessions SET expires_ms = $1")
                .bind(now_ms() - 1)
                .execute(&store.pool)
                .await
                .unwrap();
            assert_eq!(store.session_tenant(&kept).await.unwrap(), None);
            store.close().await;
        }
    }
}
