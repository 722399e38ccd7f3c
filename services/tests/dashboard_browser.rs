//! The dashboard in headless Chromium: a server on 127.0.0.1 serves a demo
//! tenant; Chromium loads the fleet, asset and run pages, the DOM is checked
//! (fleet table rows, SVG charts with paths) and screenshots are saved at a
//! desktop and a phone window size under the test's target directory. Once
//! over view models held in memory, once over the real `hydrotwin serve
//! --demo` process on a temporary SQLite file, whose pages must show the
//! numbers its JSON API reports.
//!
//! Without Chromium the tests fail under `CI` and otherwise print a
//! `SKIPPED` line on stderr (`apt-get install -y chromium chromium-driver`).

mod common;

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::{Duration, Instant};

use common::{Serve, Server, TempDir, get};
use hydrotwin_core::fatigue::{count_reversals, extract_reversals};
use hydrotwin_service::dashboard::view_model::*;
use hydrotwin_service::dashboard::{MemoryDashboardData, MemoryTenant, router};
use hydrotwin_service::test_prerequisite;
use serde_json::Value;

const CHROMIUM: &str = "/usr/bin/chromium";
const KEY: &str = "ht_demo_browser_key";

/// A stress history of a lift cycle: a slow boom lift with a load swing on top.
fn stress_history(t: &[f64]) -> Vec<f64> {
    t.iter()
        .map(|&t| 60.0 + 45.0 * (0.25 * t).sin() + 12.0 * (2.1 * t).sin() * (-0.05 * t).exp())
        .collect()
}

/// The rainflow range histogram (10 MPa bins) of a stress history, counted by the core.
fn range_histogram(stress: &[f64]) -> Vec<RangeBin> {
    let cycles = count_reversals(&extract_reversals(stress, 0.5));
    let mut bins: Vec<RangeBin> = (0..10)
        .map(|i| RangeBin {
            lower: 10.0 * i as f64,
            upper: 10.0 * (i + 1) as f64,
            cycles: 0.0,
        })
        .collect();
    for cycle in cycles {
        let index = ((cycle.range / 10.0) as usize).min(bins.len() - 1);
        bins[index].cycles += cycle.count;
    }
    bins
}

