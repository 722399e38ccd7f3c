//! The asset page: a warning when the twin does not follow the machine,
//! life per hot spot, damage over time, payload per lift, the twin
//! (machine version, calibration history, fit per sensor), and of the last run
//! the hot-spot stress series, the rainflow range histogram and the
//! model-vs-measured pressures and strokes.

use super::chart_frame::{Axis, TickFormat};
use super::damage_chart::{damage_chart, worst_projection};
use super::escape::{encode_path_segment, escape_html};
use super::histogram_chart::{Bar, Histogram};
use super::line_chart::{ChartSeries, LineChart, LineStyle, ReferenceLine, Shape};
use super::number_format::{MISSING, fixed, hours, percent};
use super::page_layout::{cell, meter, page, status_badge};
use super::twin_section::twin_section;
use super::view_model::{AssetView, DecimatedSeries, DutyView, LastRunView, RangeHistogram, SensorComparison};

/// The HTML of an asset page.
pub fn asset_page(view: &AssetView) -> String {
    let mut body = format!(
        r#"<h1>{serial} <small>{machine}</small></h1><ul class="facts"><li>commissioned <strong>{commissioned}</strong></li><li>usage <strong>{usage} h/day</strong></li><li>prior damage <strong>{prior}</strong></li><li>allowed damage <strong>{allowed}</strong></li></ul>"#,
        serial = escape_html(&view.serial),
        machine = escape_html(&view.machine),
        commissioned = escape_html(&view.commissioned),
        usage = fixed(Some(view.usage_hours_per_day), 1),
        prior = percent(Some(view.prior_damage)),
        allowed = percent(Some(view.allowed_damage)),
    );
    body.push_str(&format!(
        r#"<p><a class="report-link" href="/assets/{}/report">Printable report</a></p>"#,
        encode_path_segment(&view.asset_id)
    ));
    if !view.unfollowed_sensors.is_empty() {
        body.push_str(&format!(
            r#"<p class="notice error"><strong>The twin does not follow this machine:</strong> in the last run the model is off by more than the noise of {}. The life figures below come from a model that does not describe this machine; calibrate it before relying on them.</p>"#,
            escape_html(&view.unfollowed_sensors.join(", "))
        ));
    }
    body.push_str(&life_table(view));
    if let Some(duty) = &view.duty {
        body.push_str(&duty_section(duty));
    }
    body.push_str(r#"<div class="charts">"#);
    body.push_str(&damage_chart(
        &view.damage_history,
        Some(view.allowed_damage),
        worst_projection(&view.hot_spots, &view.damage_history),
    ));
    if view.rated_payload_kg.is_some() {
        body.push_str(&lift_chart(view));
    }
    body.push_str("</div>");
    body.push_str(&twin_section(&view.twin));
    match &view.last_run {
        Some(run) => body.push_str(&last_run_section(run)),
        None => body.push_str(r#"<h2>Last run</h2><p class="notice">No finished run yet.</p>"#),
    }
    page(&view.serial, Some(&view.tenant.name), &body)
}

/// What each number of the life table means, one sentence each.
pub const LIFE_LEGEND: [(&str, &str); 6] = [
    (
        "Damage",
        "the Miner sum on the design S-N curve so far, prior damage included, with the estimate for operating hours the telemetry did not see (marked “est.”) and its 95 % band from the uncertainty of the stresses.",
    ),
    (
        "Remaining life",
        "operating hours until the damage reaches the allowed damage on the design curve, which about 97.7 % of such welds outlast.",
    ),
    (
        "95 % band",
        "the remaining life if the stresses were as much higher or lower as the payload estimates and the calibration allow at 95 % confidence.",
    ),
    (
        "Mean life",
        "the remaining hours on the mean S-N curve, which half of such welds outlast; it is not a safe figure to plan by.",
    ),
    (
        "End of life",
        "the day the remaining life on the design curve runs out at the planned hours per day.",
    ),
    (
        "Class S",
        "the EN 13001-3-1 stress history class of the hot spot's loading so far.",
    ),
];

fn life_table(view: &AssetView) -> String {
    let mut html = String::from("<h2>Life per hot spot</h2>");
    if view.hot_spots.is_empty() {
        html.push_str(r#"<p class="notice">No hot spots have been assessed yet.</p>"#);
        return html;
    }
    html.push_str(r#"<table class="cards life"><thead><tr><th>Hot spot</th><th>S-N curve</th><th class="num">Damage</th><th class="num">Open residue</th><th class="num">Remaining life</th><th class="num">95 % band</th><th class="num">Mean life</th><th>End of life</th><th>Class S</th></tr></thead><tbody>"#);
    for spot in &view.hot_spots {
        let f = &spot.figures;
        let estimated = if f.damage_estimated > 0.0 {
            format!(
                r#"<br><small class="estimated">incl. {} est.</small>"#,
                percent(Some(f.damage_estimated))
            )
        } else {
            String::new()
        };
        html.push_str(&format!(
            "<tr>{}{}{}{}{}{}{}{}{}</tr>",
            cell("Hot spot", "", &escape_html(&spot.name)),
            cell("S-N curve", "", &escape_html(&spot.curve)),
            cell(
                "Damage",
                "num",
                &format!(
                    "{}{}<br><small>{} to {}</small>{estimated}",
                    percent(Some(spot.damage)),
                    meter(Some(spot.damage), view.allowed_damage),
                    percent(Some(f.damage_low)),
                    percent(Some(f.damage_high)),
                )
            ),
            cell("Open residue", "num", &percent(Some(spot.residue_damage))),
            cell("Remaining life", "num", &hours(spot.remaining_hours)),
            cell(
                "95 % band",
                "num",
                &format!("{} to {}", hours(f.remaining_hours_low), hours(f.remaining_hours_high))
            ),
            cell("Mean life", "num", &hours(f.mean_remaining_hours)),
            cell(
                "End of life",
                "",
                &spot.end_of_life.as_deref().map_or(MISSING.to_string(), escape_html)
            ),
            cell(
                "Class S",
                "",
                &f.stress_class.as_deref().map_or(MISSING.to_string(), escape_html)
            ),
        ));
    }
    html.push_str("</tbody></table><dl class=\"legend life-legend\">");
    for (term, meaning) in LIFE_LEGEND {
        html.push_str(&format!("<dt>{term}</dt><dd>{}</dd>", escape_html(meaning)));
    }
    html.push_str("</dl>");
    html
}

/// Hours seen against the hour meter, load spectrum and design working period.
fn duty_section(d: &DutyView) -> String {
    let declared = match d.declared_hours {
        Some(h) => format!(
            "{} of {} declared by the hour meter; the damage of the {} not seen is estimated at the seen rate with f1 = {} ({}, ISO 12482)",
            hours(Some(d.seen_hours)),
            hours(Some(h)),
            hours(Some(d.unseen_hours)),
            d.f1,
            escape_html(&d.recording_method)
        ),
        None => format!(
            "{} seen by telemetry; no hour-meter readings to compare them with",
            hours(Some(d.seen_hours))
        ),
    };
    let spectrum = match (d.spectrum_factor, &d.spectrum_class) {
        (Some(k), class) => format!(
            "Load spectrum factor K<sub>p</sub> = {} of the lifts, class {} (ISO 4301-1).",
            fixed(Some(k), 3),
            class.as_deref().map_or("above Q4".to_string(), escape_html)
        ),
        (None, _) => "No lifts reported yet, so no load spectrum.".to_string(),
    };
    let period = match (&d.design_group, d.working_period_used) {
        (Some(group), Some(used)) => format!(
            " Design working period of group {} used: {}.",
            escape_html(group),
            percent(Some(used))
        ),
        _ => String::new(),
    };
    format!(r#"<h2>Usage and duty</h2><p class="duty">{declared}. {spectrum}{period}</p>"#)
}

fn last_run_section(run: &LastRunView) -> String {
    let mut html = format!(
        r#"<h2>Last run: <a href="/runs/{id}">{submitted}</a> {status}</h2><div class="charts">"#,
        id = encode_path_segment(&run.run.run_id),
        submitted = escape_html(&run.run.submitted_at),
        status = status_badge(run.run.status),
    );
    html.push_str(&stress_chart(&run.stress));
    html.push_str(&rainflow_chart(run.rainflow.as_ref()));
    for comparison in &run.comparisons {
        html.push_str(&comparison_chart(comparison));
    }
    html.push_str("</div>");
    html
}

/// All hot-spot stress series in one chart, min/max band where decimated.
fn stress_chart(series: &[DecimatedSeries]) -> String {
    let unit = series.first().map_or("MPa", |s| s.unit.as_str());
    LineChart {
        title: "Hot-spot stress",
        x_axis: Axis {
            label: "time",
            unit: "s",
            ticks: TickFormat::Number,
        },
        y_axis: Axis {
            label: "stress",
            unit,
            ticks: TickFormat::Number,
        },
        series: series
            .iter()
            .map(|s| ChartSeries {
                name: &s.name,
                x: &s.time_s,
                y: &s.value,
                band: (!s.min.is_empty() && !s.max.is_empty()).then_some((s.min.as_slice(), s.max.as_slice())),
                style: LineStyle::Solid,
                shape: Shape::Linear,
                colour: None,
            })
            .collect(),
        references: Vec::new(),
        y_from_zero: false,
    }
    .render()
}

fn rainflow_chart(histogram: Option<&RangeHistogram>) -> String {
    let title = match histogram {
        Some(h) => format!("Rainflow ranges, {}", h.hot_spot),
        None => "Rainflow ranges".to_string(),
    };
    Histogram {
        title: &title,
        x_axis: Axis {
            label: "stress range",
            unit: histogram.map_or("MPa", |h| h.unit.as_str()),
            ticks: TickFormat::Number,
        },
        count_label: "cycles",
        bars: histogram
            .map(|h| {
                h.bins
                    .iter()
                    .map(|b| Bar {
                        lower: b.lower,
                        upper: b.upper,
                        count: b.cycles,
                    })
                    .collect()
            })
            .unwrap_or_default(),
    }
    .render()
}

/// Measured (solid) and model (dashed) values of one sensor.
fn comparison_chart(comparison: &SensorComparison) -> String {
    let title = format!("{}: model vs measured", comparison.sensor);
    LineChart {
        title: &title,
        x_axis: Axis {
            label: "time",
            unit: "s",
            ticks: TickFormat::Number,
        },
        y_axis: Axis {
            label: &comparison.quantity,
            unit: &comparison.unit,
            ticks: TickFormat::Number,
        },
        series: vec![
            ChartSeries {
                name: "measured",
                x: &comparison.time_s,
                y: &comparison.measured,
                band: None,
                style: LineStyle::Solid,
                shape: Shape::Linear,
                colour: None,
            },
            ChartSeries {
                name: "model",
                x: &comparison.time_s,
                y: &comparison.model,
                band: None,
                style: LineStyle::Dashed,
                shape: Shape::Linear,
                colour: None,
            },
        ],
        references: Vec::new(),
        y_from_zero: false,
    }
    .render()
}

/// Payload per lift in time order (lift number: lifts of one duty cycle
/// come seconds apart, of different duty cycles days apart), against the
/// rated payload.
fn lift_chart(view: &AssetView) -> String {
    let x: Vec<f64> = (1..=view.lifts.len()).map(|k| k as f64).collect();
    let y: Vec<f64> = view.lifts.iter().map(|l| l.mass_kg).collect();
    let lower: Vec<f64> = view
        .lifts
        .iter()
        .map(|l| l.mass_kg - 2.0 * l.standard_error_kg.unwrap_or(0.0))
        .collect();
    let upper: Vec<f64> = view
        .lifts
        .iter()
        .map(|l| l.mass_kg + 2.0 * l.standard_error_kg.unwrap_or(0.0))
        .collect();
    LineChart {
        title: "Payload per lift",
        x_axis: Axis {
            label: "lift, in time order",
            unit: "no.",
            ticks: TickFormat::Number,
        },
        y_axis: Axis {
            label: "payload",
            unit: "kg",
            ticks: TickFormat::Number,
        },
        series: vec![ChartSeries {
            name: "payload (band: 2 standard errors)",
            x: &x,
            y: &y,
            band: Some((&lower, &upper)),
            style: LineStyle::Solid,
            shape: Shape::Linear,
            colour: None,
        }],
        references: view
            .rated_payload_kg
            .map(|r| ReferenceLine { name: "rated", y: r })
            .into_iter()
            .collect(),
        y_from_zero: true,
    }
    .render()
}
