//! Alerts on the remaining life (docs/life.md): per asset, thresholds on a
//! hot spot's share of the allowed damage and on its remaining operating
//! hours, and a notice before the next special assessment (ISO 12482 6.2,
//! due a number of years after commissioning). An alert is raised once
//! when its condition starts to hold and cleared when it stops, so each
//! crossing fires once; a raised alert goes to the tenant's webhook.

pub mod signature;
#[cfg(test)]
mod tests;
pub mod webhook;

use hydrotwin_core::fatigue::CivilDate;

use crate::domain::{LifeError, asset_life};
use crate::store::{Alert, AlertThresholds, Asset, Store};
pub use webhook::{DEFAULT_RETRY, Retry, deliver};

/// One condition of an asset: what it watches and whether it holds now.
struct Condition {
    hot_spot: String,
    kind: &'static str,
    threshold: f64,
    value: f64,
    holds: bool,
    message: String,
}

/// The day the special assessment is due: `years` after `commissioned`
/// (29 February moves to 28 February in other years).
pub fn assessment_due(commissioned: CivilDate, years: i64) -> CivilDate {
    let year = commissioned.year + years;
    CivilDate::new(year, commissioned.month, commissioned.day)
        .or_else(|_| CivilDate::new(year, commissioned.month, 28))
        .unwrap_or(commissioned)
}

async fn conditions(
    store: &Store,
    asset: &Asset,
    t: &AlertThresholds,
    today: CivilDate,
) -> Result<Vec<Condition>, LifeError> {
    let mut out = Vec::new();
    for life in asset_life(store, asset, today).await? {
        if let Some(share) = t.damage_share {
            let value = life.damage / life.allowed_damage;
            out.push(Condition {
                hot_spot: life.hot_spot.clone(),
                kind: "damage_share",
                threshold: share,
                value,
                holds: value >= share,
                message: format!(
                    "hot spot {} has used {:.1} % of its allowed damage (threshold {:.1} %)",
                    life.hot_spot,
                    100.0 * value,
                    100.0 * share
                ),
            });
        }
        if let (Some(hours), Some(left)) = (t.remaining_hours, life.remaining_hours) {
            out.push(Condition {
                hot_spot: life.hot_spot.clone(),
                kind: "remaining_hours",
                threshold: hours,
                value: left,
                holds: left <= hours,
                message: format!(
                    "hot spot {} has {left:.0} operating hours left (threshold {hours:.0} h)",
                    life.hot_spot
                ),
            });
        }
    }
    if let (Some(days), Some(commissioned)) = (t.assessment_notice_days, CivilDate::parse(&asset.fields.commissioned)) {
        let due = assessment_due(commissioned, t.special_assessment_years);
        let left = due.days_since_epoch() - today.days_since_epoch();
        out.push(Condition {
            hot_spot: String::new(),
            kind: "special_assessment",
            threshold: days as f64,
            value: left as f64,
            holds: left <= days,
            message: format!(
                "the special assessment (ISO 12482) is due on {due}, {} years after commissioning: {left} days",
                t.special_assessment_years
            ),
        });
    }
    Ok(out)
}

/// Raises the alerts of `asset` whose condition now holds and has no open
/// alert, clears those whose condition no longer holds; the raised ones.
pub async fn evaluate(store: &Store, tenant: &str, asset: &Asset, today: CivilDate) -> Result<Vec<Alert>, String> {
    let fault = |e: crate::store::StoreError| e.to_string();
    let Some(thresholds) = store.alert_thresholds(&asset.id).await.map_err(fault)? else {
        return Ok(Vec::new());
    };
    let hook = store.webhook(tenant).await.map_err(fault)?;
    let mut raised = Vec::new();
    for c in conditions(store, asset, &thresholds, today)
        .await
        .map_err(|e| e.to_string())?
    {
        let open = store.open_alert(&asset.id, &c.hot_spot, c.kind).await.map_err(fault)?;
        match (c.holds, open) {
            (true, None) => {
                let delivery = if hook.is_some() { "pending" } else { "none" };
                let alert = store
                    .raise_alert(
                        tenant,
                        &asset.id,
                        &c.hot_spot,
                        c.kind,
                        c.threshold,
                        c.value,
                        &c.message,
                        delivery,
                    )
                    .await
                    .map_err(fault)?;
                raised.extend(alert);
            }
            (false, Some(alert)) => store.clear_alert(&alert.id).await.map_err(fault)?,
            _ => {}
        }
    }
    Ok(raised)
}

/// Delivers `alerts` to the tenant's webhook (if it has one), one after another.
pub async fn notify(store: &Store, tenant: &str, alerts: &[Alert], retry: Retry) -> Result<(), String> {
    let Some(hook) = store.webhook(tenant).await.map_err(|e| e.to_string())? else {
        return Ok(());
    };
    for alert in alerts {
        deliver(store, &hook, alert, retry).await?;
    }
    Ok(())
}

/// [`evaluate`], then [`notify`] in the background; errors are logged.
pub async fn evaluate_and_notify(store: &Store, tenant: &str, asset: &Asset, today: CivilDate) {
    match evaluate(store, tenant, asset, today).await {
        Ok(raised) if !raised.is_empty() => {
            let (store, tenant) = (store.clone(), tenant.to_string());
            tokio::spawn(async move {
                if let Err(e) = notify(&store, &tenant, &raised, DEFAULT_RETRY).await {
                    tracing::error!(tenant, error = %e, "alert delivery");
                }
            });
        }
        Ok(_) => {}
        Err(e) => tracing::error!(asset = %asset.id, error = %e, "alert evaluation"),
    }
}