fn demo_data() -> MemoryDashboardData {
    let tenant = Tenant {
        id: "demo".into(),
        name: "Demo fleet".into(),
    };
    let run = RunLink {
        run_id: "run-1".into(),
        status: RunStatus::Done,
        submitted_at: "2026-03-01T10:00:00Z".into(),
    };
    let time_s: Vec<f64> = (0..600).map(|i| i as f64 * 0.1).collect();
    let stress = stress_history(&time_s);
    // Decimate 600 samples to 60 buckets of 10: mean with min and max per bucket.
    let buckets = stress.chunks(10);
    let decimated = DecimatedSeries {
        name: "lift-arm lug".into(),
        unit: "MPa".into(),
        time_s: time_s.chunks(10).map(|c| c[0]).collect(),
        value: buckets
            .clone()
            .map(|c| c.iter().sum::<f64>() / c.len() as f64)
            .collect(),
        min: buckets
            .clone()
            .map(|c| c.iter().copied().fold(f64::INFINITY, f64::min))
            .collect(),
        max: buckets
            .map(|c| c.iter().copied().fold(f64::NEG_INFINITY, f64::max))
            .collect(),
    };
    let measured: Vec<f64> = time_s.iter().map(|t| 95.0 + 40.0 * (0.25 * t).sin()).collect();
    let model: Vec<f64> = time_s.iter().map(|t| 93.0 + 41.0 * (0.25 * t - 0.05).sin()).collect();
    let assets = ["CMM-0001", "CMM-0002", "HL-0007"];
    let fleet = assets
        .iter()
        .enumerate()
        .map(|(i, serial)| FleetRow {
            asset_id: format!("asset-{i}"),
            serial: serial.to_string(),
            machine: if i < 2 { "cmm-lift" } else { "hooklift" }.into(),
            worst_hot_spot: (i < 2).then(|| "lift-arm lug".to_string()),
            damage: (i < 2).then_some(0.05 + 0.3 * i as f64),
            allowed_damage: 0.5,
            remaining_hours: (i < 2).then_some(52_000.0 / (1.0 + 10.0 * i as f64)),
            end_of_life: (i < 2).then(|| format!("20{}-06-30", 45 - 10 * i)),
            remaining_years: (i < 2).then_some(52_000.0 / (1.0 + 10.0 * i as f64) / (6.0 * 365.25)),
            last_run: (i < 2).then(|| run.clone()),
        })
        .collect();
    let asset = AssetView {
        tenant: tenant.clone(),
        asset_id: "asset-0".into(),
        serial: "CMM-0001".into(),
        machine: "cmm-lift".into(),
        commissioned: "2025-01-15".into(),
        usage_hours_per_day: 6.0,
        prior_damage: 0.01,
        allowed_damage: 0.5,
        hot_spots: vec![
            HotSpotLife {
                name: "lift-arm lug".into(),
                curve: "EC3 FAT 71".into(),
                damage: 0.05,
                residue_damage: 2e-4,
                remaining_hours: Some(52_000.0),
                end_of_life: Some("2045-06-30".into()),
                figures: LifeFigures::default(),
            },
            HotSpotLife {
                name: "tilt-arm weld".into(),
                curve: "EC3 FAT 90".into(),
                damage: 0.02,
                residue_damage: 5e-5,
                remaining_hours: Some(140_000.0),
                end_of_life: None,
                figures: LifeFigures::default(),
            },
        ],
        damage_history: ["lift-arm lug", "tilt-arm weld"]
            .iter()
            .enumerate()
            .map(|(k, name)| DamageHistory {
                hot_spot: name.to_string(),
                points: (0..8)
                    .map(|d| DamagePoint {
                        time_unix_s: 1_736_899_200.0 + d as f64 * 30.0 * 86_400.0,
                        damage: 0.01 + (0.04 - 0.025 * k as f64) * d as f64 / 7.0,
                    })
                    .collect(),
            })
            .collect(),
        last_run: Some(LastRunView {
            run: run.clone(),
            stress: vec![decimated],
            rainflow: Some(RangeHistogram {
                hot_spot: "lift-arm lug".into(),
                unit: "MPa".into(),
                bins: range_histogram(&stress),
            }),
            comparisons: vec![SensorComparison {
                sensor: "lift cylinder A pressure".into(),
                quantity: "pressure".into(),
                unit: "bar".into(),
                time_s,
                measured,
                model,
            }],
        }),
        lifts: (0..6)
            .map(|d| LiftPoint {
                time_unix_s: 1_736_899_200.0 + d as f64 * 30.0 * 86_400.0,
                mass_kg: 4000.0 + 900.0 * d as f64,
                standard_error_kg: Some(15.0),
                source: "estimated".into(),
            })
            .collect(),
        rated_payload_kg: Some(9000.0),
        unfollowed_sensors: Vec::new(),
        duty: Some(DutyView {
            seen_hours: 120.0,
            declared_hours: Some(150.0),
            unseen_hours: 30.0,
            recording_method: "incomplete".into(),
            f1: 1.3,
            spectrum_factor: Some(0.33),
            spectrum_class: Some("Q3".into()),
            design_group: Some("A3".into()),
            working_period_used: Some(0.0139),
        }),
        as_of: "2026-12-21".into(),
        twin: demo_twin(),
    };
    let run_view = RunView {
        tenant: tenant.clone(),
        run,
        asset_id: "asset-0".into(),
        asset_serial: "CMM-0001".into(),
        machine: "cmm-lift".into(),
        failure: None,
        progress: 1.0,
        started_at: Some("2026-03-01T10:00:01Z".into()),
        finished_at: Some("2026-03-01T10:00:03Z".into()),
        duty_cycle_s: Some(60.0),
        wall_time_s: Some(2.4),
        drive_modes: vec![DriveModeRow {
            input: "lift valve".into(),
            mode: "valve".into(),
        }],
        fits: vec![SensorFitRow {
            sensor: "lift cylinder A pressure".into(),
            channel: "p_lift_a_bar".into(),
            unit: "bar".into(),
            rms_error: 2.1,
            max_error: 6.3,
            samples: 600,
            noise_sd: 0.5,
            follows: true,
        }],
        hot_spots: vec![HotSpotRunRow {
            name: "lift-arm lug".into(),
            max_stress_mpa: 117.0,
            min_stress_mpa: 3.0,
            damage: 1.2e-6,
        }],
        payloads: Vec::new(),
    };
    MemoryDashboardData::new(vec![MemoryTenant {
        api_key: KEY.into(),
        tenant,
        fleet,
        assets: vec![asset],
        runs: vec![run_view],
    }])
}

