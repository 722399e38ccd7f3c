//! An asset's machine versions: made from its machine file when it has none
//! (an asset created before versions were kept), and a new file version when
//! the asset names another machine or its uploaded file changed.

use hydrotwin_core::machine::Format;
use thiserror::Error;

use crate::machine_source::{format_name, resolve_machine};
use crate::store::{
    Asset, MachineVersion, NewMachineVersion, Store, StoreError, VersionOrigin, add_file_version_if_changed_in,
    requeue_runs_from_in,
};

/// Why an asset's twin cannot be read or changed.
#[derive(Debug, Error)]
pub enum TwinError {
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The asset names a machine the tenant does not have.
    #[error("machine {0} is not known")]
    UnknownMachine(String),
}

/// The asset's versions, oldest first; version 1 is made from its machine
/// file when there is none yet.
pub async fn asset_versions(store: &Store, tenant: &str, asset: &Asset) -> Result<Vec<MachineVersion>, TwinError> {
    let versions = store.machine_versions(&asset.id).await?;
    if !versions.is_empty() {
        return Ok(versions);
    }
    if let Err(e) = follow_machine_file(store, tenant, asset).await {
        // another worker made version 1 at the same moment: read it
        let again = store.machine_versions(&asset.id).await?;
        if again.is_empty() {
            return Err(e);
        }
        return Ok(again);
    }
    Ok(store.machine_versions(&asset.id).await?)
}

/// Adds a file version, valid for every duty cycle, when the asset's latest
/// file version is not its machine file as it is now (another machine name,
/// or an uploaded file that changed); the asset's done runs are queued again
/// with it (their fatigue is recounted), except when it is the first version
/// (the runs of an asset from before versions were kept used that file).
/// Returns its number, `None` when
/// nothing changed.
pub async fn follow_machine_file(store: &Store, tenant: &str, asset: &Asset) -> Result<Option<i64>, TwinError> {
    let machine = &asset.fields.machine;
    let file = resolve_machine(store, tenant, machine)
        .await?
        .ok_or_else(|| TwinError::UnknownMachine(machine.clone()))?;
    let mut tx = store.pool().begin().await.map_err(StoreError::from)?;
    let added = add_file_version_if_changed_in(
        &mut tx,
        &asset.id,
        &NewMachineVersion {
            origin: VersionOrigin::File,
            machine,
            calibration_id: None,
            valid_from_s: None,
            format: format_name(file.format),
            text: &file.text,
        },
    )
    .await?;
    let Some(number) = added else {
        tx.rollback().await.map_err(StoreError::from)?;
        return Ok(None);
    };
    if number > 1 {
        requeue_runs_from_in(&mut tx, &asset.id, None).await?;
    }
    tx.commit().await.map_err(StoreError::from)?;
    Ok(Some(number))
}

/// The format a version's text was stored in.
pub fn version_format(version: &MachineVersion) -> Format {
    if version.format == "json" {
        Format::Json
    } else {
        Format::Toml
    }
}
