//! `hydrotwin keys create|list|revoke`: API keys in the service's database.
//! A new key is printed once (only its SHA-256 is stored); a key is listed
//! and revoked by its public id, the first 16 hex digits of that SHA-256.

use clap::{Args, Subcommand};

use crate::store::{DEFAULT_DATABASE, KeyInfo, Store, is_key_id};

/// What `hydrotwin keys` does.
#[derive(Debug, Subcommand)]
pub enum KeysCommand {
    /// Create an API key for a tenant (the tenant is created if new).
    Create(CreateKeyArgs),
    /// List the keys (id, tenant, admin, created, revoked), never the keys themselves.
    List(ListKeysArgs),
    /// Revoke a key by its id: its calls and dashboard sessions stop at once.
    Revoke(RevokeKeyArgs),
}

#[derive(Debug, Args)]
pub struct CreateKeyArgs {
    /// Tenant name.
    #[arg(long)]
    pub tenant: String,
    /// A tenant admin key: it may also list, create and revoke the tenant's
    /// keys through `/api/v1/keys`.
    #[arg(long)]
    pub admin: bool,
    /// Database URL (`sqlite://FILE` or `postgres://...`).
    #[arg(long, default_value = DEFAULT_DATABASE)]
    pub database: String,
}

#[derive(Debug, Args)]
pub struct ListKeysArgs {
    /// Only this tenant's keys.
    #[arg(long)]
    pub tenant: Option<String>,
    /// Database URL (`sqlite://FILE` or `postgres://...`).
    #[arg(long, default_value = DEFAULT_DATABASE)]
    pub database: String,
}

#[derive(Debug, Args)]
pub struct RevokeKeyArgs {
    /// The key's id, as `keys list` shows it.
    pub id: String,
    /// Database URL (`sqlite://FILE` or `postgres://...`).
    #[arg(long, default_value = DEFAULT_DATABASE)]
    pub database: String,
}

/// Why a `keys` command failed.
#[derive(Debug, thiserror::Error)]
pub enum KeysError {
    #[error("no tenant {0}")]
    NoTenant(String),
    #[error("`{0}` is not a key id (16 hex digits, as `hydrotwin keys list` shows)")]
    NotAnId(String),
    #[error("no valid key {0} (unknown or already revoked)")]
    NoKey(String),
}

pub fn run(command: &KeysCommand) -> anyhow::Result<String> {
    let runtime = tokio::runtime::Runtime::new()?;
    runtime.block_on(async {
        let database = match command {
            KeysCommand::Create(a) => &a.database,
            KeysCommand::List(a) => &a.database,
            KeysCommand::Revoke(a) => &a.database,
        };
        let store = Store::open(database).await?;
        let out = execute(&store, command).await;
        store.close().await;
        out
    })
}

async fn execute(store: &Store, command: &KeysCommand) -> anyhow::Result<String> {
    match command {
        KeysCommand::Create(args) => Ok(store.create_key_with(&args.tenant, args.admin).await?.1),
        KeysCommand::List(args) => {
            let tenant_id = match &args.tenant {
                None => None,
                Some(name) => Some(
                    store
                        .tenant_by_name(name)
                        .await?
                        .ok_or_else(|| KeysError::NoTenant(name.clone()))?
                        .id,
                ),
            };
            Ok(table(&store.keys(tenant_id.as_deref()).await?))
        }
        KeysCommand::Revoke(args) => {
            let id = args.id.trim().to_ascii_lowercase();
            if !is_key_id(&id) {
                return Err(KeysError::NotAnId(args.id.clone()).into());
            }
            match store.revoke_key(None, &id).await? {
                true => Ok(format!("revoked {id}")),
                false => Err(KeysError::NoKey(id).into()),
            }
        }
    }
}

/// The listing: one key a line under a header, times in UTC.
fn table(keys: &[KeyInfo]) -> String {
    let mut out = format!(
        "{:<16}  {:<20}  {:<5}  {:<20}  {}",
        "id", "tenant", "admin", "created", "revoked"
    );
    for k in keys {
        out.push_str(&format!(
            "\n{:<16}  {:<20}  {:<5}  {:<20}  {}",
            k.id,
            k.tenant,
            if k.admin { "yes" } else { "no" },
            utc(k.created_ms),
            k.revoked_ms.map(utc).unwrap_or_else(|| "-".into())
        ));
    }
    out
}

/// `YYYY-MM-DDTHH:MM:SSZ` of epoch milliseconds.
fn utc(ms: i64) -> String {
    let s = ms.div_euclid(1000);
    let (days, rest) = (s.div_euclid(86_400), s.rem_euclid(86_400));
    let date = hydrotwin_core::fatigue::CivilDate::from_days_since_epoch(days);
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
        date.year,
        date.month,
        date.day,
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}
