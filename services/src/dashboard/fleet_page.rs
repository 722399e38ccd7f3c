//! The fleet page: one row per asset with its worst hot spot, damage,
//! remaining life and last run.

use super::escape::{encode_path_segment, escape_html};
use super::number_format::{MISSING, hours, percent};
use super::page_layout::{cell, meter, page, status_badge};
use super::view_model::{FleetRow, FleetView};

/// The HTML of the fleet page.
pub fn fleet_page(view: &FleetView) -> String {
    let mut body = String::from("<h1>Fleet</h1>");
    if view.assets.is_empty() {
        body.push_str(r#"<p class="notice">No assets yet. Create one through the API (POST /api/v1/assets).</p>"#);
    } else {
        body.push_str(
            r#"<table class="cards fleet"><thead><tr><th>Asset</th><th>Machine</th><th>Worst hot spot</th><th class="num">Damage</th><th class="num">Remaining life</th><th>Last run</th></tr></thead><tbody>"#,
        );
        for row in &view.assets {
            body.push_str(&fleet_row(row));
        }
        body.push_str("</tbody></table>");
    }
    page("Fleet", Some(&view.tenant.name), &body)
}

fn fleet_row(row: &FleetRow) -> String {
    let asset = format!(
        r#"<a href="/assets/{}">{}</a>"#,
        encode_path_segment(&row.asset_id),
        escape_html(&row.serial)
    );
    let damage = format!("{}{}", percent(row.damage), meter(row.damage, row.allowed_damage));
    let life = match (&row.end_of_life, hours(row.remaining_hours)) {
        (Some(date), h) => format!("{h}<br><small>until {}</small>", escape_html(date)),
        (None, h) => h,
    };
    let last_run = match &row.last_run {
        Some(run) => format!(
            r#"<a href="/runs/{}">{}</a> {}"#,
            encode_path_segment(&run.run_id),
            escape_html(&run.submitted_at),
            status_badge(run.status)
        ),
        None => MISSING.to_string(),
    };
    format!(
        r#"<tr data-asset="{id}">{}{}{}{}{}{}</tr>"#,
        cell("Asset", "", &asset),
        cell("Machine", "", &escape_html(&row.machine)),
        cell(
            "Worst hot spot",
            "",
            &row.worst_hot_spot.as_deref().map_or(MISSING.to_string(), escape_html)
        ),
        cell("Damage", "num", &damage),
        cell("Remaining life", "num", &life),
        cell("Last run", "", &last_run),
        id = escape_html(&row.asset_id),
    )
}
