//! The printable report of an asset (`/assets/{id}/report`, issue 22):
//! machine and commissioning, hours seen and estimated, per hot spot the
//! damage with its 95 % band, the remaining and mean life and the class S,
//! the design working period used, the payload spectrum, the damage over
//! time and the calibration status. Every figure is the stored data's (the
//! same as `GET /api/v1/assets/{id}/life`) as of the date printed on it; a
//! print style sheet drops the header and keeps sections on one page.

use super::asset_page::LIFE_LEGEND;
use super::chart_frame::{Axis, TickFormat};
use super::damage_chart::{damage_chart, worst_projection};
use super::escape::escape_html;
use super::histogram_chart::{Bar, Histogram};
use super::number_format::{MISSING, fixed, hours, percent};
use super::page_layout::page;
use super::view_model::AssetView;

/// Sections of the report, in order: `(id, heading)`.
pub const REPORT_SECTIONS: [(&str, &str); 7] = [
    ("report-machine", "Machine"),
    ("report-usage", "Operating hours"),
    ("report-hot-spots", "Life per hot spot"),
    ("report-duty", "Duty classification"),
    ("report-payload-spectrum", "Payload spectrum"),
    ("report-damage", "Damage over time"),
    ("report-calibration", "Calibration status"),
];

const PRINT_STYLE: &str = "<style>@media print{header{display:none}main{max-width:none;padding:0}\
section{break-inside:avoid}a{color:inherit;text-decoration:none}}\
section.report{margin-bottom:1.2rem}</style>";

/// Lift masses as shares of the rated payload in bins of 10 % (the last open above 120 %).
fn spectrum_bars(view: &AssetView) -> Vec<Bar> {
    let Some(rated) = view.rated_payload_kg.filter(|r| *r > 0.0) else {
        return Vec::new();
    };
    let mut counts = [0.0; 13];
    for l in &view.lifts {
        let share = (l.mass_kg / rated).max(0.0);
        let k = ((share * 10.0).floor() as usize).min(12);
        counts[k] += 1.0;
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, &count)| Bar {
            lower: 10.0 * k as f64,
            upper: 10.0 * (k + 1) as f64,
            count,
        })
        .collect()
}

fn section(index: usize, content: &str) -> String {
    let (id, heading) = REPORT_SECTIONS[index];
    format!(r#"<section class="report" id="{id}"><h2>{heading}</h2>{content}</section>"#)
}

/// The HTML of an asset's printable report.
pub fn report_page(view: &AssetView) -> String {
    let mut body = String::from(PRINT_STYLE);
    body.push_str(&format!(
        r#"<h1>Fatigue life report: {serial}</h1><p>As of <strong class="as-of">{as_of}</strong>, from the data stored for this asset.</p>"#,
        serial = escape_html(&view.serial),
        as_of = escape_html(&view.as_of),
    ));
    body.push_str(&section(
        0,
        &format!(
            "<ul class=\"facts\"><li>machine <strong>{}</strong></li><li>serial <strong>{}</strong></li><li>commissioned <strong>{}</strong></li><li>planned use <strong>{} h/day</strong></li><li>prior damage <strong>{}</strong></li><li>allowed damage <strong>{}</strong></li></ul>",
            escape_html(&view.machine),
            escape_html(&view.serial),
            escape_html(&view.commissioned),
            fixed(Some(view.usage_hours_per_day), 1),
            percent(Some(view.prior_damage)),
            percent(Some(view.allowed_damage)),
        ),
    ));
    let usage = match &view.duty {
        Some(d) => format!(
            "<p>Seen by telemetry <strong>{}</strong>; declared by the hour meter <strong>{}</strong>; estimated (not seen) <strong>{}</strong>, recorded as <strong>{}</strong> with f1 = {} (ISO 12482).</p>",
            hours(Some(d.seen_hours)),
            hours(d.declared_hours),
            hours(Some(d.unseen_hours)),
            escape_html(&d.recording_method),
            d.f1
        ),
        None => "<p>No usage recorded.</p>".to_string(),
    };
    body.push_str(&section(1, &usage));
    let mut table = String::from(
        r#"<table><thead><tr><th>Hot spot</th><th>S-N curve</th><th class="num">Damage</th><th class="num">95 % band</th><th class="num">Estimated</th><th class="num">Remaining life</th><th class="num">95 % band</th><th class="num">Mean life</th><th>End of life</th><th>Class S</th></tr></thead><tbody>"#,
    );
    for spot in &view.hot_spots {
        let f = &spot.figures;
        table.push_str(&format!(
            r#"<tr><td>{}</td><td>{}</td><td class="num">{}</td><td class="num">{} to {}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{} to {}</td><td class="num">{}</td><td>{}</td><td>{}</td></tr>"#,
            escape_html(&spot.name),
            escape_html(&spot.curve),
            percent(Some(spot.damage)),
            percent(Some(f.damage_low)),
            percent(Some(f.damage_high)),
            percent(Some(f.damage_estimated)),
            hours(spot.remaining_hours),
            hours(f.remaining_hours_low),
            hours(f.remaining_hours_high),
            hours(f.mean_remaining_hours),
            spot.end_of_life.as_deref().map_or(MISSING.to_string(), escape_html),
            f.stress_class.as_deref().map_or(MISSING.to_string(), escape_html),
        ));
    }
    table.push_str("</tbody></table><dl class=\"legend\">");
    for (term, meaning) in LIFE_LEGEND {
        table.push_str(&format!("<dt>{term}</dt><dd>{}</dd>", escape_html(meaning)));
    }
    table.push_str("</dl>");
    body.push_str(&section(2, &table));
    let duty = match &view.duty {
        Some(d) => format!(
            "<p>Load spectrum factor K<sub>p</sub> {} (class {}, ISO 4301-1). Design group {}: design working period used {} (ISO 12482).</p>",
            fixed(d.spectrum_factor, 3),
            d.spectrum_class.as_deref().map_or(MISSING.to_string(), escape_html),
            d.design_group
                .as_deref()
                .map_or("not declared in the machine file".to_string(), escape_html),
            percent(d.working_period_used),
        ),
        None => "<p>No duty recorded.</p>".to_string(),
    };
    body.push_str(&section(3, &duty));
    let spectrum = Histogram {
        title: "Lifts by payload",
        x_axis: Axis {
            label: "payload",
            unit: "% of rated",
            ticks: TickFormat::Number,
        },
        count_label: "lifts",
        bars: spectrum_bars(view),
    }
    .render();
    body.push_str(&section(4, &spectrum));
    body.push_str(&section(
        5,
        &damage_chart(
            &view.damage_history,
            Some(view.allowed_damage),
            worst_projection(&view.hot_spots, &view.damage_history),
        ),
    ));
    let mut calibration = if view.unfollowed_sensors.is_empty() {
        "<p>In the last run the model follows every sensor to within its noise.</p>".to_string()
    } else {
        format!(
            r#"<p class="error">In the last run the model does not follow {}: calibrate before signing.</p>"#,
            escape_html(&view.unfollowed_sensors.join(", "))
        )
    };
    calibration.push_str("<ul>");
    for spot in &view.hot_spots {
        let u = spot.figures.calibration_stress_uncertainty;
        calibration.push_str(&format!(
            "<li>{}: stress-scale uncertainty from the calibration {}</li>",
            escape_html(&spot.name),
            if u > 0.0 {
                percent(Some(u))
            } else {
                "not set".to_string()
            }
        ));
    }
    calibration.push_str("</ul>");
    body.push_str(&section(6, &calibration));
    page(&format!("Report {}", view.serial), Some(&view.tenant.name), &body)
}