/// A twin calibrated every second month while air enters the oil: the bulk
/// modulus falls from 1100 to 760 MPa, the fourth calibration because the
/// fit degraded, and the pressure fit per run returns below the threshold
/// after each calibration.
fn demo_twin() -> TwinView {
    let month = 30.0 * 86_400.0;
    let start = 1_736_899_200.0;
    let calibrations = [1100.0, 1020.0, 930.0, 840.0, 760.0]
        .iter()
        .enumerate()
        .map(|(k, &b)| CalibrationEntry {
            id: format!("cal-{k}"),
            trigger: if k == 3 { "fit_degraded" } else { "request" }.into(),
            status: RunStatus::Done,
            time_unix_s: start + 2.0 * k as f64 * month,
            progress: 1.0,
            duty_cycles: 3,
            result_version: Some(k as i64 + 2),
            reason: None,
            parameters: vec![
                ParameterEstimate {
                    path: "fluid.bulk_modulus_mpa".into(),
                    estimate: b,
                    standard_error: 6.0 + k as f64,
                },
                ParameterEstimate {
                    path: "sensors.p-lift-a.offset".into(),
                    estimate: 0.6 * k as f64,
                    standard_error: 0.03,
                },
            ],
            channels: vec![ChannelFit {
                channel: "p_lift_a_bar".into(),
                noise_sd: 0.5,
                rms_before: 1.1 + 0.4 * k as f64,
                rms_after: 0.55,
            }],
        })
        .collect();
    TwinView {
        machine_version: Some(6),
        version_origin: Some("calibration".into()),
        versions: 6,
        recalibration: Some((2.0, 3)),
        calibrations,
        sensor_fits: vec![SensorFitHistory {
            sensor: "lift cylinder A pressure".into(),
            points: (0..9)
                .map(|d| {
                    let t = start + d as f64 * month;
                    (t, if d == 6 { 3.4 } else { 1.0 + 0.25 * (d % 2) as f64 })
                })
                .collect(),
        }],
    }
}

/// Serves the dashboard on an ephemeral loopback port from a background runtime.
fn start_server() -> SocketAddr {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind loopback");
    listener.set_nonblocking(true).expect("non-blocking listener");
    let addr = listener.local_addr().expect("local address");
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime");
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::from_std(listener).expect("tokio listener");
            let app: axum::Router = router(Arc::new(demo_data()));
            axum::serve(listener, app).await.expect("serve");
        });
    });
    addr
}

/// Chromium with a fresh profile and nothing that reaches the internet.
fn chromium(profile: &Path, args: &[&str]) -> std::process::Output {
    Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .expect("chromium runs")
}

