//! `hydrotwin keys create --tenant NAME [--database URL]`: a new API key,
//! printed once (only its SHA-256 is stored).

use clap::{Args, Subcommand};

use crate::store::{DEFAULT_DATABASE, Store};

/// What `hydrotwin keys` does.
#[derive(Debug, Subcommand)]
pub enum KeysCommand {
    /// Create an API key for a tenant (the tenant is created if new).
    Create(CreateKeyArgs),
}

#[derive(Debug, Args)]
pub struct CreateKeyArgs {
    /// Tenant name.
    #[arg(long)]
    pub tenant: String,
    /// Database URL (`sqlite://FILE` or `postgres://...`).
    #[arg(long, default_value = DEFAULT_DATABASE)]
    pub database: String,
}

pub fn run(command: &KeysCommand) -> anyhow::Result<String> {
    let KeysCommand::Create(args) = command;
    let runtime = tokio::runtime::Runtime::new()?;
    runtime.block_on(async {
        let store = Store::open(&args.database).await?;
        let (_, key) = store.create_key(&args.tenant).await?;
        store.close().await;
        Ok(key)
    })
}
