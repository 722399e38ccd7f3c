//! `hydrotwin serve --demo`: a demo tenant with a new key, one asset of each
//! built-in machine and its machine family's recorded work cycle (tests/data,
//! field telemetry of a truth variant: payloads picked up and set down,
//! sensor noise) queued for each asset whose machine knows its channels, so
//! the first start shows payloads per lift, fits that are not zero and
//! remaining lives an engineer recognises; and a cmm-lift that calibrates
//! itself (`demo_twin`).

use hydrotwin_core::machine::builtin;

use crate::http::AppState;
use crate::machine_source::resolve_machine;
use crate::store::{NewAsset, NewDutyCycle, StoreError};
use crate::telemetry::{ParsedUpload, UploadLimits, parse_csv, validate};

/// Name of the demo tenant.
pub const DEMO_TENANT: &str = "demo";

/// The recorded work cycles of the demo by machine-name prefix, the longest
/// matching prefix first (each made from a recipe in tests/field, see
/// tests/data/README.md).
const DEMO_DUTY_CYCLES: &[(&str, &str)] = &[
    ("hooklift", include_str!("../../../tests/data/hooklift-work-1.csv")),
    ("cmm-lift", include_str!("../../../tests/data/cmm-lift-work-60s.csv")),
    // the forwarder's work cycle with a grapple load takes 20 times the
    // steps of its empty cycle (tests/data/README.md); until that is found
    // the demo replays the empty cycle
    (
        "forwarder-loader",
        include_str!("../../../tests/data/forwarder-loader-duty-1.csv"),
    ),
];

/// Seeds the demo (assets only once) and returns a new demo key.
pub async fn seed_demo(state: &AppState) -> Result<String, StoreError> {
    let (tenant, key) = state.store.create_key(DEMO_TENANT).await?;
    if !state.store.assets(&tenant.id).await?.is_empty() {
        return Ok(key);
    }
    for (k, b) in builtin::BUILTINS.iter().enumerate() {
        let asset = state
            .store
            .create_asset(
                &tenant.id,
                &NewAsset::new(b.name, &format!("DEMO-{:03}", k + 1), "2024-06-01"),
            )
            .await?;
        let Some(text) = resolve_machine(&state.store, &tenant.id, b.name).await? else {
            continue;
        };
        let Some((_, csv)) = DEMO_DUTY_CYCLES.iter().find(|(prefix, _)| b.name.starts_with(prefix)) else {
            continue;
        };
        let parsed = parse_csv(csv.as_bytes()).map_err(|e| StoreError::corrupt("demo duty cycle", e))?;
        let duty = parsed.duty.clone();
        let fits = tokio::task::spawn_blocking(move || {
            text.build()
                .is_ok_and(|m| validate(&duty, &m, &UploadLimits::default(), false).is_ok())
        })
        .await
        .unwrap_or(false);
        if fits {
            queue_recorded(state, &tenant.id, &asset.id, &parsed).await?;
        }
    }
    super::demo_twin::seed_aerated_twin(state, &tenant).await?;
    state.jobs.wake();
    Ok(key)
}

/// Stores a recorded duty cycle of the demo for `asset` and queues its run.
pub(super) async fn queue_recorded(
    state: &AppState,
    tenant: &str,
    asset: &str,
    parsed: &ParsedUpload,
) -> Result<(), StoreError> {
    state
        .store
        .accept_duty_cycle(&NewDutyCycle {
            tenant,
            asset,
            start_s: parsed.start_s.unwrap_or(0.0),
            duty: &parsed.duty,
            idempotency: None,
        })
        .await?;
    Ok(())
}
