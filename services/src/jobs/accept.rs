//! An upload accepted onto its asset's timeline in one transaction: its
//! duty cycles stored and their runs queued and, when it replaces duty
//! cycles it overlaps, those removed with their runs and damage and the
//! asset's fatigue recounted in time order over the runs that remain (the
//! new runs are counted in when they are done, as any out-of-order arrival).
//! Either all of it is stored or none of it.

use crate::store::{AcceptedUpload, NewUpload, Placed, Store, StoreError, place_upload_in};

use super::fatigue::recount_asset_in;

/// Accepts `new` (see the module docs); a retry with its Idempotency-Key
/// gets the first upload's runs.
pub async fn accept_upload(store: &Store, new: &NewUpload<'_>) -> Result<AcceptedUpload, StoreError> {
    if let Some(found) = store.replay_upload(new).await? {
        return Ok(found);
    }
    let mut tx = store.pool().begin().await?;
    let accepted = match place_upload_in(&mut tx, new).await? {
        Placed::Stored(accepted) => accepted,
        Placed::KeySeen => {
            tx.rollback().await?;
            return store.replay_after_conflict(new).await;
        }
    };
    if !accepted.replaced.is_empty() {
        recount_asset_in(&mut tx, new.asset)
            .await
            .map_err(|e| StoreError::corrupt(format!("fatigue of asset {}", new.asset), e))?;
    }
    tx.commit().await?;
    Ok(accepted)
}
