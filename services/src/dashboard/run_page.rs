//! The run page: status and progress, how every input was driven, the
//! payload of every lift, the model-vs-measured fit per sensor (flagged
//! when the twin does not follow the machine) and the largest stress and
//! damage per hot spot; a finished run links its Rerun recording.

use super::escape::{encode_path_segment, escape_html};
use super::number_format::{MISSING, fixed, percent};
use super::page_layout::{cell, page, status_badge};
use super::view_model::{RunStatus, RunView};
use crate::domain::PayloadSummary;

/// The HTML of a run page.
pub fn run_page(view: &RunView) -> String {
    let progress = if view.progress.is_finite() {
        view.progress.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut body = format!(
        r#"<h1>Run {submitted} {status}</h1><ul class="facts"><li>asset <strong><a href="/assets/{asset_link}">{serial}</a></strong></li><li>machine <strong>{machine}</strong></li><li>started <strong>{started}</strong></li><li>finished <strong>{finished}</strong></li><li>duty cycle <strong>{duty} s</strong></li><li>wall time <strong>{wall} s</strong></li></ul>"#,
        submitted = escape_html(&view.run.submitted_at),
        status = status_badge(view.run.status),
        asset_link = encode_path_segment(&view.asset_id),
        serial = escape_html(&view.asset_serial),
        machine = escape_html(&view.machine),
        started = view.started_at.as_deref().map_or(MISSING.to_string(), escape_html),
        finished = view.finished_at.as_deref().map_or(MISSING.to_string(), escape_html),
        duty = fixed(view.duty_cycle_s, 1),
        wall = fixed(view.wall_time_s, 2),
    );
    body.push_str(&format!(
        r#"<p><label>progress <progress max="1" value="{p:.3}">{pct:.0} %</progress> {pct:.0} %</label></p>"#,
        p = progress,
        pct = progress * 100.0,
    ));
    if view.run.status == RunStatus::Done {
        body.push_str(&format!(
            r#"<p><a class="download" href="/runs/{}/recording.rrd" download>Download the Rerun recording (.rrd)</a></p>"#,
            encode_path_segment(&view.run.run_id)
        ));
    }
    if let Some(reason) = &view.failure {
        body.push_str(&format!(
            r#"<p class="notice error"><strong>Failed:</strong> {}</p>"#,
            escape_html(reason)
        ));
    } else if view.run.status == RunStatus::Failed {
        body.push_str(r#"<p class="notice error"><strong>Failed</strong> (no reason recorded).</p>"#);
    }

    body.push_str("<h2>Drive modes</h2>");
    if view.drive_modes.is_empty() {
        body.push_str(r#"<p class="notice">No inputs reported yet.</p>"#);
    } else {
        body.push_str(
            r#"<table class="cards modes"><thead><tr><th>Input</th><th>What drove it</th></tr></thead><tbody>"#,
        );
        for row in &view.drive_modes {
            body.push_str(&format!(
                "<tr>{}{}</tr>",
                cell("Input", "", &escape_html(&row.input)),
                cell("What drove it", "", &escape_html(drive_words(&row.mode)))
            ));
        }
        body.push_str("</tbody></table>");
    }

    body.push_str(&payload_section(&view.payloads));

    body.push_str("<h2>Model vs measured</h2>");
    if view.fits.is_empty() {
        body.push_str(r#"<p class="notice">No sensor was compared in this run.</p>"#);
    } else {
        let unfollowed: Vec<&str> = view
            .fits
            .iter()
            .filter(|f| !f.follows)
            .map(|f| f.sensor.as_str())
            .collect();
        if !unfollowed.is_empty() {
            body.push_str(&format!(
                r#"<p class="notice error"><strong>The twin does not follow this machine</strong> in this run: the model is off by more than the noise of {} (three times the noise plus 2 % of the measured range). Its stresses and the damage below come from a model that does not describe this machine; calibrate it before relying on them.</p>"#,
                escape_html(&unfollowed.join(", "))
            ));
        }
        body.push_str(r#"<table class="cards fits"><thead><tr><th>Sensor</th><th>Channel</th><th class="num">RMS error</th><th class="num">Max error</th><th class="num">Noise</th><th>Follows</th><th class="num">Samples</th></tr></thead><tbody>"#);
        for fit in &view.fits {
            let unit = escape_html(&fit.unit);
            body.push_str(&format!(
                "<tr>{}{}{}{}{}{}{}</tr>",
                cell("Sensor", "", &escape_html(&fit.sensor)),
                cell("Channel", "", &escape_html(&fit.channel)),
                cell("RMS error", "num", &format!("{} {unit}", fixed(Some(fit.rms_error), 3))),
                cell("Max error", "num", &format!("{} {unit}", fixed(Some(fit.max_error), 3))),
                cell("Noise", "num", &format!("{} {unit}", fixed(Some(fit.noise_sd), 3))),
                cell("Follows", "", if fit.follows { "yes" } else { "<strong>no</strong>" }),
                cell("Samples", "num", &fit.samples.to_string()),
            ));
        }
        body.push_str("</tbody></table>");
    }

    body.push_str("<h2>Hot spots</h2>");
    if view.hot_spots.is_empty() {
        body.push_str(r#"<p class="notice">No hot-spot results yet.</p>"#);
    } else {
        body.push_str(r#"<table class="cards spots"><thead><tr><th>Hot spot</th><th class="num">Max stress</th><th class="num">Min stress</th><th class="num">Damage of this run</th></tr></thead><tbody>"#);
        for spot in &view.hot_spots {
            body.push_str(&format!(
                "<tr>{}{}{}{}</tr>",
                cell("Hot spot", "", &escape_html(&spot.name)),
                cell(
                    "Max stress",
                    "num",
                    &format!("{} MPa", fixed(Some(spot.max_stress_mpa), 1))
                ),
                cell(
                    "Min stress",
                    "num",
                    &format!("{} MPa", fixed(Some(spot.min_stress_mpa), 1))
                ),
                cell("Damage of this run", "num", &percent(Some(spot.damage))),
            ));
        }
        body.push_str("</tbody></table>");
    }
    page("Run", Some(&view.tenant.name), &body)
}

/// What a drive mode (`core::twin::DriveMode`) means for the run, in words.
pub fn drive_words(mode: &str) -> &str {
    match mode {
        "valve" => "the recorded valve spool signal; the model computes the pressures and the motion from it",
        "pressure" => "the recorded pressure, imposed on the model",
        "stroke" => "the recorded cylinder stroke, imposed on the model; the pressures follow from it",
        "signal" => "the recorded signal of the same name",
        "scenario" => "the machine file's own scenario: no channel of this duty cycle drives it",
        other => other,
    }
}

/// Where each payload's mass came from and its lifts.
fn payload_section(payloads: &[PayloadSummary]) -> String {
    let mut html = String::new();
    for p in payloads {
        html.push_str(&format!("<h2>Payload {}</h2>", escape_html(&p.payload)));
        let source = match p.source.as_str() {
            "estimated" => "estimated per lift from the chamber pressures and strokes".to_string(),
            "load_cell" => format!("measured by the load cell {}", escape_html(&p.detail)),
            _ if p.detail.is_empty() => "as in the machine file".to_string(),
            _ => format!("as in the machine file ({})", escape_html(&p.detail)),
        };
        html.push_str(&format!(
            r#"<p>Rated {} kg; mass {source}.</p>"#,
            fixed(Some(p.rated_mass_kg), 0)
        ));
        if p.lifts.is_empty() {
            if p.source == "estimated" {
                html.push_str(r#"<p class="notice">Nothing was lifted in this run.</p>"#);
            }
            continue;
        }
        html.push_str(r#"<table class="cards lifts"><thead><tr><th class="num">Picked up</th><th class="num">Set down</th><th class="num">Mass</th><th class="num">Share of rated</th><th>Note</th></tr></thead><tbody>"#);
        for lift in &p.lifts {
            let at = |t: Option<f64>, open: &str| t.map_or(open.to_string(), |t| format!("{} s", fixed(Some(t), 2)));
            let mass = match lift.standard_error_kg {
                Some(se) => format!("{} &plusmn; {} kg", fixed(Some(lift.mass_kg), 0), fixed(Some(se), 0)),
                None => format!("{} kg", fixed(Some(lift.mass_kg), 0)),
            };
            html.push_str(&format!(
                "<tr>{}{}{}{}{}</tr>",
                cell("Picked up", "num", &at(lift.pick_up_s, "before the start")),
                cell("Set down", "num", &at(lift.set_down_s, "after the end")),
                cell("Mass", "num", &mass),
                cell("Share of rated", "num", &percent(Some(lift.mass_kg / p.rated_mass_kg))),
                cell("Note", "", &lift.flag.as_deref().map_or(String::new(), escape_html)),
            ));
        }
        html.push_str("</tbody></table>");
    }
    html
}