/// The DOM of `url` after loading, as Chromium serialises it.
fn dump_dom(profile: &Path, url: &str) -> String {
    let output = chromium(profile, &["--dump-dom", url]);
    assert!(
        output.status.success(),
        "chromium --dump-dom failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("UTF-8 DOM")
}

/// A PNG screenshot of `url` at `width` x `height`; returns its path.
fn screenshot(profile: &Path, url: &str, file: &Path, width: u32, height: u32) -> PathBuf {
    let output = chromium(
        profile,
        &[
            &format!("--screenshot={}", file.display()),
            &format!("--window-size={width},{height}"),
            url,
        ],
    );
    assert!(
        output.status.success(),
        "chromium --screenshot failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let png = std::fs::read(file).expect("screenshot written");
    assert!(png.starts_with(b"\x89PNG"), "{} is not a PNG", file.display());
    assert!(png.len() > 10_000, "screenshot {} looks blank", file.display());
    file.to_path_buf()
}

/// The `d` attributes of the chart lines in a DOM.
fn series_paths(dom: &str) -> Vec<&str> {
    dom.match_indices(r#"class="series" d=""#)
        .map(|(i, m)| {
            let rest = &dom[i + m.len()..];
            &rest[..rest.find('"').expect("closing quote")]
        })
        .collect()
}

/// Whether Chromium is there; without it the test fails under `CI` and
/// otherwise prints a `SKIPPED` line and returns (see
/// `hydrotwin_service::test_prerequisite`).
fn chromium_available(test: &str) -> bool {
    test_prerequisite::program_present(
        &format!("dashboard_browser {test}"),
        Path::new(CHROMIUM),
        "apt-get install -y chromium chromium-driver; .ci/run installs it",
    )
}

/// The printable report in a real browser: every section (hydrotwin_service
/// REPORT_SECTIONS) with its heading, the as-of date, the payload spectrum
/// and damage charts; printed to PDF it is a PDF of at least one page.
#[test]
fn report_renders_and_prints_in_headless_chromium() {
    if !chromium_available("report_renders_and_prints_in_headless_chromium") {
        return;
    }
    let addr = start_server();
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dashboard-report");
    std::fs::create_dir_all(&out_dir).expect("output directory");
    let profile = out_dir.join(format!("profile-{}", std::process::id()));
    let base = format!("http://{addr}");
    let _ = dump_dom(&profile, &format!("{base}/?key={KEY}"));
    let report = dump_dom(&profile, &format!("{base}/assets/asset-0/report"));
    for (id, heading) in hydrotwin_service::dashboard::REPORT_SECTIONS {
        assert!(
            report.contains(&format!(r#"id="{id}"><h2>{heading}</h2>"#)),
            "report lacks {id}:\n{report}"
        );
    }
    assert!(report.contains(r#"<strong class="as-of">2026-12-21</strong>"#));
    assert!(report.contains("design working period used 1.39 %"));
    assert_eq!(
        report.matches("<svg").count(),
        2,
        "payload spectrum and damage over time"
    );
    assert!(!report.contains("NaN"));
    let pdf = out_dir.join("report.pdf");
    let output = chromium(
        &profile,
        &[
            &format!("--print-to-pdf={}", pdf.display()),
            "--no-pdf-header-footer",
            &format!("{base}/assets/asset-0/report"),
        ],
    );
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let bytes = std::fs::read(&pdf).expect("PDF written");
    assert!(bytes.starts_with(b"%PDF"), "not a PDF");
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.matches("/Type /Page").count() + text.matches("/Type/Page").count() >= 1);
    eprintln!("report: {}", pdf.display());
}

/// Fleet rows and links, chart paths on the asset page and the run's tables
/// survive a real browser's parse; screenshots at 1280x900 and 390x844 (a phone).
#[test]
fn dashboard_renders_in_headless_chromium() {
    if !chromium_available("dashboard_renders_in_headless_chromium") {
        return;
    }
    let addr = start_server();
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dashboard-browser");
    std::fs::create_dir_all(&out_dir).expect("screenshot directory");
    let profile = out_dir.join(format!("profile-{}", std::process::id()));
    let base = format!("http://{addr}");

    // The key in the address logs in (cookie) and redirects to the fleet page.
    let fleet = dump_dom(&profile, &format!("{base}/?key={KEY}"));
    assert_eq!(
        fleet.matches("<tr data-asset=").count(),
        3,
        "three fleet rows:\n{fleet}"
    );
    for text in [
        "CMM-0001",
        "CMM-0002",
        "HL-0007",
        "lift-arm lug",
        "5.00 %",
        "until 2045-06-30",
    ] {
        assert!(fleet.contains(text), "fleet page lacks {text}");
    }
    assert!(fleet.contains(r#"href="/assets/asset-0""#));

    // The profile now holds the session cookie: the asset page opens without the key.
    let asset = dump_dom(&profile, &format!("{base}/assets/asset-0"));
    assert_eq!(
        asset.matches("<svg").count(),
        8,
        "damage, payload per lift, two calibrated parameters, fit per run, stress, rainflow, comparison charts"
    );
    let paths = series_paths(&asset);
    // Two damage histories and the worst one's projection, the payload per lift, the two parameters
    // estimates, the fit per run, one stress series, measured and model pressure.
    assert_eq!(paths.len(), 10, "{paths:?}");
    for text in [
        "machine version 6 of 6, calibrated",
        "fluid.bulk_modulus_mpa = 760 ± 20",
        "the fit degraded",
        "Calibrated fluid.bulk_modulus_mpa",
        "recalibration threshold",
    ] {
        assert!(asset.contains(text), "asset page lacks {text}");
    }
    assert!(paths.iter().all(|d| d.starts_with('M') && d.contains('L')));
    assert!(asset.contains(r#"class="band""#) && asset.contains(r#"class="bar""#));
    assert!(!asset.contains("NaN"));

    let run = dump_dom(&profile, &format!("{base}/runs/run-1"));
    assert!(run.contains("p_lift_a_bar") && run.contains("2.100 bar") && run.contains("117.0 MPa"));

    // Without the cookie (a fresh profile) the fleet page sends the browser to the login form.
    let login = dump_dom(
        &out_dir.join(format!("fresh-{}", std::process::id())),
        &format!("{base}/"),
    );
    assert!(login.contains(r#"action="/login""#));

    for (page, path) in [("fleet", "/"), ("asset", "/assets/asset-0"), ("run", "/runs/run-1")] {
        let url = format!("{base}{path}");
        let desktop = screenshot(&profile, &url, &out_dir.join(format!("{page}-desktop.png")), 1280, 900);
        let phone = screenshot(&profile, &url, &out_dir.join(format!("{page}-phone.png")), 390, 844);
        eprintln!("screenshots: {} {}", desktop.display(), phone.display());
    }
    // Long screenshots show the whole asset page.
    screenshot(
        &profile,
        &format!("{base}/assets/asset-0"),
        &out_dir.join("asset-desktop-full.png"),
        1280,
        3600,
    );
    screenshot(
        &profile,
        &format!("{base}/assets/asset-0"),
        &out_dir.join("asset-phone-full.png"),
        390,
        5200,
    );
}

/// `hydrotwin serve --demo` on a temporary SQLite file, killed (and the file
/// removed) on drop.
struct DemoServer {
    server: Server,
    base: String,
    key: String,
    // after `server`: the directory is removed once the process is gone
    _dir: TempDir,
}

impl DemoServer {
    fn start() -> DemoServer {
        let dir = TempDir::new("browser");
        let (server, printed) = Serve::on(&dir.database())
            .args(&["--demo", "--workers", "2"])
            .start_printing(2);
        let prefix = "demo tenant key: ";
        let key = printed[1]
            .strip_prefix(prefix)
            .unwrap_or_else(|| panic!("expected {prefix:?}, got {:?}", printed[1]))
            .to_string();
        DemoServer {
            base: server.base.clone(),
            server,
            key,
            _dir: dir,
        }
    }

    /// GET of the JSON API with the demo key.
    fn api(&self, path: &str) -> Value {
        let (status, body) = self.api_status(path);
        assert!((200..300).contains(&status), "GET {path}: {status} {body}");
        body
    }

    /// GET of the JSON API with the demo key: its status and body.
    fn api_status(&self, path: &str) -> (u16, Value) {
        get(&self.server, &format!("/api/v1{path}"), &self.key)
    }

    /// Waits until every asset with automatic recalibration has a finished
    /// calibration, no calibration is queued or running, and every run of
    /// every asset is done (the runs a calibration queued again included);
    /// returns the runs, asset by asset.
    fn wait_for_runs(&self, assets: &[Value]) -> Vec<Value> {
        let start = Instant::now();
        loop {
            let mut settled = true;
            let mut done = Vec::new();
            for asset in assets {
                let id = asset["id"].as_str().expect("asset id");
                let calibrations = self.api(&format!("/assets/{id}/calibrations"));
                let calibrations = calibrations.as_array().expect("calibrations");
                if let Some(c) = calibrations.iter().find(|c| c["status"] == "failed") {
                    panic!("demo calibration failed: {c}");
                }
                let (policy, _) = self.api_status(&format!("/assets/{id}/recalibration"));
                settled &=
                    calibrations.iter().all(|c| c["status"] == "done") && (policy != 200 || !calibrations.is_empty());
                for run in self.api(&format!("/assets/{id}/runs")).as_array().expect("runs") {
                    match run["status"].as_str() {
                        Some("done") => done.push(run.clone()),
                        Some("failed") => panic!("demo run failed: {run}"),
                        _ => settled = false,
                    }
                }
            }
            if settled {
                return done;
            }
            assert!(
                start.elapsed() < Duration::from_secs(300),
                "demo runs or calibrations unfinished"
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    }
}

/// The page's way of showing a damage fraction (`0.1234` -> `12.34 %`;
/// scientific below 0.005 %, where two decimals would read as zero).
fn percent(fraction: f64) -> String {
    let pct = fraction * 100.0;
    if pct != 0.0 && pct.abs() < 0.005 {
        format!("{pct:.2e} %")
    } else {
        format!("{pct:.2} %")
    }
}

/// The fleet page's way of showing a damage share: none, too little to
/// matter (under 1e-7 %), or the percentage.
fn damage_share(fraction: f64) -> String {
    if fraction == 0.0 {
        "0 %".to_string()
    } else if fraction.abs() < 1e-9 {
        "no measurable damage".to_string()
    } else {
        percent(fraction)
    }
}

/// The page's way of showing hours: rounded, thin spaces between groups of three digits.
fn hours(h: f64) -> String {
    let digits = (h.round() as i64).to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push('\u{2009}');
        }
        out.push(c);
    }
    format!("{out} h")
}

/// The HTML of the fleet table row of an asset.
fn fleet_row<'a>(dom: &'a str, asset_id: &str) -> &'a str {
    let start = dom
        .find(&format!(r#"<tr data-asset="{asset_id}""#))
        .unwrap_or_else(|| panic!("no fleet row for {asset_id}"));
    let end = dom[start..].find("</tr>").expect("row end");
    &dom[start..start + end]
}

/// The hot spot with the least remaining life (no damage rate: unlimited),
/// among equal lives the most damaged: the fleet table's rule, on the API's figures.
fn worst(hot_spots: &[Value]) -> Option<&Value> {
    let hours = |h: &Value| h["remaining_hours"].as_f64().unwrap_or(f64::INFINITY);
    let damage = |h: &Value| h["damage"].as_f64().expect("damage");
    hot_spots.iter().min_by(|a, b| {
        hours(a)
            .partial_cmp(&hours(b))
            .expect("ordered hours")
            .then(damage(b).partial_cmp(&damage(a)).expect("ordered damage"))
    })
}

/// The real service with its demo tenant: Chromium logs in with the printed
/// key; the fleet table has a row per demo asset whose worst hot spot,
/// damage, remaining life and end-of-life date are the API's
/// `/assets/{id}/life` figures as the page formats them; the asset page of
/// the run asset shows every hot spot's damage from the API and a chart per
/// stress set, rainflow, damage history and sensor; the run page shows the
/// run summary's fits and stresses; screenshots as above (`real-*.png`).
#[test]
fn real_demo_service_dashboard_shows_the_api_figures() {
    if !chromium_available("real_demo_service_dashboard_shows_the_api_figures") {
        return;
    }
    let server = DemoServer::start();
    let assets = server.api("/assets").as_array().expect("assets").clone();
    assert!(!assets.is_empty());
    let runs = server.wait_for_runs(&assets);
    assert!(!runs.is_empty(), "the demo runs at least one duty cycle");

    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dashboard-browser");
    std::fs::create_dir_all(&out_dir).expect("screenshot directory");
    let profile = out_dir.join(format!("real-profile-{}", std::process::id()));
    let fleet = dump_dom(&profile, &format!("{}/?key={}", server.base, server.key));
    assert_eq!(fleet.matches("<tr data-asset=").count(), assets.len(), "{fleet}");
    for asset in &assets {
        let id = asset["id"].as_str().expect("asset id");
        let row = fleet_row(&fleet, id);
        assert!(row.contains(asset["serial"].as_str().expect("serial")), "{row}");
        assert!(row.contains(asset["machine"].as_str().expect("machine")), "{row}");
        let life = server.api(&format!("/assets/{id}/life"));
        match worst(life["hot_spots"].as_array().expect("hot spots")) {
            Some(spot) => {
                assert!(row.contains(spot["hot_spot"].as_str().expect("name")), "{row}");
                let damage = damage_share(spot["damage"].as_f64().expect("damage"));
                assert!(row.contains(&damage), "{damage} not in {row}");
                let per_day = asset["hours_per_day"].as_f64().expect("hours per day");
                match spot["remaining_hours"].as_f64() {
                    Some(h) if h / (per_day * 365.25) <= 100.0 => {
                        assert!(row.contains(&hours(h)), "{} not in {row}", hours(h));
                        if let Some(date) = spot["end_of_life"].as_str() {
                            assert!(row.contains(&format!("until {date}")), "{date} not in {row}");
                        }
                    }
                    _ => assert!(row.contains("more than 100 years"), "{row}"),
                }
            }
            None => assert!(row.contains('–'), "{row}"),
        }
    }
    assert!(!fleet.contains("NaN"));

    // the aerated cmm-lift calibrated itself once, and its runs use the calibrated version
    let aerated = assets
        .iter()
        .find(|a| a["serial"] == "DEMO-AIR")
        .expect("the self-calibrating demo asset");
    let aerated_id = aerated["id"].as_str().expect("asset id");
    let calibrations = server.api(&format!("/assets/{aerated_id}/calibrations"));
    assert_eq!(calibrations.as_array().map(Vec::len), Some(1), "{calibrations}");
    assert_eq!(
        (
            calibrations[0]["trigger"].as_str(),
            calibrations[0]["result_version"].as_i64()
        ),
        (Some("fit_degraded"), Some(2)),
        "{calibrations}"
    );
    for run in runs.iter().filter(|r| r["asset_id"] == aerated_id) {
        assert_eq!(run["machine_version"], 2, "{run}");
    }
    let twin_page = dump_dom(&profile, &format!("{}/assets/{aerated_id}", server.base));
    for text in [
        "machine version 2 of 2, calibrated against this machine",
        "the fit degraded",
        "fluid.bulk_modulus_mpa = ",
        "sensors.p-lift-a.offset = ",
        "trend over time is drawn from its second calibration",
        "Model vs measured, per run",
    ] {
        assert!(twin_page.contains(text), "the aerated asset's page lacks {text}");
    }
    screenshot(
        &profile,
        &format!("{}/assets/{aerated_id}", server.base),
        &out_dir.join("real-twin-desktop-full.png"),
        1280,
        4000,
    );

    let run = &runs[0];
    let (asset_id, run_id) = (
        run["asset_id"].as_str().expect("asset"),
        run["id"].as_str().expect("run"),
    );
    let summary = &run["summary"];
    let asset = dump_dom(&profile, &format!("{}/assets/{asset_id}", server.base));
    let life = server.api(&format!("/assets/{asset_id}/life"));
    for spot in life["hot_spots"].as_array().expect("hot spots") {
        assert!(asset.contains(spot["hot_spot"].as_str().expect("name")));
        assert!(asset.contains(&percent(spot["damage"].as_f64().expect("damage"))));
    }
    let sensors = summary["sensors"].as_array().expect("sensors");
    let payload_chart = usize::from(!summary["payloads"].as_array().expect("payloads").is_empty());
    let fit_chart = usize::from(!sensors.is_empty());
    assert_eq!(
        asset.matches("<svg").count(),
        3 + payload_chart + fit_chart + sensors.len(),
        "damage, payload per lift (for a machine with payloads), the model-vs-measured ratio per run, stress, rainflow and one comparison per sensor"
    );
    assert!(asset.contains(r#"class="bar""#) && !asset.contains("NaN"));
    assert!(series_paths(&asset).len() >= summary["hot_spots"].as_array().expect("spots").len() + 2 * sensors.len());

    let run_page = dump_dom(&profile, &format!("{}/runs/{run_id}", server.base));
    assert!(run_page.contains(&format!(r#"href="/runs/{run_id}/recording.rrd""#)));
    for fit in sensors {
        let unit = fit["unit"].as_str().expect("unit");
        assert!(run_page.contains(fit["channel"].as_str().expect("channel")));
        let rms = format!("{:.3} {unit}", fit["rms_error"].as_f64().expect("rms"));
        assert!(run_page.contains(&rms), "{rms}");
    }
    for spot in summary["hot_spots"].as_array().expect("spots") {
        let max = format!("{:.1} MPa", spot["max_stress_mpa"].as_f64().expect("max"));
        assert!(run_page.contains(&max), "{max}");
    }

    for (page, path) in [
        ("fleet", "/".to_string()),
        ("asset", format!("/assets/{asset_id}")),
        ("run", format!("/runs/{run_id}")),
    ] {
        let url = format!("{}{path}", server.base);
        screenshot(
            &profile,
            &url,
            &out_dir.join(format!("real-{page}-desktop.png")),
            1280,
            900,
        );
        screenshot(
            &profile,
            &url,
            &out_dir.join(format!("real-{page}-phone.png")),
            390,
            844,
        );
    }
}
