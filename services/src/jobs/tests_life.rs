//! The life report of an asset from stored duty cycles whose hot-spot stress
//! and payloads are set by hand (no simulation), so every figure has a hand
//! calculation: three cycles of 100 MPa on IIW FAT 90 (m = 3 up to 1e7
//! cycles) per duty cycle, N = 2e6 (90/100)^3 = 1 458 000, D = 3 / 1 458 000
//! = 2.057 613e-6.

use std::time::Duration;

use hydrotwin_core::fatigue::design_working_period::DesignClass;

use super::count_and_finish;
use crate::domain::series_names::hot_spot_stress;
use crate::domain::{
    AssetLife, HotSpotSummary, LiftSummary, PayloadSummary, RunSummary, asset_life_report, design_class_of, today,
};
use crate::store::{HourMeterReading, Lease, NewAsset, NewDutyCycle, Store, new_id};
use crate::telemetry::parse_csv;

pub(crate) struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub(crate) const D_SEEN: f64 = 3.0 / 1_458_000.0;

fn summary(source: &str) -> RunSummary {
    let se = |m: f64| (source == "estimated").then_some(0.05 * m);
    RunSummary {
        machine: "cmm-lift".into(),
        samples: 7,
        simulated_time_s: 6.0,
        wall_time_s: 0.0,
        steps: 0,
        drive_modes: Vec::new(),
        sensors: Vec::new(),
        hot_spots: vec![HotSpotSummary {
            id: "lug".into(),
            element: "arm".into(),
            curve: "iiw:FAT90".into(),
            scf: 1.0,
            max_stress_mpa: 100.0,
            min_stress_mpa: 0.0,
            run_damage: D_SEEN,
            asset_damage: None,
        }],
        payloads: vec![PayloadSummary {
            payload: "cassette".into(),
            rated_mass_kg: 9000.0,
            source: source.into(),
            detail: String::new(),
            lifts: [9000.0, 4500.0]
                .iter()
                .map(|&m| LiftSummary {
                    pick_up_s: None,
                    set_down_s: None,
                    mass_kg: m,
                    standard_error_kg: se(m),
                    flag: None,
                })
                .collect(),
        }],
        follows_machine: true,
        machine_version: None,
    }
}

/// Stores and counts one duty cycle of `asset` starting at `start_s` whose
/// hot spot `lug` carries `stress_mpa` (one sample a second) and whose
/// payload came from `source`, as the worker would.
pub(crate) async fn count_synthetic_run(
    store: &Store,
    tenant: &str,
    asset: &crate::store::Asset,
    stress_mpa: &[f64],
    start_s: f64,
    source: &str,
) {
    let (run, lease, mut summary) = store_synthetic_run(store, tenant, asset, stress_mpa, start_s, source).await;
    count_and_finish(store, asset, &run, &lease, &mut summary)
        .await
        .unwrap();
}

/// The run of [`count_synthetic_run`] with its output stored, not yet
/// counted: its id, the lease that holds it and its summary.
pub(crate) async fn store_synthetic_run(
    store: &Store,
    tenant: &str,
    asset: &crate::store::Asset,
    stress_mpa: &[f64],
    start_s: f64,
    source: &str,
) -> (String, Lease, RunSummary) {
    let mut csv = String::from("time_s,spool_lift_pct\n");
    for k in 0..stress_mpa.len() {
        csv.push_str(&format!("{k},0\n"));
    }
    let parsed = parse_csv(csv.as_bytes()).unwrap();
    let (run, _) = store
        .accept_duty_cycle(&NewDutyCycle {
            tenant,
            asset: &asset.id,
            start_s,
            duty: &parsed.duty,
            idempotency: None,
        })
        .await
        .unwrap();
    let lease = Lease::for_this_process(Duration::from_secs(30));
    assert!(store.claim_run(&run, &lease).await.unwrap());
    let stress_pa: Vec<f64> = stress_mpa.iter().map(|s| s * 1e6).collect();
    let summary = summary(source);
    let text = serde_json::to_string(&summary).unwrap();
    assert!(
        store
            .put_run_output(&run, &lease, &[(hot_spot_stress("lug"), stress_pa.as_slice())], &text)
            .await
            .unwrap()
    );
    (run, lease, summary)
}

