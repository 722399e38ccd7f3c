//! The demo's self-calibrating asset: a cmm-lift whose oil has taken in air
//! and whose p_A transmitter reads 3 bar high (tests/data/cmm-lift-aerated-1
//! and -2, two duty cycles an hour apart), with automatic recalibration on.
//! Its first runs misfit, the service calibrates the bulk modulus and the
//! offset by itself, and the runs are simulated again with the calibrated
//! version: the dashboard's twin section shows it happen.

use crate::store::{NewAsset, RecalibrationPolicy, StoreError, Tenant};
use crate::telemetry::parse_csv;
use crate::twin::{DEFAULT_FIT_RATIO, follow_machine_file};

const AERATED: [&str; 2] = [
    include_str!("../../../tests/data/cmm-lift-aerated-1.csv"),
    include_str!("../../../tests/data/cmm-lift-aerated-2.csv"),
];

/// Serial of the asset.
pub const SERIAL: &str = "DEMO-AIR";

/// Creates the asset, its policy (both duty cycles, bulk modulus and the
/// p_A offset) and queues its duty cycles.
pub async fn seed_aerated_twin(state: &crate::http::AppState, tenant: &Tenant) -> Result<(), StoreError> {
    let asset = state
        .store
        .create_asset(&tenant.id, &NewAsset::new("cmm-lift", SERIAL, "2025-11-03"))
        .await?;
    follow_machine_file(&state.store, &tenant.id, &asset)
        .await
        .map_err(|e| StoreError::corrupt("demo machine", e))?;
    state
        .store
        .set_recalibration_policy(
            &asset.id,
            Some(&RecalibrationPolicy {
                fit_ratio: DEFAULT_FIT_RATIO,
                duty_cycles: AERATED.len() as i64,
                parameters: vec!["fluid.bulk_modulus_mpa".into(), "sensors.p-lift-a.offset".into()],
            }),
        )
        .await?;
    for csv in AERATED {
        let parsed = parse_csv(csv.as_bytes()).map_err(|e| StoreError::corrupt("demo duty cycle", e))?;
        super::demo::queue_recorded(state, &tenant.id, &asset.id, &parsed).await?;
    }
    Ok(())
}
