//! A fresh, empty database on the PostgreSQL server of
//! `HYDROTWIN_TEST_POSTGRES_URL` for each test, so tests stay independent.

use hydrotwin_service::store::new_id;
use hydrotwin_service::test_prerequisite;

/// A new database named `hydrotwin_LABEL_ID` on the server of `url`; its URL.
pub async fn fresh_postgres_database(url: &str, label: &str) -> String {
    use sqlx::Connection;
    sqlx::any::install_default_drivers();
    let (server, _) = url.rsplit_once('/').expect("a database URL ends in /NAME");
    let name = format!("hydrotwin_{label}_{}", new_id());
    let mut admin = sqlx::AnyConnection::connect(url).await.unwrap();
    sqlx::raw_sql(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
        .execute(&mut admin)
        .await
        .unwrap();
    admin.close().await.unwrap();
    format!("{server}/{name}")
}

/// [`fresh_postgres_database`] for the test `test` of the binary `binary`
/// (from a test without a runtime); `None` when the variable is unset, after
/// a `SKIPPED` line on stderr (a failure under `CI`, see
/// `hydrotwin_service::test_prerequisite`).
pub fn postgres_database(binary: &str, test: &str) -> Option<String> {
    let url = test_prerequisite::postgres_url(&format!("{binary} {test} on PostgreSQL"))?;
    let runtime = tokio::runtime::Runtime::new().unwrap();
    Some(runtime.block_on(fresh_postgres_database(&url, &format!("{binary}_{test}"))))
}