/// Three cycles of 100 MPa.
pub(crate) const THREE_CYCLES_MPA: [f64; 7] = [0.0, 100.0, 0.0, 100.0, 0.0, 100.0, 0.0];

/// One asset with one counted duty cycle whose payload came from `source`;
/// hour-meter readings `declared(seen_hours)` given after counting.
async fn report(
    store: &Store,
    source: &str,
    recording_method: Option<&str>,
    declared: impl Fn(f64) -> Vec<f64>,
    design: Option<DesignClass>,
) -> AssetLife {
    let (tenant, _) = store.create_key(&format!("t-{}", new_id())).await.unwrap();
    let asset = store
        .create_asset(
            &tenant.id,
            &NewAsset {
                recording_method: recording_method.map(String::from),
                ..NewAsset::new("cmm-lift", "SN-1", "2025-01-15")
            },
        )
        .await
        .unwrap();
    count_synthetic_run(store, &tenant.id, &asset, &THREE_CYCLES_MPA, 1_767_592_800.0, source).await;
    let seen = asset_life_report(store, &asset, None, today())
        .await
        .unwrap()
        .usage
        .seen_hours;
    for (k, hours) in declared(seen).into_iter().enumerate() {
        let reading = HourMeterReading {
            read_on: format!("2026-01-{:02}", k + 1),
            hours,
        };
        store.put_hour_meter_reading(&asset.id, &reading).await.unwrap();
    }
    asset_life_report(store, &asset, design, today()).await.unwrap()
}

pub(crate) async fn store() -> (Store, TempDir) {
    let dir = TempDir(std::env::temp_dir().join(format!("hydrotwin-life-{}", new_id())));
    std::fs::create_dir_all(&dir.0).unwrap();
    let store = Store::open(&format!("sqlite://{}", dir.0.join("t.db").display()))
        .await
        .unwrap();
    (store, dir)
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Hand calculation, estimated payloads (every lift +- 5 %): the stress
/// scale's uncertainty is u = 0.05, the damage slope 3 (all ranges on the
/// m = 3 line), sd(ln D) = 3 x 0.05 = 0.15 and the 95 % band D exp(+-1.96 x
/// 0.15) = 0.7453 D .. 1.3418 D. From a load cell the band is D .. D.
/// Mean life (IIW, k = 2, s = 0.178): D / 10^0.356 = D / 2.269865.
/// EN 13001-3-1: sum n dS^m = 3 x 100^3, dS_max = 100: s_m = 3e6 / (1e6 x
/// 2e6) = 1.5e-6, class S02.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn band_narrows_with_a_load_cell_and_mean_life_follows_the_scatter() {
    let (store, _dir) = store().await;
    let estimated = report(&store, "estimated", None, |_| Vec::new(), None).await;
    let h = &estimated.hot_spots[0];
    assert!(rel(h.damage_seen, D_SEEN) < 1e-12, "{}", h.damage_seen);
    assert_eq!(h.damage_estimated, 0.0);
    assert!((h.band.sd_ln_damage - 0.15).abs() < 1e-9, "{}", h.band.sd_ln_damage);
    assert!(rel(h.band.damage_high, D_SEEN * (1.959_964f64 * 0.15).exp()) < 1e-9);
    assert!(rel(h.band.damage_high / D_SEEN, 1.3418) < 1e-4);
    assert!(rel(h.band.damage_low / D_SEEN, 0.7453) < 1e-4);
    let (short, central, long) = (
        h.band.remaining_hours_low.unwrap(),
        h.remaining_hours.unwrap(),
        h.band.remaining_hours_high.unwrap(),
    );
    assert!(short < central && central < long);
    let mean = h.mean.as_ref().unwrap();
    assert!(rel(mean.damage, D_SEEN / 2.269_865) < 1e-6);
    assert!(mean.remaining_hours.unwrap() > 2.2 * central);
    let history = h.stress_history.as_ref().unwrap();
    assert!(rel(history.parameter_seen, 1.5e-6) < 1e-12);
    assert_eq!(
        (history.max_range_mpa, history.cycles, history.class.as_str()),
        (100.0, 3.0, "S02")
    );

    let measured = report(&store, "load_cell", None, |_| Vec::new(), None).await;
    let m = &measured.hot_spots[0];
    assert_eq!(m.band.sd_ln_damage, 0.0);
    assert_eq!((m.band.damage_low, m.band.damage_high), (m.damage, m.damage));
    assert!(m.band.sd_ln_damage < h.band.sd_ln_damage);
}

