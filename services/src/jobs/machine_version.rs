//! The machine version a job works on: the asset's version valid at an
//! instant (`twin::asset_versions`), and the error of reading its text.

use hydrotwin_core::machine::MachineError;

use crate::store::{Asset, MachineVersion, Store, version_for};
use crate::twin::{TwinError, asset_versions};

/// Why a job has no machine version to work on.
#[derive(Debug, thiserror::Error)]
pub enum VersionError {
    #[error(transparent)]
    Versions(#[from] TwinError),
    #[error("asset {asset} has no machine version")]
    NoMachineVersion { asset: String },
    /// The version's text does not parse or build.
    #[error("machine {machine} version {version}: {source}")]
    Machine {
        machine: String,
        version: i64,
        source: Box<MachineError>,
    },
}

impl VersionError {
    /// `source` as the fault of reading `version`.
    pub fn of(version: &MachineVersion, source: MachineError) -> Self {
        VersionError::Machine {
            machine: version.machine.clone(),
            version: version.version,
            source: Box::new(source),
        }
    }
}

/// The version of `asset` (of `tenant`) valid at `t_s`, epoch s.
pub async fn version_at(store: &Store, tenant: &str, asset: &Asset, t_s: f64) -> Result<MachineVersion, VersionError> {
    let versions = asset_versions(store, tenant, asset).await?;
    version_for(&versions, t_s)
        .cloned()
        .ok_or_else(|| VersionError::NoMachineVersion {
            asset: asset.id.clone(),
        })
}
