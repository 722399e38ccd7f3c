//! The asset page's twin section: which machine version the twin runs,
//! whether it recalibrates itself, the calibration history (a table, and
//! each parameter's estimate with its 2-sigma band over time, where wear
//! shows as a trend) and how well the model followed each sensor run by run.

use hydrotwin_core::units::Unit;

use super::chart_frame::{Axis, TickFormat};
use super::escape::escape_html;
use super::line_chart::{ChartSeries, LineChart, LineStyle, ReferenceLine, Shape};
use super::number_format::{MISSING, fixed};
use super::page_layout::{cell, status_badge};
use super::view_model::{CalibrationEntry, RunStatus, TwinView};
use crate::calendar::date_of_unix_seconds;

/// The misfit ratio a fit within the noise reaches; the default threshold
/// of the automatic recalibration (`crate::twin::DEFAULT_FIT_RATIO`).
const GOOD_FIT_RATIO: f64 = crate::twin::DEFAULT_FIT_RATIO;

/// The HTML of the twin section.
pub fn twin_section(twin: &TwinView) -> String {
    let mut s = String::from(r#"<h2 id="twin">The twin</h2>"#);
    let version = match (twin.machine_version, twin.version_origin.as_deref()) {
        (Some(v), Some("calibration")) => format!(
            "The latest run was simulated with machine version {v} of {}, calibrated against this machine's telemetry.",
            twin.versions
        ),
        (Some(v), _) => format!(
            "The latest run was simulated with machine version {v} of {}, the machine file as written (not calibrated).",
            twin.versions
        ),
        (None, _) => "No run yet, so no machine version in use.".to_string(),
    };
    let automatic = match twin.recalibration {
        Some((ratio, duty_cycles)) => format!(
            " The service recalibrates it by itself when a run's model is off by more than {} times a sensor's noise, over the latest {duty_cycles} duty cycles.",
            fixed(Some(ratio), 1)
        ),
        None => " Automatic recalibration is off (PUT /api/v1/assets/{id}/recalibration turns it on).".to_string(),
    };
    s.push_str(&format!(
        r#"<p class="twin-version">{}{}</p>"#,
        escape_html(&version),
        escape_html(&automatic)
    ));
    if twin.calibrations.is_empty() {
        s.push_str(
            r#"<p class="notice">Not calibrated yet: POST /api/v1/assets/{id}/calibrations fits the machine's listed parameters (friction, bulk modulus, losses, sensor offsets) to its duty cycles.</p>"#,
        );
    } else {
        s.push_str(&calibration_table(&twin.calibrations));
    }
    let paths = parameter_paths(&twin.calibrations);
    if !paths.is_empty() && paths.iter().all(|p| estimates_of(&twin.calibrations, p) < 2) {
        s.push_str(r#"<p class="note">Each parameter's trend over time is drawn from its second calibration on.</p>"#);
    }
    s.push_str(r#"<div class="charts">"#);
    for path in paths.iter().filter(|p| estimates_of(&twin.calibrations, p) >= 2) {
        s.push_str(&parameter_chart(&twin.calibrations, path));
    }
    if !twin.sensor_fits.is_empty() {
        s.push_str(&sensor_fit_chart(twin));
    }
    s.push_str("</div>");
    s
}

fn trigger_words(trigger: &str) -> &'static str {
    match trigger {
        "fit_degraded" => "the fit degraded",
        _ => "asked for",
    }
}

fn calibration_table(calibrations: &[CalibrationEntry]) -> String {
    let mut s = String::from(
        r#"<table class="cards calibrations"><thead><tr><th>When</th><th>Why</th><th>Status</th><th class="num">Duty cycles</th><th class="num">Made version</th><th>Estimates (&plusmn; 2 standard errors)</th><th>Fit: RMS error before &rarr; after (noise)</th></tr></thead><tbody>"#,
    );
    for c in calibrations.iter().rev() {
        let estimates = if c.parameters.is_empty() {
            match (&c.reason, c.status) {
                (Some(reason), _) => escape_html(reason),
                (None, RunStatus::Queued | RunStatus::Running) => {
                    format!("{} % done", fixed(Some(100.0 * c.progress), 0))
                }
                _ => MISSING.to_string(),
            }
        } else {
            c.parameters
                .iter()
                .map(|p| {
                    format!(
                        "{} = {} &plusmn; {}",
                        escape_html(&p.path),
                        significant(p.estimate, p.standard_error),
                        significant(2.0 * p.standard_error, p.standard_error)
                    )
                })
                .collect::<Vec<_>>()
                .join("<br>")
        };
        let fits = c
            .channels
            .iter()
            .map(|f| {
                format!(
                    "{}: {} &rarr; {} ({})",
                    escape_html(&f.channel),
                    fixed(Some(f.rms_before), 2),
                    fixed(Some(f.rms_after), 2),
                    fixed(Some(f.noise_sd), 2)
                )
            })
            .collect::<Vec<_>>()
            .join("<br>");
        s.push_str(&format!(
            "<tr>{}{}{}{}{}{}{}</tr>",
            cell("When", "", &date_of_unix_seconds(c.time_unix_s)),
            cell("Why", "", trigger_words(&c.trigger)),
            cell("Status", "", &status_badge(c.status)),
            cell("Duty cycles", "num", &c.duty_cycles.to_string()),
            cell(
                "Made version",
                "num",
                &c.result_version.map_or(MISSING.to_string(), |v| v.to_string())
            ),
            cell("Estimates", "", &estimates),
            cell("Fit", "", if fits.is_empty() { MISSING } else { &fits }),
        ));
    }
    s.push_str("</tbody></table>");
    s
}

/// `value` with as many decimals as its standard error `se` needs for two significant digits.
fn significant(value: f64, se: f64) -> String {
    let decimals = if se > 0.0 && se.is_finite() {
        (1.0 - se.log10().floor()).clamp(0.0, 8.0) as usize
    } else {
        3
    };
    fixed(Some(value), decimals)
}

/// The parameter paths of the done calibrations, in the order first seen.
fn parameter_paths(calibrations: &[CalibrationEntry]) -> Vec<String> {
    let mut paths: Vec<String> = Vec::new();
    for p in calibrations.iter().flat_map(|c| &c.parameters) {
        if !paths.contains(&p.path) {
            paths.push(p.path.clone());
        }
    }
    paths
}

/// How many calibrations estimated `path`.
fn estimates_of(calibrations: &[CalibrationEntry], path: &str) -> usize {
    calibrations
        .iter()
        .filter(|c| c.parameters.iter().any(|p| p.path == path))
        .count()
}

/// The unit of a path's last field from its suffix (`bulk_modulus_mpa`: MPa).
fn unit_of(path: &str) -> String {
    let field = path.rsplit('.').next().unwrap_or(path);
    Unit::split_suffix(field).map_or_else(|| "as in the file".to_string(), |(_, u)| u.symbol().to_string())
}

fn parameter_chart(calibrations: &[CalibrationEntry], path: &str) -> String {
    let points: Vec<(f64, f64, f64)> = calibrations
        .iter()
        .filter_map(|c| {
            let p = c.parameters.iter().find(|p| p.path == path)?;
            Some((c.time_unix_s, p.estimate, p.standard_error))
        })
        .collect();
    let x: Vec<f64> = points.iter().map(|p| p.0).collect();
    let y: Vec<f64> = points.iter().map(|p| p.1).collect();
    let lower: Vec<f64> = points.iter().map(|p| p.1 - 2.0 * p.2).collect();
    let upper: Vec<f64> = points.iter().map(|p| p.1 + 2.0 * p.2).collect();
    let unit = unit_of(path);
    let title = format!("Calibrated {path}");
    LineChart {
        title: &title,
        x_axis: Axis {
            label: "calibrated on",
            unit: "date",
            ticks: TickFormat::Date,
        },
        y_axis: Axis {
            label: "estimate",
            unit: &unit,
            ticks: TickFormat::Number,
        },
        series: vec![ChartSeries {
            name: "estimate (band: 2 standard errors)",
            x: &x,
            y: &y,
            band: Some((&lower, &upper)),
            style: LineStyle::Solid,
            shape: Shape::Linear,
            colour: None,
        }],
        references: Vec::new(),
        y_from_zero: false,
    }
    .render()
}

fn sensor_fit_chart(twin: &TwinView) -> String {
    // runs by number in time order: duty cycles minutes or months apart read alike
    let mut starts: Vec<f64> = twin
        .sensor_fits
        .iter()
        .flat_map(|h| h.points.iter().map(|p| p.0))
        .collect();
    starts.sort_by(f64::total_cmp);
    starts.dedup();
    let number = |t: f64| (starts.partition_point(|&s| s < t) + 1) as f64;
    let xs: Vec<Vec<f64>> = twin
        .sensor_fits
        .iter()
        .map(|h| h.points.iter().map(|p| number(p.0)).collect())
        .collect();
    let ys: Vec<Vec<f64>> = twin
        .sensor_fits
        .iter()
        .map(|h| h.points.iter().map(|p| p.1).collect())
        .collect();
    let threshold = twin.recalibration.map_or(GOOD_FIT_RATIO, |(r, _)| r);
    let reference = if twin.recalibration.is_some() {
        "recalibration threshold"
    } else {
        "2 x noise"
    };
    LineChart {
        title: "Model vs measured, per run",
        x_axis: Axis {
            label: "run, in time order",
            unit: "no.",
            ticks: TickFormat::Number,
        },
        y_axis: Axis {
            label: "RMS error / noise",
            unit: "-",
            ticks: TickFormat::Number,
        },
        series: twin
            .sensor_fits
            .iter()
            .enumerate()
            .map(|(k, h)| ChartSeries {
                name: &h.sensor,
                x: &xs[k],
                y: &ys[k],
                band: None,
                style: LineStyle::Solid,
                shape: Shape::Linear,
                colour: None,
            })
            .collect(),
        references: vec![ReferenceLine {
            name: reference,
            y: threshold,
        }],
        y_from_zero: true,
    }
    .render()
}
