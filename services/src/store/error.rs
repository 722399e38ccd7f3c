//! Store failures.

use thiserror::Error;

use super::KeyReuse;

#[derive(Debug, Error)]
pub enum StoreError {
    #[error("cannot open the database {0}")]
    Open(String),
    #[error("database migration failed: {0}")]
    Migrate(String),
    #[error("database: {0}")]
    Database(#[from] sqlx::Error),
    #[error("stored {what} is corrupt: {message}")]
    Corrupt { what: String, message: String },
    #[error("{0}")]
    Conflict(String),
    /// An Idempotency-Key reused for another asset or with another body.
    #[error("{message}")]
    IdempotencyKeyReused { reuse: KeyReuse, message: String },
    /// A duty cycle overlapping time already accepted for its asset.
    #[error("{message}")]
    Overlap {
        /// The run of the duty cycle it overlaps.
        existing_run: String,
        message: String,
    },
}

impl StoreError {
    pub(crate) fn corrupt(what: impl Into<String>, message: impl std::fmt::Display) -> Self {
        StoreError::Corrupt {
            what: what.into(),
            message: message.to_string(),
        }
    }
}