/// Hand calculation: the hour meter declares 4/3 of the seen hours
/// (readings 1000 h and 1000 h + 4/3 h_seen): coverage 0.75, unseen h_seen / 3,
/// method `incomplete` by coverage, f1 = 1.3: the estimate is 1.3 x (1/3) x D
/// = 0.43333 D, 30.2 % of the damage. Declared `counters` (f1 = 1.0): D / 3.
/// Lifts 9000 and 4500 kg of 9000 kg: K_p = (1 + 0.125) / 2 = 0.5625, Q4;
/// design U4 / Q2 (A4): S_design = 2.5e5 x 0.25 = 62 500; used S = 1.125 +
/// 1.3 x (2/3) x 0.5625 = 1.6125.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_coverage_gap_gives_the_estimated_share_and_the_duty_class() {
    let (store, _dir) = store().await;
    let design: DesignClass = serde_json::from_str(r#"{"utilization":"U4","load_spectrum":"Q2"}"#).unwrap();
    let gap = |seen: f64| vec![1000.0, 1000.0 + 4.0 * seen / 3.0];
    let life = report(&store, "estimated", None, gap, Some(design)).await;
    let u = &life.usage;
    assert!(rel(u.coverage.unwrap(), 0.75) < 1e-9);
    assert!(rel(u.unseen_hours, u.seen_hours / 3.0) < 1e-9);
    assert_eq!(
        (u.recording_method.as_str(), u.recording_method_declared, u.f1),
        ("incomplete", false, 1.3)
    );
    let h = &life.hot_spots[0];
    assert!(rel(h.damage_estimated, 1.3 / 3.0 * D_SEEN) < 1e-9);
    assert!(rel(h.damage_estimated / h.damage, 0.302_326) < 1e-5);
    assert!(rel(h.damage, D_SEEN * (1.0 + 1.3 / 3.0)) < 1e-9);
    let spectrum = life.load_spectrum.as_ref().unwrap();
    assert_eq!(
        (spectrum.working_cycles_seen, spectrum.class.as_deref()),
        (2.0, Some("Q4"))
    );
    assert!((spectrum.spectrum_factor - 0.5625).abs() < 1e-15);
    let period = life.working_period.as_ref().unwrap();
    assert_eq!(period.group, "A4");
    assert!((period.design_duty - 62_500.0).abs() < 1e-9);
    assert!(rel(period.used_duty, 1.6125) < 1e-9, "{}", period.used_duty);

    let counted = report(&store, "estimated", Some("counters"), gap, None).await;
    assert_eq!(counted.usage.f1, 1.0);
    assert!(rel(counted.hot_spots[0].damage_estimated, D_SEEN / 3.0) < 1e-9);
    assert!(counted.working_period.is_none());
}

/// The design class comes from the asset's machine file: an uploaded copy
/// of cmm-lift declaring U4 / Q2 gives the DWP of group A4
/// (S_design = 2.5e5 x 0.25 = 62 500); the built-in file declares none.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn design_class_is_read_from_the_machine_file() {
    let (store, _dir) = store().await;
    let (tenant, _) = store.create_key("acme").await.unwrap();
    let text = format!(
        "{}\n[design_class]\nutilization = \"U4\"\nload_spectrum = \"Q2\"\n",
        hydrotwin_core::machine::builtin::find("cmm-lift").unwrap().text
    );
    store
        .put_machine(&tenant.id, "cmm-lift-a4", "toml", &text)
        .await
        .unwrap();
    let design = design_class_of(&store, &tenant.id, "cmm-lift-a4")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(
        (design.group(), design.design_duty().unwrap()),
        ("A4".to_string(), 62_500.0)
    );
    assert_eq!(design_class_of(&store, &tenant.id, "cmm-lift").await.unwrap(), None);
    assert_eq!(
        design_class_of(&store, &tenant.id, "no-such-machine").await.unwrap(),
        None
    );
}
