//! The fleet page: one row per asset, the most urgent first (least
//! remaining life in calendar time at the asset's usage, then the largest
//! share of its allowed damage; assets without telemetry last), each row
//! marked by urgency with its worst hot spot, damage, remaining life and
//! last run.

use std::cmp::Ordering;

use super::escape::{encode_path_segment, escape_html};
use super::number_format::{MISSING, calendar_life, damage_share, hours};
use super::page_layout::{cell, meter, page, status_badge};
use super::view_model::{FleetRow, FleetView};

/// How soon an asset needs someone's attention.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Urgency {
    /// Less than 6 months left, or 80 % of the allowed damage used.
    Act,
    /// Less than 2 years left, or half of the allowed damage used.
    Plan,
    /// Neither.
    Fine,
    /// No telemetry yet: nothing is known.
    Unknown,
}

impl Urgency {
    /// The urgency of a fleet row.
    pub fn of(row: &FleetRow) -> Self {
        if row.last_run.is_none() || row.damage.is_none() {
            return Urgency::Unknown;
        }
        let share = row.damage.unwrap_or(0.0) / row.allowed_damage;
        let years = row.remaining_years.unwrap_or(f64::INFINITY);
        if years < 0.5 || share >= 0.8 {
            Urgency::Act
        } else if years < 2.0 || share >= 0.5 {
            Urgency::Plan
        } else {
            Urgency::Fine
        }
    }

    fn class(self) -> &'static str {
        match self {
            Urgency::Act => "urgency-act",
            Urgency::Plan => "urgency-plan",
            Urgency::Fine => "urgency-fine",
            Urgency::Unknown => "urgency-unknown",
        }
    }

    fn words(self) -> &'static str {
        match self {
            Urgency::Act => "act now",
            Urgency::Plan => "plan",
            Urgency::Fine => "fine",
            Urgency::Unknown => "no telemetry yet",
        }
    }
}

/// The fleet's rows, the most urgent first.
pub fn by_urgency(rows: &[FleetRow]) -> Vec<&FleetRow> {
    let mut sorted: Vec<&FleetRow> = rows.iter().collect();
    let years = |r: &FleetRow| r.remaining_years.unwrap_or(f64::INFINITY);
    let share = |r: &FleetRow| r.damage.unwrap_or(0.0) / r.allowed_damage;
    sorted.sort_by(|a, b| {
        let (ua, ub) = (Urgency::of(a), Urgency::of(b));
        (ua == Urgency::Unknown)
            .cmp(&(ub == Urgency::Unknown))
            .then(years(a).partial_cmp(&years(b)).unwrap_or(Ordering::Equal))
            .then(share(b).partial_cmp(&share(a)).unwrap_or(Ordering::Equal))
            .then(a.serial.cmp(&b.serial))
    });
    sorted
}

/// The HTML of the fleet page.
pub fn fleet_page(view: &FleetView) -> String {
    let mut body = String::from("<h1>Fleet</h1>");
    if view.assets.is_empty() {
        body.push_str(r#"<p class="notice">No assets yet. Create one through the API (POST /api/v1/assets).</p>"#);
    } else {
        body.push_str(
            r#"<p class="legend"><span class="urgency-act">act now</span>: less than 6 months of life or 80 % of the allowed damage used; <span class="urgency-plan">plan</span>: less than 2 years or half used; <span class="urgency-fine">fine</span>: the rest. The most urgent first.</p>"#,
        );
        body.push_str(
            r#"<table class="cards fleet"><thead><tr><th>Asset</th><th>Machine</th><th>Worst hot spot</th><th class="num">Damage</th><th class="num">Remaining life</th><th>Last run</th></tr></thead><tbody>"#,
        );
        for row in by_urgency(&view.assets) {
            body.push_str(&fleet_row(row));
        }
        body.push_str("</tbody></table>");
    }
    page("Fleet", Some(&view.tenant.name), &body)
}

fn fleet_row(row: &FleetRow) -> String {
    let urgency = Urgency::of(row);
    let asset = format!(
        r#"<a href="/assets/{}">{}</a><br><small class="{}">{}</small>"#,
        encode_path_segment(&row.asset_id),
        escape_html(&row.serial),
        urgency.class(),
        urgency.words()
    );
    let damage = if urgency == Urgency::Unknown {
        MISSING.to_string()
    } else {
        format!(
            "{}{}",
            escape_html(&damage_share(row.damage)),
            meter(row.damage, row.allowed_damage)
        )
    };
    let life = match (urgency, row.remaining_years) {
        (Urgency::Unknown, _) => r#"<span class="no-telemetry">no telemetry yet</span>"#.to_string(),
        (_, Some(y)) if y > super::number_format::LONGEST_SHOWN_YEARS || y.is_infinite() => calendar_life(Some(y)),
        (_, years) => {
            let until = row.end_of_life.as_deref().map_or(String::new(), |d| {
                format!("<br><small>until {}</small>", escape_html(d))
            });
            format!(
                "{}{until}<br><small>{}</small>",
                hours(row.remaining_hours),
                calendar_life(years)
            )
        }
    };
    let last_run = match &row.last_run {
        Some(run) => format!(
            r#"<a href="/runs/{}">{}</a> {}"#,
            encode_path_segment(&run.run_id),
            escape_html(&run.submitted_at),
            status_badge(run.status)
        ),
        None => format!(
            r#"<small>send a duty cycle: <code>POST /api/v1/assets/{}/duty-cycles</code></small>"#,
            escape_html(&row.asset_id)
        ),
    };
    let worst = match &row.worst_hot_spot {
        Some(h) if urgency != Urgency::Unknown => format!("<strong>{}</strong>", escape_html(h)),
        _ => MISSING.to_string(),
    };
    format!(
        r#"<tr data-asset="{id}" class="{class}">{}{}{}{}{}{}</tr>"#,
        cell("Asset", "", &asset),
        cell("Machine", "", &escape_html(&row.machine)),
        cell("Worst hot spot", "", &worst),
        cell("Damage", "num", &damage),
        cell("Remaining life", "num", &life),
        cell("Last run", "", &last_run),
        id = escape_html(&row.asset_id),
        class = urgency.class(),
    )
}
