//! Pages: user text is escaped everywhere, tables and charts are present,
//! empty states are explicit and no NaN reaches the HTML.

use super::fixture::{self, HOSTILE};
use crate::dashboard::escape_html;
use crate::dashboard::view_model::{AssetView, RunStatus};
use crate::dashboard::{asset_page, fleet_page, login_page, run_page};

/// The hostile text appears only escaped, never as markup; phones get a viewport.
fn assert_safe(html: &str) {
    assert!(!html.contains(HOSTILE), "unescaped user text in the page");
    assert!(!html.contains("<img"), "markup injected");
    assert!(html.contains(&escape_html(HOSTILE)));
    assert!(html.contains(r#"<meta name="viewport" content="width=device-width, initial-scale=1">"#));
    assert!(
        !html.contains("NaN") && !html.contains("inf "),
        "non-finite number in the page"
    );
    assert!(!html.contains("<script"), "the dashboard has no scripts");
}

/// One row per asset with links, damage, life and last run; missing values read as a dash.
#[test]
fn fleet_page_lists_every_asset_with_escaped_text() {
    let html = fleet_page(&fixture::fleet());
    assert_safe(&html);
    assert_eq!(html.matches("<tr data-asset=").count(), 4);
    assert!(html.contains(r#"<a href="/assets/a1">"#));
    assert!(html.contains(r#"<a href="/runs/r%2F1">"#), "ids are encoded in links");
    assert!(html.contains("1.23 %") && html.contains("41\u{2009}234 h") && html.contains("until 2041-05-02"));
    assert!(html.contains(r#"data-label="Damage""#), "cards on narrow screens");
    assert!(html.contains("–"));
}

/// The most urgent asset first (90 % of its allowed damage, 8 months left),
/// then by remaining life, an asset without telemetry last with how to send
/// some; an unlimited life and a negligible damage read as people say them.
#[test]
fn fleet_page_puts_the_most_urgent_first_and_says_what_numbers_mean() {
    let html = fleet_page(&fixture::fleet());
    let at = |id: &str| html.find(&format!(r#"<tr data-asset="{id}""#)).unwrap();
    assert!(
        at("a3") < at("a1") && at("a1") < at("a4") && at("a4") < at("a2"),
        "urgency order"
    );
    assert!(html.contains(r#"<tr data-asset="a3" class="urgency-act">"#));
    assert!(html.contains(r#"<tr data-asset="a1" class="urgency-fine">"#));
    assert!(html.contains(r#"<tr data-asset="a2" class="urgency-unknown">"#));
    assert!(html.contains("about 8 months") && html.contains("about 14 years"));
    assert!(html.contains("more than 100 years") && html.contains("no measurable damage"));
    assert!(
        !html.contains("e-5") && !html.contains("e13"),
        "no figure nobody can act on"
    );
    assert!(html.contains("no telemetry yet") && html.contains("<code>POST /api/v1/assets/a2/duty-cycles</code>"));
    assert!(
        html.contains("<strong>rear lug</strong>"),
        "the worst hot spot stands out"
    );
}

/// An empty fleet explains how to add an asset.
#[test]
fn empty_fleet_page_says_so() {
    let mut view = fixture::fleet();
    view.assets.clear();
    let html = fleet_page(&view);
    assert!(html.contains("No assets yet"));
    assert!(!html.contains("<table"));
}

/// Life table, damage step chart, payload per lift, stress with band,
/// rainflow bars and the dashed model-vs-measured overlay; the warning that
/// the twin does not follow the machine names the sensor.
#[test]
fn asset_page_shows_life_and_the_last_run_charts() {
    let html = asset_page(&fixture::asset());
    assert_safe(&html);
    // and the twin's: two calibrated parameters and the fit per run
    assert_eq!(html.matches(r#"<figure class="chart">"#).count(), 8);
    assert!(html.contains("The twin does not follow this machine"));
    for caption in [
        "Payload per lift",
        "Damage over time",
        "Hot-spot stress",
        "Rainflow ranges",
        "model vs measured",
    ] {
        assert!(html.contains(caption), "{caption}");
    }
    assert!(html.contains(r#"<path class="band""#));
    assert!(html.contains(r#"<rect class="bar""#));
    assert!(html.contains(r#"stroke-dasharray="6 4""#), "model series dashed");
    assert!(html.contains("pressure [bar]") && html.contains("stress [MPa]"));
    assert!(html.contains("EC3 FAT 71"));
}

/// The life table shows the design-curve figure with its 95 % band, the mean
/// life, the estimated share and the class S of the fixture, and one
/// sentence per number in the legend.
#[test]
fn asset_page_shows_the_band_mean_life_and_legend() {
    let html = asset_page(&fixture::asset());
    for figure in [
        "41\u{2009}234 h",
        "36\u{2009}500 h to 47\u{2009}800 h",
        "98\u{2009}765 h",
        "1.11 % to 1.37 %",
        "incl. 0.21 % est.",
        ">S2<",
    ] {
        assert!(html.contains(figure), "{figure}");
    }
    for duty in [
        "300 h of 400 h declared by the hour meter",
        "f1 = 1.3 (incomplete, ISO 12482)",
        "K<sub>p</sub> = 0.562 of the lifts, class Q4",
        "group A4 used: 11.34 %",
    ] {
        assert!(html.contains(duty), "{duty}");
    }
    for (term, meaning) in crate::dashboard::asset_page::LIFE_LEGEND {
        assert!(html.contains(&format!("<dt>{term}</dt>")), "{term}");
        assert_eq!(meaning.matches(". ").count(), 0, "one sentence: {meaning}");
        assert!(html.contains(&crate::dashboard::escape_html(meaning)));
    }
}

/// An asset without runs or history shows explicit empty states.
#[test]
fn asset_page_without_runs_shows_empty_states() {
    let view = AssetView {
        hot_spots: Vec::new(),
        damage_history: Vec::new(),
        last_run: None,
        ..fixture::asset()
    };
    let html = asset_page(&view);
    assert!(html.contains("No finished run yet"));
    assert!(html.contains("No hot spots have been assessed yet"));
    assert!(html.contains("No data"));
    assert!(!html.contains("NaN"));
}

/// The twin section: the version in use, the policy, the calibrations newest
/// first with their estimates and fits, a trend chart per parameter and the
/// fit per run; a twin never calibrated says how to calibrate it.
#[test]
fn asset_page_shows_the_twin_and_its_calibration_history() {
    let html = asset_page(&fixture::asset());
    assert_safe(&html);
    assert!(html.contains("machine version 3 of 3, calibrated against this machine"));
    assert!(html.contains("more than 2.0 times a sensor&#39;s noise"));
    let newest = html
        .find("fluid.bulk_modulus_mpa = 734.10 &plusmn; 1.28")
        .expect("the newest estimate");
    let oldest = html
        .find("fluid.bulk_modulus_mpa = 1010.00 &plusmn; 1.28")
        .expect("the oldest estimate");
    assert!(newest < oldest, "newest calibration first");
    assert!(html.contains("the fit degraded"));
    assert!(html.contains("3.21 &rarr; 0.57 (0.49)"));
    assert!(html.contains("Calibrated fluid.bulk_modulus_mpa") && html.contains("estimate [MPa]"));
    assert!(html.contains("Model vs measured, per run") && html.contains("recalibration threshold"));

    let fresh = AssetView {
        twin: Default::default(),
        ..fixture::asset()
    };
    let html = asset_page(&fresh);
    assert!(html.contains("Not calibrated yet: POST /api/v1/assets/{id}/calibrations"));
    assert!(html.contains("Automatic recalibration is off"));
}

/// Status, progress, drive modes, fits and per-hot-spot results; a failure shows its reason.
#[test]
fn run_page_shows_status_fits_and_hot_spots() {
    let html = run_page(&fixture::run());
    assert_safe(&html);
    assert!(html.contains(r#"<span class="status done">done</span>"#));
    assert!(html.contains(r#"<progress max="1" value="1.000">"#));
    assert!(html.contains("3.200 bar") && html.contains("9.800 bar") && html.contains("6000"));
    assert!(html.contains("120.0 MPa") && html.contains("2.50e-5 %"), "damage in %");
    assert!(html.contains("the recorded valve spool signal; the model computes"));
    // the estimated cassette of the lift, its share of the rated mass, and
    // the warning naming the sensor the model does not follow
    assert!(html.contains("3598 &plusmn; 3 kg"), "{html}");
    assert!(html.contains("estimated per lift from the chamber pressures and strokes"));
    assert!(html.contains("The twin does not follow this machine"));

    let mut failed = fixture::run();
    failed.run.status = RunStatus::Failed;
    failed.failure = Some(format!("Newton failed at t = 3.2 s {HOSTILE}"));
    failed.progress = f64::NAN;
    let html = run_page(&failed);
    assert_safe(&html);
    assert!(html.contains("Newton failed at t = 3.2 s"));
    assert!(html.contains(r#"value="0.000""#));
}

/// The login page posts the key to /login and shows a rejected key's error escaped.
#[test]
fn login_page_posts_the_key() {
    let html = login_page(Some(HOSTILE));
    assert!(html.contains(r#"<form class="login" method="post" action="/login">"#));
    assert!(html.contains(r#"name="key" type="password""#));
    assert!(!html.contains(HOSTILE));
}

/// The printable report has every section, dated, with the band, the
/// estimated share, the class S, the DWP, the payload spectrum and the
/// damage chart of the fixture.
#[test]
fn report_page_has_every_section() {
    let html = crate::dashboard::report_page(&fixture::asset());
    assert_safe(&html);
    for (id, heading) in crate::dashboard::REPORT_SECTIONS {
        assert!(html.contains(&format!(r#"id="{id}"><h2>{heading}</h2>"#)), "{id}");
    }
    for figure in [
        r#"<strong class="as-of">2026-12-21</strong>"#,
        "1.11 % to 1.37 %",
        "0.21 %",
        "36\u{2009}500 h to 47\u{2009}800 h",
        ">S2<",
        "design working period used 11.34 %",
        "Lifts by payload",
        "Damage over time",
        "@media print",
    ] {
        assert!(html.contains(figure), "{figure}");
    }
    assert!(asset_page(&fixture::asset()).contains(r#"href="/assets/a1/report""#));
}
