//! Schema migrations, embedded: `migrations/sqlite/*.sql` or
//! `migrations/postgres/*.sql`, applied in version order, each in its own
//! transaction, and recorded in `schema_migrations`.

use sqlx::Row;

use super::{Backend, Store, StoreError, now_ms};

/// `(version, name, SQL)` of every SQLite migration.
const SQLITE: &[(i64, &str, &str)] = &[
    (
        1,
        "initial",
        include_str!("../../../migrations/sqlite/0001_initial.sql"),
    ),
    (
        2,
        "run_recordings",
        include_str!("../../../migrations/sqlite/0002_run_recordings.sql"),
    ),
    (
        3,
        "leases_and_fatigue_counters",
        include_str!("../../../migrations/sqlite/0003_leases_and_fatigue_counters.sql"),
    ),
    (
        4,
        "idempotency_body_hash",
        include_str!("../../../migrations/sqlite/0004_idempotency_body_hash.sql"),
    ),
    (
        5,
        "life_uncertainty_and_usage",
        include_str!("../../../migrations/sqlite/0005_life_uncertainty_and_usage.sql"),
    ),
    (6, "alerts", include_str!("../../../migrations/sqlite/0006_alerts.sql")),
    (
        7,
        "asset_twin",
        include_str!("../../../migrations/sqlite/0007_asset_twin.sql"),
    ),
    (
        8,
        "upload_timeline",
        include_str!("../../../migrations/sqlite/0008_upload_timeline.sql"),
    ),
    (
        9,
        "key_revocation_and_sessions",
        include_str!("../../../migrations/sqlite/0009_key_revocation_and_sessions.sql"),
    ),
];

/// `(version, name, SQL)` of every PostgreSQL migration.
const POSTGRES: &[(i64, &str, &str)] = &[
    (
        1,
        "initial",
        include_str!("../../../migrations/postgres/0001_initial.sql"),
    ),
    (
        2,
        "run_recordings",
        include_str!("../../../migrations/postgres/0002_run_recordings.sql"),
    ),
    (
        3,
        "leases_and_fatigue_counters",
        include_str!("../../../migrations/postgres/0003_leases_and_fatigue_counters.sql"),
    ),
    (
        4,
        "idempotency_body_hash",
        include_str!("../../../migrations/postgres/0004_idempotency_body_hash.sql"),
    ),
    (
        5,
        "life_uncertainty_and_usage",
        include_str!("../../../migrations/postgres/0005_life_uncertainty_and_usage.sql"),
    ),
    (
        6,
        "alerts",
        include_str!("../../../migrations/postgres/0006_alerts.sql"),
    ),
    (
        7,
        "asset_twin",
        include_str!("../../../migrations/postgres/0007_asset_twin.sql"),
    ),
    (
        8,
        "upload_timeline",
        include_str!("../../../migrations/postgres/0008_upload_timeline.sql"),
    ),
    (
        9,
        "key_revocation_and_sessions",
        include_str!("../../../migrations/postgres/0009_key_revocation_and_sessions.sql"),
    ),
];

/// Applies the migrations the database has not seen, all in one transaction
/// (on PostgreSQL under an advisory lock, so replicas starting together
/// migrate once).
pub(super) async fn apply(store: &Store) -> Result<(), StoreError> {
    let failed = |version: i64, e: sqlx::Error| StoreError::Migrate(format!("migration {version}: {e}"));
    let mut tx = store.pool.begin().await?;
    let migrations = match store.backend {
        Backend::Sqlite => SQLITE,
        Backend::Postgres => {
            sqlx::raw_sql("SELECT pg_advisory_xact_lock(4817305521)")
                .execute(&mut *tx)
                .await?;
            POSTGRES
        }
    };
    sqlx::raw_sql(
        "CREATE TABLE IF NOT EXISTS schema_migrations (version BIGINT PRIMARY KEY, name TEXT NOT NULL, \
         applied_ms BIGINT NOT NULL)",
    )
    .execute(&mut *tx)
    .await?;
    for &(version, name, sql) in migrations {
        let seen = sqlx::query("SELECT version FROM schema_migrations WHERE version = $1")
            .bind(version)
            .fetch_optional(&mut *tx)
            .await?;
        if seen.is_some_and(|r| r.get::<i64, _>(0) == version) {
            continue;
        }
        sqlx::raw_sql(sql)
            .execute(&mut *tx)
            .await
            .map_err(|e| failed(version, e))?;
        sqlx::query("INSERT INTO schema_migrations (version, name, applied_ms) VALUES ($1, $2, $3)")
            .bind(version)
            .bind(name)
            .bind(now_ms())
            .execute(&mut *tx)
            .await
            .map_err(|e| failed(version, e))?;
    }
    tx.commit().await?;
    Ok(())
}
